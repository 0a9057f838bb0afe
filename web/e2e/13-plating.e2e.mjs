/**
 * The plating lesson (issue 10) on the study panel's serving task: pour onto the plate with the
 * keyboard, read the live plating line (share served = plate ÷ serving, counter, pile height and
 * footprint) and check it against the HUD's volumes; then the study CSV carries the same measure.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { assert, holdKey, openApp, resultsDir, screenshot, waitUntil } from './util.mjs';

export const name = 'the plating lesson: the serving task reports the share served and the pile, and the CSV exports it';

export async function run(ctx) {
  const { page, errors } = await openApp(ctx);
  const click = (sel) => page.click(sel, { timeout: 60_000 });
  await click('[data-testid=study]');
  await page.fill('[data-testid=study-participant]', 'P-plating');
  await page.selectOption('[data-testid=study-order]', 'thesis only');
  await click('[data-testid=study-start]');
  await page.waitForSelector('[data-testid=study-next]');
  await click('[data-testid=study-next]'); // free play
  await page.waitForSelector('[data-testid=study-skip]');
  await click('[data-testid=study-skip]'); // the spill task, skipped
  await page.waitForSelector('[data-testid=plating-report]');
  // Pour towards the plate in small taps, until rice is on the plate.
  for (let k = 0; k < 40; k++) {
    await holdKey(page, 'ArrowRight', 600);
    const plate = await page.evaluate(() => Number(document.querySelector('[data-testid=volume-plate]').dataset.m3));
    if (plate > 2e-5) break;
  }
  await page.keyboard.press('KeyR'); // level the pan; the pile settles (mid-pour it is a falling column)
  await waitUntil(page, () => Number(document.querySelector('[data-testid=volume-air]').dataset.m3) === 0, null, 120_000, 'the rice to land');
  await page.waitForTimeout(4000);
  await waitUntil(page, () => Number(document.querySelector('[data-testid=plating-report]').dataset.share) > 0.02, null, 120_000, 'the plating line to report rice served');
  const r = await page.evaluate(() => {
    const el = document.querySelector('[data-testid=plating-report]');
    return { share: Number(el.dataset.share), height: Number(el.dataset.heightM), area: Number(el.dataset.footprintM2), text: el.textContent, plate: Number(document.querySelector('[data-testid=volume-plate]').dataset.m3) };
  });
  const shot = await screenshot(page, 'e2e-plating-lesson.png');
  assert(Math.abs(r.share - r.plate / 8e-4) < 0.02, `share served ${r.share.toFixed(3)} ≈ plate ÷ serving ${(r.plate / 8e-4).toFixed(3)}`);
  assert(r.height > 0.002 && r.height < 0.1, `pile height ${(r.height * 100).toFixed(1)} cm is a pile`);
  assert(r.area > 0, `the pile has a footprint (${(r.area * 1e4).toFixed(0)} cm²)`);
  const download = page.waitForEvent('download', { timeout: 60_000 });
  await click('[data-testid=study-next]');
  for (const s of [4, 4, 4, 4]) {
    await page.waitForSelector(`[data-testid=score-${s}]`);
    await click(`[data-testid=score-${s}]`);
  }
  const dl = await download;
  const file = join(resultsDir, dl.suggestedFilename());
  await dl.saveAs(file);
  const rows = readFileSync(file, 'utf8').replace(/^\ufeff/, '').trim().split(/\r\n/);
  const header = rows[0].split(',');
  const col = header.indexOf('overall_served_share');
  assert(col > 0, 'the CSV has overall_served_share');
  const share = Number(rows[1].split(',')[col]);
  assert(share > 0.02, `the CSV's served share ${share} > 0.02`);
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { screenshot: shot, note: r.text };
}
