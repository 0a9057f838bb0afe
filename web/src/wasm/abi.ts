/** The C ABI's constants and export list live in packages/chahan/src/abi.ts; re-exported here (see chahan.ts). */
export * from 'chahan';
