#!/usr/bin/env node
/**
 * Dev tool: a screenshot of a pour (issue 22, item 10). Holds → until `--min=N` of the model's
 * particles are falling, lets go, waits `--frames=F` frames and takes the screenshot, seen from
 * the side (`--cam=x,y,z,tx,ty,tz`, sim frame, m). Prints the pan's and plate's positions.
 *   node scripts/pour-shot.mjs [query] [out.png] [--min=20] [--frames=2] [--cam=…] [--freeze]
 */
import { mkdirSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { launchBrowser, startPreview, webDir } from './lib/harness.mjs';

const opt = (k, d) => (process.argv.find((a) => a.startsWith(`--${k}=`)) ?? `--${k}=${d}`).slice(k.length + 3);
const args = process.argv.slice(2).filter((a) => !a.startsWith('--'));
const query = args[0] ?? '?quality=low';
const out = resolve(webDir, args[1] ?? 'test-results/pour.png');
const min = Number(opt('min', '20'));
const frames = Number(opt('frames', '2'));
const cam = opt('cam', '0.12,0.32,0.62,0.2,0.06,0');
mkdirSync(dirname(out), { recursive: true });
const srv = await startPreview();
const b = await launchBrowser({ width: 960, height: 600 });
try {
  const page = await b.context.newPage();
  page.on('pageerror', (e) => console.log(`[pageerror] ${e.message}`));
  await page.addInitScript(() => localStorage.setItem('chahan.guide', 'dismissed'));
  await page.goto(`${srv.url}${query}${query.includes('?') ? '&' : '?'}cam=${cam}`);
  await page.waitForFunction(() => document.body.dataset.ready === '1' || document.getElementById('fatal'), null, { timeout: 90000 });
  console.log(await page.evaluate(() => {
    const s = window.__chahan.primary.sim;
    return `pan at ${[...s.body(0).pose].slice(0, 3).map((x) => x.toFixed(3))}, plate at ${[...s.body(1).pose].slice(0, 3).map((x) => x.toFixed(3))}`;
  }));
  await page.keyboard.down('ArrowRight');
  await page.waitForFunction((m) => window.__chahan.primary.sim.freeFall().count >= m, min, { timeout: 150000, polling: 'raf' });
  await page.keyboard.up('ArrowRight');
  // --freeze: the model stops stepping here (the drawing goes on), so the shot shows this moment.
  if (process.argv.includes('--freeze')) await page.evaluate(() => (window.__chahan.primary.sim.step = () => {}));
  for (let k = 0; k < frames; k++) await page.evaluate(() => new Promise((r) => requestAnimationFrame(r)));
  await page.screenshot({ path: out, timeout: 180000 });
  console.log(await page.evaluate(() => `falling: ${window.__chahan.primary.sim.freeFall().count}, level ${window.__chahan.quality.level}`));
  console.log(`wrote ${out}`);
} finally {
  await b.close();
  await srv.close();
}
