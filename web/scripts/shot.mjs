#!/usr/bin/env node
/**
 * Dev tool: screenshot the built app. `node scripts/shot.mjs [query] [out.png] [--keys=KeyD:1500,...]`
 * e.g. node scripts/shot.mjs "?quality=low" test-results/shot.png --keys=KeyD:2500
 */
import { mkdirSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { launchBrowser, startPreview, webDir } from './lib/harness.mjs';

const args = process.argv.slice(2).filter((a) => !a.startsWith('--'));
const keys = (process.argv.find((a) => a.startsWith('--keys=')) ?? '--keys=').slice(7).split(',').filter(Boolean);
const wait = Number((process.argv.find((a) => a.startsWith('--wait=')) ?? '--wait=1500').slice(7));
const size = (process.argv.find((a) => a.startsWith('--size=')) ?? '--size=1280x800').slice(7).split('x').map(Number);
const query = args[0] ?? '';
const out = resolve(webDir, args[1] ?? 'test-results/shot.png');
mkdirSync(dirname(out), { recursive: true });
const srv = await startPreview();
const b = await launchBrowser({ width: size[0], height: size[1] });
try {
  const page = await b.context.newPage();
  page.on('console', (m) => console.log(`[${m.type()}] ${m.text()}`));
  page.on('pageerror', (e) => console.log(`[pageerror] ${e.message}`));
  await page.goto(srv.url + query);
  await page.waitForFunction(() => document.body.dataset.ready === '1' || document.getElementById('fatal'), null, { timeout: 60000 });
  await page.waitForTimeout(wait);
  for (const k of keys) {
    const [code, ms] = k.split(':');
    await page.keyboard.down(code);
    await page.waitForTimeout(Number(ms));
    await page.keyboard.up(code);
  }
  if (keys.length) await page.waitForTimeout(wait);
  await page.screenshot({ path: out, timeout: 180000 });
  const hud = await page.evaluate(() => [...document.querySelectorAll('[data-testid^=volume-]')].map((e) => `${e.dataset.testid}=${e.textContent}`).join(' '));
  console.log(hud);
  console.log(`wrote ${out}`);
} finally {
  await b.close();
  await srv.close();
}
