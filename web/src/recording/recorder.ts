/** The Recorder lives in packages/chahan/src/recorder.ts; re-exported here (see ../wasm/chahan.ts). */
export { Recorder } from 'chahan';
