/**
 * Rate inputs integrate in simulated time (issue 12): on a slow machine a held key tilts the pan
 * KEY_TILT_RATE per *simulated* second, and a key press on a page whose frames take a second is
 * not stretched by the frame the key-up waited behind (the stuck key).
 */
import { assert, openApp } from './util.mjs';

export const name = 'held keys tilt per simulated second (slow clock); no stuck key after a slow start';

const KEY_TILT_RATE = 1.1; // src/input/keyboard.ts (Shift+tilt; below the slide onset without Shift)

const simTime = (page) => page.evaluate(() => window.__chahan.primary.sim.time());
const tiltZ = (page) => page.evaluate(() => window.__chahan.control.tiltZ);

export async function run(ctx) {
  // 1. The page's clock runs slowly: each frame is 0.5 s of page time, of which the stepper
  //    simulates 6 × 1/120 s (a machine at a tenth of real time). → held for 10 s of page time.
  //    (Playwright's page.clock would install for the whole shared context; this one is the
  //    page's own: performance.now() and requestAnimationFrame answer to __slowClock.frame.)
  const page = await ctx.context.newPage();
  await page.addInitScript(() => {
    const realNow = performance.now.bind(performance);
    const realRaf = window.requestAnimationFrame.bind(window);
    let virt = 0;
    let manual = false;
    const queue = [];
    performance.now = () => (manual ? virt : realNow());
    window.requestAnimationFrame = (cb) => (manual ? queue.push(cb) : realRaf(cb));
    // Far from the real clock, so that events' real timestamps are recognised as another clock.
    window.__slowClock = {
      start() {
        virt = realNow() + 1e6;
        manual = true;
      },
      frame(ms) {
        virt += ms;
        for (const cb of queue.splice(0)) cb(virt);
      },
    };
  });
  await page.goto(`${ctx.url}?quality=low&substeps=6`);
  await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 90_000 });
  await page.evaluate(() => window.__slowClock.start());
  const frame = () => page.evaluate(() => window.__slowClock.frame(500));
  for (let i = 0; i < 4; i++) await frame();
  const t0 = await simTime(page);
  // Shift: the fast rate throughout (without it the tilt slows past the slide onset, ≈ 0.35 rad).
  await page.keyboard.down('Shift');
  await page.keyboard.down('ArrowLeft');
  for (let i = 0; i < 20; i++) await frame();
  await page.keyboard.up('ArrowLeft');
  await page.keyboard.up('Shift');
  const t1 = await simTime(page);
  for (let i = 0; i < 4; i++) await frame();
  const tilt = await tiltZ(page);
  const held = t1 - t0;
  const perSimSecond = tilt / held;
  assert(held > 0.5 && held < 1.5, `20 slow frames simulate about 1 s (${held.toFixed(3)} s)`);
  assert(Math.abs(perSimSecond - KEY_TILT_RATE) < 0.15 * KEY_TILT_RATE, `tilt per simulated second ≈ ${KEY_TILT_RATE} rad/s (got ${perSimSecond.toFixed(3)}: ${tilt.toFixed(3)} rad in ${held.toFixed(3)} s simulated, 10 s of page time)`);
  const ratio = await page.evaluate(() => document.querySelector(`[data-testid=sim-real]`).textContent);
  await page.close();

  // 2. The stuck key: default settings, wait 6 s, hold ← for 400 ms (at most the fast
  //    rate: eased past the onset, so the bound below still holds). Record when the
  //    page handled the key events, in simulated time.
  const p2 = await ctx.context.newPage();
  await p2.addInitScript(() => {
    window.__keys = [];
    for (const type of ['keydown', 'keyup']) window.addEventListener(type, () => window.__keys.push([type, window.__chahan?.primary.sim.time() ?? 0]), true);
  });
  await p2.goto(ctx.url);
  await p2.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 90_000 });
  await p2.waitForTimeout(6000);
  await p2.keyboard.down('ArrowLeft');
  await p2.waitForTimeout(400);
  await p2.keyboard.up('ArrowLeft');
  await p2.waitForTimeout(3000);
  const keys = await p2.evaluate(() => window.__keys);
  const tilt2 = await tiltZ(p2);
  const simHeld = keys[1][1] - keys[0][1];
  // One frame's steps (6 × 1/120 s) on each side: the poll before the key-down and after the key-up.
  const bound = KEY_TILT_RATE * (simHeld + 2 * 0.05);
  assert(tilt2 > 0, `the press tilted the pan (${tilt2})`);
  assert(tilt2 <= bound, `a 400 ms press tilts at most ${KEY_TILT_RATE} rad per simulated second held (${tilt2.toFixed(3)} rad, bound ${bound.toFixed(3)}: ${simHeld.toFixed(3)} s simulated between the key events)`);
  await p2.close();
  return { note: `slow clock: ${perSimSecond.toFixed(3)} rad per simulated s (HUD simulated/real ${ratio}); stuck-key press: ${tilt2.toFixed(3)} rad over ${simHeld.toFixed(3)} s simulated` };
}
