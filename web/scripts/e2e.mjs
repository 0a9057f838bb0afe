#!/usr/bin/env node
/**
 * End-to-end tests: serve the built dist/ with vite preview on 127.0.0.1 (free port), drive
 * Debian's Chromium (SwiftShader WebGL) through playwright-core, run e2e/*.e2e.mjs in order.
 * `npm run test:e2e` builds first. Pass test name fragments to run a subset:
 *   node scripts/e2e.mjs keyboard xr
 * Screenshots and downloads go to web/test-results/.
 */
import { readdirSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { launchBrowser, startPreview, webDir } from './lib/harness.mjs';

const filters = process.argv.slice(2);
const dir = join(webDir, 'e2e');
const files = readdirSync(dir)
  .filter((f) => f.endsWith('.e2e.mjs'))
  .filter((f) => filters.length === 0 || filters.some((x) => f.includes(x)))
  .sort();
const PER_TEST_TIMEOUT_MS = 240_000;

const server = await startPreview();
console.log(`preview server: ${server.url}`);
const browser = await launchBrowser({ width: 960, height: 600 });
let failed = 0;
const t0 = Date.now();
try {
  for (const f of files) {
    const mod = await import(pathToFileURL(join(dir, f)).href);
    const started = Date.now();
    process.stdout.write(`• ${mod.name} … `);
    try {
      const result = await Promise.race([
        mod.run({ url: server.url, context: browser.context }),
        new Promise((_, rej) => setTimeout(() => rej(new Error(`test timed out after ${PER_TEST_TIMEOUT_MS / 1000} s`)), PER_TEST_TIMEOUT_MS)),
      ]);
      console.log(`ok (${((Date.now() - started) / 1000).toFixed(1)} s)`);
      if (result?.note) console.log(`    ${result.note}`);
      if (result?.screenshot) console.log(`    screenshot: ${result.screenshot}`);
    } catch (e) {
      failed++;
      console.log(`FAILED (${((Date.now() - started) / 1000).toFixed(1)} s)\n    ${String(e.stack ?? e).split('\n').join('\n    ')}`);
      let k = 0;
      for (const p of browser.context.pages()) {
        const shot = join(webDir, 'test-results', `failed-${f.replace(/\.e2e\.mjs$/, '')}-${k++}.png`);
        const hud = await p.evaluate(() => document.getElementById('hud')?.innerText.replace(/\n/g, ' | ')).catch(() => '');
        await p.screenshot({ path: shot, timeout: 60_000 }).then(() => console.log(`    failure screenshot: ${shot}\n    HUD: ${hud}`)).catch(() => {});
        await p.close().catch(() => {});
      }
    }
  }
} finally {
  await browser.close();
  await server.close();
}
console.log(`\n${files.length - failed}/${files.length} e2e tests passed in ${((Date.now() - t0) / 1000).toFixed(0)} s`);
process.exit(failed ? 1 : 0);
