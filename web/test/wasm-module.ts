/**
 * The real chahan.wasm for tests that need the model (built by scripts/build-wasm.mjs), loaded
 * once per test file: recordings are parsed only by the model's own parser.
 */
import { existsSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { ChahanModule } from 'chahan';

export const wasmPath = resolve(__dirname, '../public/chahan.wasm');

let loaded: Promise<ChahanModule> | null = null;

export function loadChahan(): Promise<ChahanModule> {
  if (!existsSync(wasmPath)) throw new Error(`${wasmPath} is missing: run \`npm run build:wasm\` (needs Rust + wasm32-unknown-unknown)`);
  loaded ??= ChahanModule.load(readFileSync(wasmPath));
  return loaded;
}
