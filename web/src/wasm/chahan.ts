/**
 * The binding lives in the npm package, packages/chahan (imported as 'chahan': a Vite and
 * TypeScript alias to its sources, see vite.config.ts and tsconfig.json). This file only
 * re-exports it so that existing `../wasm/chahan` imports keep working; new code imports
 * from 'chahan'.
 */
export * from 'chahan';
