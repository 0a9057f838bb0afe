/** Real key events tilt the pan; rice leaves the pan and lands on the plate (HUD data-m3). */
import { assert, holdKey, openApp, screenshot, volumes, waitUntil } from './util.mjs';

export const name = 'keyboard tilting spills rice out of the pan onto the plate';

export async function run(ctx) {
  const { page, errors } = await openApp(ctx);
  // Bring the pan over the plate's edge and up (L: move +x, Q: lift), then tilt toward the
  // plate (Shift+→: the fast tilt, not eased near the slide onset; e2e/16-beginner-pour holds
  // the eased →). The keyboard integrates held time, so these are target changes, not poses.
  await holdKey(page, 'KeyL', 450);
  await holdKey(page, 'KeyQ', 400);
  // Held until the target tilt passes 1.3 rad (≈ 1.2 s at the fast rate; longer where the
  // machine simulates slower than real time, as under load: a fixed 1.3 s hold then fell short).
  await page.keyboard.down('Shift');
  await page.keyboard.down('ArrowRight');
  await waitUntil(page, () => window.__chahan.control.tiltZ < -1.3, null, 30_000, 'Shift+→ to tilt the pan past 1.3 rad');
  await page.keyboard.up('ArrowRight');
  await page.keyboard.up('Shift');
  await waitUntil(page, () => document.querySelector('[data-testid=device]').textContent === 'keyboard', null, 10_000, 'the HUD to show keyboard input');
  await waitUntil(page, () => Number(document.querySelector('[data-testid=volume-plate]').dataset.m3) > 5e-6, null, 150_000, 'rice on the plate (> 5 mL)');
  const path = await screenshot(page, 'e2e-keyboard-spill.png');
  const v = await volumes(page);
  assert(v.pan < 8e-4 - 5e-6, `rice left the pan (pan = ${v.pan})`);
  assert(v.plate > 5e-6, `rice on the plate (plate = ${v.plate})`);
  const total = v.pan + v.air + v.plate + v.counter;
  assert(Math.abs(total - 8e-4) / 8e-4 < 1e-6, `HUD volumes add up to the initial 800 mL (${total})`);
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { screenshot: path, note: `pan ${(v.pan * 1e6).toFixed(1)} mL, plate ${(v.plate * 1e6).toFixed(1)} mL, counter ${(v.counter * 1e6).toFixed(1)} mL` };
}
