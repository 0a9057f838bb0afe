/** The recording format lives in packages/chahan/src/recording.ts; re-exported here (see ../wasm/chahan.ts). */
export * from 'chahan';
