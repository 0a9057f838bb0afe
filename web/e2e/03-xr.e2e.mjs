/**
 * iwer emulates a Meta Quest 3 (installed by the app's ?iwer=1 from its own bundle, with
 * forceInstall). Enter VR, then move and rotate the emulated right controller: the pan follows
 * the grip and pours onto the plate. Ending the session returns to the desktop view.
 */
import { assert, openApp, pinv, pmul, qaxis, screenshot, volumes, waitUntil } from './util.mjs';


export const name = 'WebXR (iwer, Quest 3): the controller grip is the pan handle and spills rice';

export async function run(ctx) {
  const { page, errors } = await openApp(ctx, '?iwer=1');
  await waitUntil(page, () => !document.querySelector('[data-testid=enter-vr]').disabled, null, 20_000, 'the Enter VR button to be enabled');
  await page.click('[data-testid=enter-vr]');
  await waitUntil(page, () => window.__chahan.debugState().presenting, null, 30_000, 'the XR session to start');
  // Look down at the counter, as a cook would (for the screenshot; input does not depend on it).
  await page.evaluate(() => window.__chahanXR.quaternion.set(Math.sin(-0.35), 0, 0, Math.cos(-0.35)));
  const geo = await page.evaluate(() => window.__chahan.xrGeometry());
  const setController = (g) =>
    page.evaluate((g) => {
      const c = window.__chahanXR.controllers.right;
      c.position.set(g.p[0], g.p[1], g.p[2]);
      c.quaternion.set(g.q[0], g.q[1], g.q[2], g.q[3]);
    }, g);
  const panPose = () => page.evaluate(() => window.__chahan.debugState().pose);
  // iwer's controller pose is the target ray; the grip space is offset from it (as on a real
  // Quest). Calibrate that: hold the controller still, read the pan pose it produces, and
  // solve  simRoot · pan = controller · K  for the fixed K = gripOffset · handleOffset.
  const c0 = { p: [-0.3, 1.15, -0.42], q: qaxis([0, 1, 0], -Math.PI / 2) };
  const before = await panPose();
  await setController(c0);
  let p0 = null;
  let prev = null;
  const deadline = Date.now() + 90_000;
  // The jump from iwer's default pose is held by the glitch filter until it persists, then the
  // driver slews the pan over: wait until the pan stops moving.
  while (Date.now() < deadline) {
    await page.waitForTimeout(1000);
    const cur = await panPose();
    const moved = Math.hypot(cur.p[0] - before.p[0], cur.p[1] - before.p[1], cur.p[2] - before.p[2]) > 0.05;
    if (moved && prev && Math.hypot(cur.p[0] - prev.p[0], cur.p[1] - prev.p[1], cur.p[2] - prev.p[2]) < 1e-6) {
      p0 = cur;
      break;
    }
    prev = cur;
  }
  assert(p0, 'the pan settled under the still controller');
  const rejected = await page.evaluate(() => window.__chahan.debugState().rejected);
  assert(rejected > 0, `the large jump from the default pose was first held as a glitch (${rejected} samples)`);
  const K = pmul(pinv(c0), pmul(geo.simRoot, p0));
  // Controller pose that puts the pan floor centre at sim (px, py, 0) tilted by `tilt` toward +x.
  const controllerFor = (px, py, tilt) => pmul(pmul(geo.simRoot, { p: [px, py, 0], q: qaxis([0, 0, 1], -tilt) }), pinv(K));
  await setController(controllerFor(0.05, 0.22, 0));
  await waitUntil(
    page,
    () => {
      const s = window.__chahan.debugState();
      const q = s.pose.q;
      const xUp = 2 * (q[0] * q[1] + q[3] * q[2]); // y of the pan's +x axis
      return Math.abs(s.pose.p[0] - 0.05) < 0.005 && Math.abs(s.pose.p[1] - 0.22) < 0.005 && Math.abs(xUp) < 0.02;
    },
    null,
    60_000,
    'the pan held level at (0.05, 0.22, 0) by the controller',
  );
  // Calibrating spilled rice (the pan hung at an unknown angle): press B on the controller,
  // which resets the rice, and check it is all back in the pan.
  await page.evaluate(() => window.__chahanXR.controllers.right.updateButtonValue('b-button', 1));
  await waitUntil(page, () => Math.abs(Number(document.querySelector('[data-testid=volume-pan]').dataset.m3) - 8e-4) < 1e-9, null, 30_000, 'B to reset the rice');
  await page.evaluate(() => window.__chahanXR.controllers.right.updateButtonValue('b-button', 0));
  // Pour: rotate and move the controller in small steps (a hand moves continuously).
  for (let k = 1; k <= 8; k++) {
    await setController(controllerFor(0.05 + 0.01 * k, 0.22, (k / 8) * 1.45));
    await page.waitForTimeout(400);
  }
  const tilted = await page.evaluate(() => window.__chahan.debugState().pose);
  // +x axis of the pan in world: its y component < 0 means the plate side went down.
  const q = tilted.q;
  const xy = 2 * (q[0] * q[1] + q[3] * q[2]);
  assert(xy < -0.5, `rotating the controller tilted the pan toward the plate (x-axis y = ${xy.toFixed(3)})`);
  await waitUntil(page, () => Number(document.querySelector('[data-testid=volume-plate]').dataset.m3) > 5e-6, null, 150_000, 'rice on the plate (> 5 mL)');
  // Lift the pan back, level, off to the side, so the headset view shows the rice on the plate.
  for (let k = 1; k <= 4; k++) {
    await setController(controllerFor(0.13 - 0.06 * k, 0.22 + 0.02 * k, 1.45 * (1 - k / 4)));
    await page.waitForTimeout(400);
  }
  await page.waitForTimeout(2500);
  const path = await screenshot(page, 'e2e-xr-spill.png');
  const v = await volumes(page);
  // End the session as a headset would (the app must return to the desktop view).
  await page.evaluate(() => window.__chahanXR.activeSession?.end());
  await waitUntil(page, () => !window.__chahan.debugState().presenting, null, 20_000, 'the desktop view after the session ended');
  const label = await page.textContent('[data-testid=enter-vr]');
  assert(label === 'Enter VR', `the VR button is back to "Enter VR" (got ${label})`);
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { screenshot: path, note: `plate ${(v.plate * 1e6).toFixed(1)} mL via the XR controller` };
}
