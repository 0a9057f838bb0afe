#!/usr/bin/env node
/**
 * Copies chahan.wasm into dist/ (next to dist/simulation.js, which loads it by
 * `new URL('./chahan.wasm', import.meta.url)`). The module is built by the repository's
 * web/scripts/build-wasm.mjs (cargo, wasm32-unknown-unknown, profile release-wasm); set
 * CHAHAN_WASM=/path/to/chahan.wasm to use another file.
 */
import { copyFileSync, existsSync, mkdirSync, statSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const pkg = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const root = resolve(pkg, '..', '..');
const candidates = [
  process.env.CHAHAN_WASM,
  join(root, 'target', 'wasm32-unknown-unknown', 'release-wasm', 'chahan.wasm'),
  join(root, 'web', 'public', 'chahan.wasm'),
].filter(Boolean);
const from = candidates.find((p) => existsSync(p));
if (!from) {
  console.error(`[chahan] no chahan.wasm found (looked at ${candidates.join(', ')}): build it with \`node web/scripts/build-wasm.mjs\` from the repository root`);
  process.exit(1);
}
mkdirSync(join(pkg, 'dist'), { recursive: true });
const to = join(pkg, 'dist', 'chahan.wasm');
copyFileSync(from, to);
console.log(`[chahan] ${from} → ${to} (${(statSync(to).size / 1024).toFixed(0)} KiB)`);
