/**
 * A study that is data (issue item 4), with real keys and clicks: Enter in the participant ID
 * field starts the study; "Done" on a task nothing was tried in is refused (the task can be
 * skipped, and the CSV says so); a question opens with nothing selected and the focus on the
 * question (Enter answers nothing); the CSV's input_device is the device that moved the pan; the
 * lattice-only condition (reference [14] keeps the rice in the pan) says it cannot spill and
 * records its spill and serving tasks as such.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { assert, holdKey, openApp, resultsDir, screenshot, waitUntil } from './util.mjs';

export const name = 'the study records data: Enter submits the ID, Done needs an attempt (or Skip), no pre-selected answer, the real input device, lattice-only cannot spill';

const text = (page, sel) => page.evaluate((sel) => document.querySelector(sel)?.textContent ?? '', sel);
const title = (page) => text(page, '#study h2');

/** The 7-point question on screen: nothing selected, the focus on the question; Enter answers nothing; then answers `score` by its digit key. */
async function answer(page, score, shots) {
  await page.waitForSelector('[data-testid=score-1]');
  const q = await title(page);
  const f = await page.evaluate(() => {
    const a = document.activeElement;
    return {
      onScore: !!a?.closest('.scale'),
      pressed: [...document.querySelectorAll('.score')].filter((b) => b.getAttribute('aria-pressed') === 'true' || b.getAttribute('aria-checked') === 'true').length,
      id: a?.id ?? '',
      text: a?.textContent ?? '',
    };
  });
  assert(!f.onScore && f.pressed === 0, `no answer pre-selected (focus ${f.onScore ? 'on a score button' : 'off the scores'}, ${f.pressed} selected)`);
  assert(f.text.includes(q), `the focus is on the question ("${f.text.slice(0, 50)}" vs "${q.slice(0, 50)}")`);
  if (shots) await screenshot(page, 'e2e-study-question.png');
  await page.keyboard.press('Enter');
  await page.waitForTimeout(300);
  assert((await title(page)) === q, 'Enter on a fresh question answers nothing');
  await page.keyboard.press(`Digit${score}`);
  await waitUntil(page, (q) => document.querySelector('#study h2')?.textContent !== q, q, 10_000, 'the digit key to answer');
}

export async function run(ctx) {
  const { page, errors } = await openApp(ctx);
  const click = (sel) => page.click(sel, { timeout: 60_000 });
  await click('[data-testid=study]');
  await page.waitForSelector('[data-testid=study-participant]');
  await page.selectOption('[data-testid=study-order]', 'thesis → lattice-only');
  await page.click('[data-testid=study-participant]');
  await page.keyboard.type('P-data');
  await page.keyboard.press('Enter');
  await waitUntil(page, () => !!document.querySelector('[data-testid=study-next]'), null, 30_000, 'Enter in the ID field to start the study');

  // Condition 1, thesis. Free play with the keyboard.
  await holdKey(page, 'ArrowLeft', 300);
  await click('[data-testid=study-next]');
  // Spill task: Done before anything was tried is refused.
  await waitUntil(page, () => /Spill task/.test(document.querySelector('#study h2')?.textContent ?? ''), null, 30_000, 'the spill task');
  await click('[data-testid=study-next]');
  await page.waitForTimeout(500);
  assert(/Spill task/.test(await title(page)), 'Done with nothing tried does not end the spill task');
  const refusal = await text(page, '[data-testid=study-refused]');
  assert(/Skip/.test(refusal), `the panel says why and offers Skip (${refusal})`);
  await screenshot(page, 'e2e-study-refused.png');
  // Now the task, with the keyboard: pour until rice is on the plate, level, Done.
  await page.keyboard.down('ArrowRight');
  await waitUntil(page, () => window.__chahan.debugState().volumes.plate > 5e-6, null, 150_000, 'rice on the plate');
  await page.keyboard.up('ArrowRight');
  await page.keyboard.press('KeyR');
  await click('[data-testid=study-next]');
  await waitUntil(page, () => /Overall task/.test(document.querySelector('#study h2')?.textContent ?? ''), null, 30_000, 'the overall task after a spill that was tried');
  // Overall task: skipped.
  await click('[data-testid=study-skip]');
  for (const s of [5, 4, 6, 3]) await answer(page, s, s === 5);

  // Condition 2, lattice-only [14]: it says that the rice cannot leave the pan.
  await page.waitForSelector('[data-testid=study-next]');
  await click('[data-testid=study-next]'); // free play
  for (const task of ['Spill task', 'Overall task']) {
    await waitUntil(page, (t) => (document.querySelector('#study h2')?.textContent ?? '').startsWith(t), task, 30_000, task);
    const note = await text(page, '[data-testid=study-cannot-spill]');
    assert(/cannot spill/.test(note) && /lattice-only/.test(note), `${task}: the lattice-only condition says it cannot spill (${note})`);
    if (task === 'Spill task') await screenshot(page, 'e2e-study-cannot-spill.png');
    await click('[data-testid=study-next]');
  }
  const download = page.waitForEvent('download', { timeout: 60_000 });
  for (const s of [2, 3, 2, 3]) await answer(page, s, false);
  const dl = await download;
  const file = join(resultsDir, dl.suggestedFilename());
  await dl.saveAs(file);
  const rows = readFileSync(file, 'utf8').replace(/^\ufeff/, '').trim().split(/\r\n/).map((r) => r.split(','));
  const header = rows[0];
  const col = (r, k) => {
    const i = header.indexOf(k);
    assert(i >= 0, `the CSV has ${k}`);
    return r[i];
  };
  const thesis = rows.find((r) => col(r, 'model') === 'thesis');
  const lattice = rows.find((r) => col(r, 'model') === 'lattice-only [14]');
  const got = { device: col(thesis, 'input_device'), spill: col(thesis, 'spill_status'), overall: col(thesis, 'overall_status'), lSpill: col(lattice, 'spill_status'), lOverall: col(lattice, 'overall_status'), lDevice: col(lattice, 'input_device'), plate: col(thesis, 'spill_plate_ml') };
  assert(got.device === 'keyboard', `input_device is the device that moved the pan (${got.device})`);
  assert(got.spill === 'done' && Number(got.plate) > 5, `the spill task is recorded as done, with rice on the plate (${got.spill}, ${got.plate} mL)`);
  assert(got.overall === 'skipped', `the skipped overall task is recorded as skipped (${got.overall})`);
  assert(got.lSpill === 'model-cannot-spill' && got.lOverall === 'model-cannot-spill', `lattice-only's tasks are recorded as such (${got.lSpill}, ${got.lOverall})`);
  assert(got.lDevice === 'none', `nothing moved the pan in condition 2 (${got.lDevice})`);
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { note: `${file}: ${JSON.stringify(got)}` };
}
