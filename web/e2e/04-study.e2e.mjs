/** The user-study mode runs through all tasks and questions and downloads a CSV. */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { assert, holdKey, openApp, resultsDir } from './util.mjs';

export const name = 'user-study mode produces the answers CSV';

export async function run(ctx) {
  const { page, errors } = await openApp(ctx);
  // Buttons are clicked with DOM click events: with SwiftShader at a few frames per second a
  // synthesized mouse click costs ~5 s of frame-synchronised input round trips, and the study
  // flow is plain DOM logic (real input devices are exercised by the keyboard and XR tests).
  const click = (sel) => page.locator(sel).dispatchEvent('click');
  await click('[data-testid=study]');
  await page.fill('[data-testid=study-participant]', 'P-e2e');
  await page.selectOption('[data-testid=study-order]', 'thesis only');
  await click('[data-testid=study-start]');
  // Free play (tilt a little), then the spill and overall tasks skipped (a task ends only when
  // tried or skipped: e2e/18-study-data does them).
  await page.waitForSelector('[data-testid=study-next]');
  await holdKey(page, 'ArrowRight', 300);
  await click('[data-testid=study-next]');
  for (let task = 1; task < 3; task++) {
    await page.waitForSelector('[data-testid=study-skip]');
    await click('[data-testid=study-skip]');
  }
  const download = page.waitForEvent('download', { timeout: 60_000 });
  const scores = [5, 4, 6, 3];
  for (const s of scores) {
    await page.waitForSelector(`[data-testid=score-${s}]`);
    await click(`[data-testid=score-${s}]`);
  }
  const dl = await download;
  const file = join(resultsDir, dl.suggestedFilename());
  await dl.saveAs(file);
  const csv = readFileSync(file, 'utf8').replace(/^\ufeff/, '');
  const rows = csv.trim().split(/\r\n/);
  assert(rows[0].startsWith('participant_id,session_started,condition_index,model'), `CSV header (${rows[0].slice(0, 60)}…)`);
  assert(rows.length === 1 + scores.length, `one row per answer (${rows.length - 1})`);
  assert(rows.slice(1).every((r) => r.startsWith('P-e2e,')), 'rows carry the participant id');
  assert(rows[1].includes(',thesis,'), 'rows carry the condition');
  assert(/,5,/.test(rows[1]), 'the first score is in the row');
  const header = rows[0].split(',');
  const cell = (k) => rows[1].split(',')[header.indexOf(k)];
  assert(cell('spill_status') === 'skipped' && cell('overall_status') === 'skipped', `the skipped tasks are recorded as skipped (${cell('spill_status')}, ${cell('overall_status')})`);
  assert(cell('input_device') === 'keyboard', `input_device is the keyboard that tilted the pan in free play (${cell('input_device')})`);
  assert(await page.isVisible('[data-testid=study-download]'), 'the panel offers the CSV again');
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { note: `${file} (${rows.length - 1} answers)` };
}
