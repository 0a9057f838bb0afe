#!/usr/bin/env node
/**
 * Dev tool: screenshots of the ingredients (issue 18) in the built app, headless Chromium:
 *   a) toss-in-the-egg.jsonl at its start (egg laid on one side; the model slowed to a step a frame),
 *   b) mid-toss, c) after the twenty tosses, d) scallion being poured (the O key).
 * `node scripts/ingredient-shots.mjs [--cam=x,y,z,tx,ty,tz]` → test-results/ingredients-{a,b,c,d}-*.png
 */
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { launchBrowser, startPreview, webDir } from './lib/harness.mjs';

const cam = (process.argv.find((a) => a.startsWith('--cam=')) ?? '--cam=0.02,0.52,0.34,0,0.14,0').slice(6);
const out = join(webDir, 'test-results');
mkdirSync(out, { recursive: true });
const srv = await startPreview();
const b = await launchBrowser({ width: 1280, height: 800 });
const open = async (query) => {
  const page = await b.context.newPage();
  page.on('pageerror', (e) => console.log(`[pageerror] ${e.message}`));
  await page.goto(`${srv.url}?quality=low&cam=${cam}${query}`);
  await page.waitForFunction(() => document.body.dataset.ready === '1' || document.getElementById('fatal'), null, { timeout: 90000 });
  return page;
};
const hud = (page) => page.evaluate(() => `${document.querySelector('[data-testid=model]').textContent} | ${document.querySelector('[data-testid=lacey]').textContent} | drawn ${window.__chahan.debugState().drawnKinds}`);
const shot = async (page, name) => {
  await page.screenshot({ path: join(out, name), timeout: 180000 });
  console.log(`${name}: ${await hud(page)}`);
};
const replay = (page) => page.selectOption('[data-testid=shipped-recordings]', 'toss-in-the-egg.jsonl');
try {
  // a) the start: one step a frame, so the laid egg is still where the scene put it.
  let page = await open('&substeps=1&budget=5');
  await replay(page);
  await page.waitForFunction(() => window.__chahan.stepping.replay?.k > 0, null, { timeout: 60000 });
  await shot(page, 'ingredients-a-egg-laid.png');
  await page.close();
  // b) mid-toss and c) after twenty tosses, at full speed.
  page = await open('&substeps=30&budget=400');
  await replay(page);
  await page.waitForFunction(() => (window.__chahan.stepping.replay?.k ?? 0) > 120 * 2.2, null, { timeout: 300000, polling: 50 });
  await shot(page, 'ingredients-b-mid-toss.png');
  await page.waitForFunction(() => window.__chahan.lastReplay !== null, null, { timeout: 400000 });
  await page.waitForTimeout(1500);
  await shot(page, 'ingredients-c-after-tosses.png');
  await page.close();
  // d) scallion poured with its key (O), slowed so that it is caught falling.
  page = await open('&substeps=1&budget=5');
  await page.keyboard.press('KeyO');
  await page.waitForFunction(() => window.__chahan.debugState().modelKinds.freeFall[2] > 0, null, { timeout: 60000 });
  await page.waitForTimeout(1500);
  await shot(page, 'ingredients-d-scallion-pour.png');
  await page.close();
} finally {
  await b.close();
  await srv.close();
}
