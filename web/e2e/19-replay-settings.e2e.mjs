/**
 * Recordings leave the user's settings as they were (issue item 5): a shipped recording
 * (tilt-to-spill: 1.2 L on ring:10, 331 points) replays in its own scene, and the HUD says so
 * while it runs; when it ends the settings (and the settings panel) are the user's again (ring
 * n=16, 817 points, 800 mL), and a refill (Backspace) gives the user's scene, not the recording's.
 */
import { assert, openApp, screenshot, waitUntil } from './util.mjs';

export const name = "a replay runs in the recording's scene (the HUD says so) and leaves the user's settings as they were";

const scene = (page) =>
  page.evaluate(() => {
    const a = window.__chahan;
    const gui = [...document.querySelectorAll('[data-testid=gui] .lil-controller')].map((c) => [c.querySelector('.lil-name')?.textContent, c.querySelector('input,select')?.value]);
    return { lattice: a.settings.lattice, riceML: a.settings.riceML, model: a.settings.model, seed: a.settings.seed, repose: a.settings.reposeDeg, points: a.primary.sim.latticeLen(0), initial: a.primary.sim.volumes().initial, guiRice: Object.fromEntries(gui)['rice (mL)'], status: document.querySelector('[data-testid=status]').textContent };
  });

export async function run(ctx) {
  const { page, errors } = await openApp(ctx);
  const user = await scene(page);
  assert(user.points === 817 && user.riceML === 800, `the user's scene: ring n=16, 800 mL (${JSON.stringify(user)})`);
  await page.selectOption('[data-testid=shipped-recordings]', 'tilt-to-spill.jsonl');
  await waitUntil(page, () => /replaying/.test(document.querySelector('[data-testid=status]').textContent), null, 30_000, 'the replay to start');
  const during = await scene(page);
  const shot = await screenshot(page, 'e2e-replay-scene.png');
  assert(/recording's scene/.test(during.status), `the HUD says the replay plays in the recording's scene (${during.status})`);
  assert(during.points === 331 && Math.abs(during.initial - 0.0012) < 1e-12, `it plays in the recording's scene: 331 points, 1.2 L (${during.points}, ${during.initial})`);
  await waitUntil(page, () => window.__chahan.lastReplay !== null, null, 200_000, 'the replay to finish');
  const after = await scene(page);
  for (const k of ['lattice', 'riceML', 'model', 'seed', 'repose']) {
    assert(after[k] === user[k], `after the replay the setting ${k} is the user's again (${after[k]} vs ${user[k]})`);
  }
  assert(Number(after.guiRice) === 800, `the settings panel shows the user's 800 mL (${after.guiRice})`);
  assert(after.points === 331, `the replay's last state stays in view until a refill (${after.points} points)`);
  // A refill gives the user's scene.
  await page.keyboard.press('Backspace');
  await waitUntil(page, () => window.__chahan.primary.sim.latticeLen(0) === 817, null, 30_000, "Backspace to refill in the user's scene");
  const refilled = await scene(page);
  assert(Math.abs(refilled.initial - 8e-4) < 1e-12, `the refill serves the user's 800 mL (${refilled.initial * 1e6} mL)`);
  assert(refilled.repose === user.repose && refilled.status === '', `the user's parameters, and the HUD no longer names a recording (${refilled.repose}, "${refilled.status}")`);
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { screenshot: shot, note: `during: ${during.points} points, ${(during.initial * 1e6).toFixed(0)} mL, "${during.status}"; after: ${after.lattice}, ${after.riceML} mL; refill: ${refilled.points} points, ${(refilled.initial * 1e6).toFixed(0)} mL` };
}
