/**
 * The first-run guide (issue 22, item 1): a fresh visitor meets five steps (tilt, pour, toss,
 * spatula, serve), each told with the keyboard's keys, and each advances only once the learner
 * has done it — real key events, the model's own figures — until the guide says the class is
 * done; a reload does not show it again. Brought back by the HUD's "guide", it closes by
 * Escape and by its ×, and stays closed after a reload. The HUD's engine figures sit behind
 * "details" (folded at first).
 */
import { assert, holdKey, openApp, screenshot, waitUntil } from './util.mjs';

export const name = 'first-run guide: tilt, pour, toss, spatula, serve, each advancing when done; remembered; details folded';
export const browsers = ['chromium', 'firefox'];

const step = (page) => page.evaluate(() => {
  const g = document.querySelector('[data-testid=guide]');
  return g && !g.hidden ? { id: g.dataset.step, title: g.querySelector('[data-testid=guide-title]')?.textContent ?? '', how: g.querySelector('[data-testid=guide-how]')?.textContent ?? '' } : null;
});

async function waitStep(page, id, what) {
  await waitUntil(page, (id) => document.querySelector('[data-testid=guide]')?.dataset.step === id, id, 120_000, what);
}

export async function run(ctx) {
  const { page, errors } = await openApp(ctx, '', { guide: true });
  const shots = [];
  await page.waitForSelector('[data-testid=guide]', { state: 'visible', timeout: 30_000 });
  // The HUD: the learner's figures in view, the engine's folded behind "details".
  const hud = await page.evaluate(() => ({
    details: !!document.querySelector('[data-testid=hud-details]') && !document.querySelector('[data-testid=hud-details]').open,
    msStepShown: [...document.querySelectorAll('#hud .row')].some((r) => /ms per sim step/.test(r.textContent) && r.getClientRects().length > 0 && !r.closest('details:not([open])')),
  }));
  assert(hud.details && !hud.msStepShown, `the engine figures are folded behind "details" (${JSON.stringify(hud)})`);

  let s = await step(page);
  assert(s?.id === 'tilt' && /←|→/.test(s.how), `the guide opens at "tilt" with the keyboard's keys (${JSON.stringify(s)})`);
  shots.push(await screenshot(page, 'e2e-guide-first-run.png'));
  // Nothing done yet: it waits (no step passes by itself).
  await page.waitForTimeout(1500);
  assert((await step(page))?.id === 'tilt', 'the guide waits at "tilt" while nothing is done');

  await holdKey(page, 'ArrowRight', 1200);
  await waitStep(page, 'pour', 'the tilt step to pass once the pan is tilted');
  await page.keyboard.press('KeyR');
  s = await step(page);
  assert(/Y/.test(s.how), `the pour step names its key (${s.how})`);
  await page.keyboard.press('KeyY');
  await waitUntil(page, () => document.querySelector('[data-testid=guide]')?.dataset.step !== 'pour', null, 120_000, 'the pour step to pass once an egg is poured');
  // The egg falls through the air: that is no toss, the guide must stop at "toss".
  s = await step(page);
  assert(s?.id === 'toss', `the egg's fall does not pass the toss step too (at "${s?.id}")`);
  // The most rice in the air at any frame while waiting, for the message if the step never passes.
  await page.evaluate(() => {
    window.__peakAir = 0;
    const tick = () => {
      window.__peakAir = Math.max(window.__peakAir, window.__chahan.debugState().volumes.air ?? 0);
      if (document.querySelector('[data-testid=guide]')?.dataset.step === 'toss') requestAnimationFrame(tick);
    };
    tick();
  });
  await page.keyboard.press('KeyT');
  try {
    await waitStep(page, 'spatula', 'the toss step to pass once rice is in the air');
  } catch (e) {
    const peak = await page.evaluate(() => window.__peakAir);
    throw new Error(`${e.message}\n  most rice in the air at any frame since T: ${(peak * 1e6).toFixed(1)} mL`);
  }
  s = await step(page);
  assert(/H/.test(s.how), `the spatula step names its key (${s.how})`);
  await page.keyboard.press('KeyH');
  await holdKey(page, 'KeyZ', 1500);
  await waitStep(page, 'serve', 'the spatula step to pass once the spatula is in the rice');
  shots.push(await screenshot(page, 'e2e-guide-serve-step.png'));
  await page.keyboard.press('KeyH'); // ladle
  await page.keyboard.press('KeyH'); // none
  await page.keyboard.down('Shift');
  await holdKey(page, 'ArrowRight', 2500);
  await page.keyboard.up('Shift');
  await waitStep(page, 'finished', 'the serve step to pass once rice is on the plate');
  const stored = await page.evaluate(() => localStorage.getItem('chahan.guide'));
  assert(stored === 'done', `a finished guide is remembered (${stored})`);
  shots.push(await screenshot(page, 'e2e-guide-finished.png'));

  // Remembered: a reload does not show it.
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 90_000 });
  await page.waitForTimeout(1000);
  assert(!(await step(page)), 'after a reload the finished guide is not shown again');

  // The HUD's "guide" brings it back; Escape closes it, as does its ×; dismissed stays dismissed.
  await page.click('[data-testid=guide-button]');
  await waitStep(page, 'tilt', 'the guide to come back at its first step');
  await page.keyboard.press('Escape');
  assert(!(await step(page)), 'Escape closes the guide');
  await page.click('[data-testid=guide-button]');
  await waitStep(page, 'tilt', 'the guide to come back');
  await page.click('[data-testid=guide-close]');
  assert(!(await step(page)), 'the × closes the guide');
  assert((await page.evaluate(() => localStorage.getItem('chahan.guide'))) === 'dismissed', 'a closed guide is remembered as dismissed');
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 90_000 });
  await page.waitForTimeout(1000);
  assert(!(await step(page)), 'after a reload the dismissed guide stays closed');
  assert(errors.length === 0, `no page errors: ${errors.join('; ')}`);
  await page.close();
  return { screenshot: shots.join(', ') };
}
