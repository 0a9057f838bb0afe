/**
 * Controls a beginner can hold (issue item 2): a beginner holds → until rice starts to leave the
 * pan and lets go a reaction time (0.8 s of simulated time) later; at least 90 % of what left the
 * pan is on the plate. The keyboard eases the tilt near the angle where rice starts to move
 * (Shift tilts at the old fast rate). Then one key (Backspace) refills the pan and levels it, and
 * the on-screen controls and the settings panel say what R and Backspace each do.
 */
import { assert, openApp, screenshot, waitUntil } from './util.mjs';

export const name = 'a beginner holding → until rice leaves, letting go 0.8 s later, serves ≥ 90 % onto the plate; Backspace refills and levels';

/** Reaction time: from the first rice leaving the pan to letting go of the key, simulated s. */
const REACTION_S = 0.8;

const state = (page) =>
  page.evaluate(() => {
    const a = window.__chahan;
    const v = a.debugState().volumes;
    return { t: a.primary.sim.time(), pan: v.pan, air: v.air, plate: v.plate, counter: v.counter, initial: v.initial, q: a.debugState().pose.q };
  });

export async function run(ctx) {
  const { page, errors } = await openApp(ctx);
  const start = await state(page);
  await page.keyboard.down('ArrowRight');
  // Until rice starts to leave the pan (1 mL gone), then the reaction time in simulated time.
  // Checked every frame (polling: 'raf'), so the test's own latency adds as little as it can.
  const left = await page.waitForFunction((init) => {
    const a = window.__chahan;
    const v = a.debugState().volumes;
    return v.pan < init - 1e-6 ? a.primary.sim.time() : false;
  }, start.pan, { timeout: 150_000, polling: 'raf' });
  const tLeft = await left.jsonValue();
  await page.waitForFunction((t) => window.__chahan.primary.sim.time() >= t, tLeft + REACTION_S, { timeout: 60_000, polling: 'raf' });
  await page.keyboard.up('ArrowRight');
  const released = await state(page);
  // The pan stays tilted where the key left it: wait until the rice has settled (nothing in the
  // air, no change for a simulated second).
  let last = released;
  for (let k = 0; k < 200; k++) {
    await page.waitForTimeout(500);
    const s = await state(page);
    if (s.t - last.t >= 1 && s.air === 0 && Math.abs(s.pan - last.pan) < 1e-7 && Math.abs(s.plate - last.plate) < 1e-7) {
      last = s;
      break;
    }
    if (s.t - last.t >= 1) last = s;
  }
  const shot = await screenshot(page, 'e2e-beginner-pour.png');
  const out = last.plate + last.counter;
  const served = out > 0 ? last.plate / out : 0;
  const note = `rice left at t = ${tLeft.toFixed(2)} s, key up at ${released.t.toFixed(2)} s; after it settled (t = ${last.t.toFixed(1)} s): pan ${(last.pan * 1e6).toFixed(0)} mL, plate ${(last.plate * 1e6).toFixed(0)} mL, counter ${(last.counter * 1e6).toFixed(0)} mL: ${(100 * served).toFixed(1)} % of what left is served`;
  assert(out > 20e-6, `rice left the pan (${note})`);
  assert(served >= 0.9, `at least 90 % of what left the pan is on the plate (${note})`);

  // One key refills and levels: the serving back in the pan, the pan level at rest.
  await page.keyboard.press('Backspace');
  await waitUntil(page, (init) => {
    const d = window.__chahan.debugState();
    return Math.abs(d.volumes.pan - init) < 1e-9 && Math.abs(d.pose.q[2]) < 1e-9 && Math.abs(d.pose.q[0]) < 1e-9;
  }, start.pan, 30_000, 'Backspace to refill the pan and level it');
  // What R and Backspace do is on screen and in the settings.
  const labels = await page.evaluate(() => ({
    help: [...document.querySelectorAll('#help tr')].map((r) => r.textContent),
    gui: [...document.querySelectorAll('[data-testid=gui] button')].map((b) => b.textContent),
  }));
  assert(labels.help.some((t) => /Backspace/.test(t) && /refill/i.test(t) && /level/i.test(t)), `the controls list Backspace as refill and level (${labels.help.join(' | ')})`);
  assert(labels.help.some((t) => /^R/.test(t) && /level/i.test(t) && /keeps? the rice/i.test(t)), `the controls say R only levels (${labels.help.join(' | ')})`);
  assert(labels.gui.some((t) => /refill/i.test(t) && /Backspace/.test(t)), `the settings' refill button names its key (${labels.gui.join(' | ')})`);
  assert(labels.gui.some((t) => /level/i.test(t) && /\bR\b/.test(t) && !/refill/i.test(t)), `the settings' level button names R (${labels.gui.join(' | ')})`);
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { screenshot: shot, note };
}
