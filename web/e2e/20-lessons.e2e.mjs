/**
 * Lessons that teach (issue item 8): the toss lesson and the plating lesson (the study's serving
 * task) each end with one concrete piece of advice drawn from the learner's own figures, and a
 * "Try again" whose next try is shown beside the last one. Real keys and clicks.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { assert, openApp, resultsDir, screenshot, waitUntil } from './util.mjs';

export const name = 'the toss and plating lessons end with advice from the learner’s figures and a try again that compares with the last try';

async function tenTosses(page) {
  for (let k = 1; k <= 10; k++) {
    await page.keyboard.press('KeyT');
    await waitUntil(page, (k) => new RegExp(`Tosses: ${k} /`).test(document.querySelector('[data-testid=toss-lesson]').textContent) || !!document.querySelector('[data-testid=toss-summary]'), k, 60_000, `toss ${k} to be counted`);
  }
  await page.waitForSelector('[data-testid=toss-summary]');
}

const summary = (page) =>
  page.evaluate(() => ({
    rows: [...document.querySelectorAll('[data-testid=toss-summary] tr')].map((r) => [...r.children].map((c) => c.textContent)),
    advice: document.querySelector('[data-testid=toss-advice]')?.textContent ?? '',
    key: document.querySelector('[data-testid=toss-advice]')?.dataset.key ?? '',
    compare: document.querySelector('[data-testid=toss-compare]')?.textContent ?? '',
  }));

/** Pours with → until rice is on the plate, levels (R) and waits for the rice to land. */
async function pour(page) {
  await page.keyboard.down('ArrowRight');
  await waitUntil(page, () => window.__chahan.debugState().volumes.plate > 2e-5, null, 150_000, 'rice on the plate');
  await page.keyboard.up('ArrowRight');
  await page.keyboard.press('KeyR');
  await waitUntil(page, () => window.__chahan.debugState().volumes.air === 0 && !!document.querySelector('[data-testid=plating-advice]')?.textContent, null, 120_000, 'the rice to land and the advice to show');
}

export async function run(ctx) {
  const { page, errors } = await openApp(ctx);
  const click = (sel) => page.click(sel, { timeout: 60_000 });

  // 1. The toss lesson: ten tosses, advice from the figures; try again, compared with the last try.
  await click('[data-testid=toss-lesson-button]');
  await tenTosses(page);
  const first = await summary(page);
  assert(/^(Less lost|Faster|Slower|More of the rice|Higher|Lower|Keep it so)/.test(first.advice), `one concrete piece of advice (${first.advice})`);
  // The advice quotes the learner's own figure from the table (unless all are near the chef's).
  const you = first.rows.slice(1).map((r) => r[1]);
  assert(first.key === 'keep' || you.some((v) => first.advice.includes(v.replace(' ✓', ''))) || /Less lost/.test(first.advice), `the advice quotes one of your figures (${you.join(', ')}): ${first.advice}`);
  await click('[data-testid=toss-again]');
  await page.waitForSelector('[data-testid=toss-count]');
  await tenTosses(page);
  const second = await summary(page);
  const shot = await screenshot(page, 'e2e-lessons-toss-again.png');
  assert(second.rows[0].includes('last try') && second.rows[0].includes('this try'), `the table shows the last try beside this one (${second.rows[0].join(' | ')})`);
  for (let i = 1; i < first.rows.length; i++) {
    assert(second.rows[i][1] === first.rows[i][1].replace(' ✓', ''), `${first.rows[i][0]}: the last try's figure is the first try's (${second.rows[i][1]} vs ${first.rows[i][1]})`);
  }
  assert(/last try/.test(second.compare) && second.advice.length > 0, `the comparison and new advice are shown (${second.compare} / ${second.advice})`);
  await page.keyboard.press('Escape');

  // 2. The plating lesson (the study's serving task): advice once the rice landed; try again.
  await click('[data-testid=study]');
  await page.fill('[data-testid=study-participant]', 'P-lessons');
  await page.selectOption('[data-testid=study-order]', 'thesis only');
  await click('[data-testid=study-start]');
  await click('[data-testid=study-next]'); // free play
  await click('[data-testid=study-skip]'); // spill task
  await page.waitForSelector('[data-testid=plating-report]');
  await pour(page);
  const a1 = await page.evaluate(() => ({ text: document.querySelector('[data-testid=plating-advice]').textContent, share: Number(document.querySelector('[data-testid=plating-report]').dataset.share) }));
  assert(/^Advice: (Less lost|Serve more|Spread it|Well served)/.test(a1.text), `the plating lesson gives one piece of advice (${a1.text})`);
  await click('[data-testid=study-retry]');
  await waitUntil(page, () => Math.abs(window.__chahan.debugState().volumes.pan - window.__chahan.debugState().volumes.initial) < 1e-9, null, 30_000, 'Try again to refill the pan');
  await pour(page);
  const c = await page.evaluate(() => document.querySelector('[data-testid=plating-compare]').textContent);
  const platingShot = await screenshot(page, 'e2e-lessons-plating-again.png');
  assert(c.startsWith(`Last try: ${Math.round(100 * a1.share)} % served`), `the second try is shown beside the first (${c}; first ${Math.round(100 * a1.share)} %)`);
  const download = page.waitForEvent('download', { timeout: 60_000 });
  await click('[data-testid=study-next]');
  for (const s of [4, 4, 4, 4]) await page.keyboard.press(`Digit${s}`);
  const dl = await download;
  const file = join(resultsDir, dl.suggestedFilename());
  await dl.saveAs(file);
  const rows = readFileSync(file, 'utf8').replace(/^\ufeff/, '').trim().split(/\r\n/).map((r) => r.split(','));
  const tries = rows[1][rows[0].indexOf('overall_tries')];
  assert(tries === '2', `the CSV counts the serving task's two tries (${tries})`);
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { screenshot: shot, note: `toss: "${first.advice}" then "${second.advice}"; plating: "${a1.text}" then "${c}" (${platingShot})` };
}
