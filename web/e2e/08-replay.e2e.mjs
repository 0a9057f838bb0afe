/** A shipped recording replays live to its end: the pan follows it and the rice ends where it spills. */
import { assert, openApp, screenshot, volumes, waitUntil } from './util.mjs';

export const name = 'a shipped recording (tip-out, over the plate) replays to its end';
export const browsers = ['chromium', 'firefox'];

export async function run(ctx) {
  const { page, errors } = await openApp(ctx);
  await page.selectOption('[data-testid=shipped-recordings]', 'tip-out.jsonl');
  await waitUntil(page, () => /replaying/.test(document.querySelector('[data-testid=status]').textContent), null, 30_000, 'the replay to start');
  // The replayed poses drive the pan: tip-out moves it over the plate and rotates it about z by −tilt (qz < 0).
  await waitUntil(page, () => window.__chahan.debugState().pose.q[2] < -0.05, null, 90_000, 'the replayed tilt');
  await waitUntil(page, () => !/replaying/.test(document.querySelector('[data-testid=status]').textContent), null, 200_000, 'the replay to finish');
  const t = await page.evaluate(() => window.__chahan.primary.sim.time());
  const v = await volumes(page);
  const path = await screenshot(page, `e2e-replay-${ctx.context.browserName}.png`);
  const total = v.pan + v.air + v.plate + v.counter;
  assert(t >= 8.9, `the whole 9 s recording was simulated (t = ${t.toFixed(2)} s)`);
  assert(Math.abs(total - 8e-4) / 8e-4 < 1e-6, `volumes add up to 800 mL (${total})`);
  assert(v.pan < 8e-4 - 20e-6, `the recording spilled rice out of the pan (pan = ${(v.pan * 1e6).toFixed(1)} mL)`);
  assert(v.plate > 20e-6, `tipped out over the plate, rice is on it (plate = ${(v.plate * 1e6).toFixed(1)} mL)`);
  // The app replays in the recording's scene (ring:10, 0.8 L, thesis, seed 1) from the same
  // start as `chahan replay`, so its live run ends with the bits of the model's own replay loop
  // (crates/chahan/src/replay.rs through chahan.wasm; tests/cross_target checks that against the CLI).
  const bits = await page.evaluate(async () => {
    const a = window.__chahan;
    const text = await (await fetch('recordings/tip-out.jsonl')).text();
    const expected = a.module.replay(text, { container: 0, latticeKind: 0, latticeParam: 10, model: 0, seed: 1, volumeM3: 0.0008 }, 120).volumes;
    return { live: a.lastReplay.volumes, steps: a.lastReplay.steps, expected, points: a.primary.sim.latticeLen(0) };
  });
  assert(bits.steps === 1080, `the replay took chahan replay's 1080 steps (${bits.steps})`);
  assert(bits.points === 331, `replayed on the scene's lattice, ring:10 (${bits.points} points)`);
  for (const k of ['pan', 'air', 'plate', 'counter']) {
    assert(Object.is(bits.live[k], bits.expected[k]), `the live replay ends with chahan replay's bits: ${k} ${bits.live[k]} vs ${bits.expected[k]}`);
  }
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { screenshot: path, note: `after replay (chahan replay's bits): pan ${(v.pan * 1e6).toFixed(3)} mL, plate ${(v.plate * 1e6).toFixed(3)} mL, counter ${(v.counter * 1e6).toFixed(3)} mL` };
}
