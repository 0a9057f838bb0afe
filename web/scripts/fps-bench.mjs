#!/usr/bin/env node
/**
 * Table 4.1's whole-frame column: frames per second of the app in headless Chromium while it
 * replays recordings/slide-wall-to-wall.jsonl, at the thesis's four lattices. Simulation +
 * buffer upload + render, on Chromium's software rasteriser (SwiftShader) — no GPU here, so
 * these are a floor, not what a headset shows. Usage: node scripts/fps-bench.mjs [--json]
 * (run `npm run build` first). Prints one line (or JSON object) per lattice.
 */
import { launchBrowser, startPreview } from './lib/harness.mjs';

const LATTICES = [['ring-10', 331], ['ring-16', 817], ['ring-21', 1387], ['ring-26', 2107]];
const json = process.argv.includes('--json');
const MEASURE_MS = 8000;

const srv = await startPreview();
const b = await launchBrowser({ width: 960, height: 600 });
const rows = [];
try {
  for (const [key, points] of LATTICES) {
    const page = await b.context.newPage();
    await page.goto(`${srv.url}?lattice=${key}&quality=low`);
    await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 120000 });
    await page.selectOption('[data-testid="shipped-recordings"]', { label: 'slide-wall-to-wall.jsonl' }).catch(async () => {
      const values = await page.$$eval('[data-testid="shipped-recordings"] option', (os) => os.map((o) => o.value));
      await page.selectOption('[data-testid="shipped-recordings"]', values.find((v) => v.includes('slide')) ?? values[1]);
    });
    await page.waitForTimeout(1500);
    const frames = await page.evaluate(
      (ms) =>
        new Promise((done) => {
          let n = 0;
          const start = performance.now();
          const tick = () => {
            n++;
            if (performance.now() - start < ms) requestAnimationFrame(tick);
            else done({ n, s: (performance.now() - start) / 1000 });
          };
          requestAnimationFrame(tick);
        }),
      MEASURE_MS,
    );
    const row = { lattice_points: points, fps: frames.n / frames.s, frames: frames.n, seconds: frames.s, renderer: 'SwiftShader (software)' };
    rows.push(row);
    console.log(json ? JSON.stringify(row) : `${points} points: ${row.fps.toFixed(2)} frames/s (${frames.n} frames in ${frames.s.toFixed(1)} s, software rendering)`);
    await page.close();
  }
} finally {
  await b.close();
  await srv.close();
}
process.exit(0);
