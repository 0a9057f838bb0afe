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
  // Free play, spill task (tilt a little so something happens), overall task.
  for (let task = 0; task < 3; task++) {
    await page.waitForSelector('[data-testid=study-next]');
    if (task === 1) await holdKey(page, 'ArrowRight', 300);
    await click('[data-testid=study-next]');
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
  assert(await page.isVisible('[data-testid=study-download]'), 'the panel offers the CSV again');
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { note: `${file} (${rows.length - 1} answers)` };
}
