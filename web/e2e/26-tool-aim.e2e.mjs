/**
 * Tools you can aim (issue 22, item 7), with real keys: the held tool is named on screen (the
 * HUD's "holding" row, with what moves it), a contact marker sits on the rice below it and
 * reports the gap; the ladle is taken up just above the rice, so a short dip (Z for 0.5 s)
 * reaches it; a spatula held low and pushed towards the plate (V for 4.8 s) stops inside the
 * pan's wall — its drawn blade never outside the pan's inner radius below the rim — and pushes
 * under 5 % of the serving over the rim (the pile it drives against the wall); lifted over the rim, moved over the plate and dipped, it stays above the
 * plate.
 */
import { assert, holdKey, openApp, screenshot, volumes, waitUntil } from './util.mjs';

export const name = 'tools you can aim: named on screen, a contact marker, the ladle starts just above the rice, never through the wall or the plate';
export const browsers = ['chromium', 'firefox'];

const contact = (page) => page.evaluate(() => {
  const a = window.__chahan;
  const c = typeof a.toolContact === 'function' ? a.toolContact() : null;
  const s = a.debugState();
  const row = document.querySelector('[data-testid=tool-held]');
  return { c, offset: s.toolOffset, held: row && row.closest('.row') && !row.closest('.row').hidden ? row.textContent : '' };
});

/**
 * The drawn spatula blade's corners (its mesh's geometry box through its world matrix) in the
 * pan's frame: the farthest from the pan's axis and the lowest, m. Independent of the app's bounds.
 */
const blade = (page) => page.evaluate(() => {
  const a = window.__chahan;
  const w = a.primary;
  const m = w.simRoot.getObjectByName('spatula').children[0];
  m.updateWorldMatrix(true, false);
  w.simRoot.updateWorldMatrix(true, false);
  const inv = w.simRoot.matrixWorld.clone().invert();
  if (!m.geometry.boundingBox) m.geometry.computeBoundingBox();
  const bb = m.geometry.boundingBox;
  const pan = w.sim.body(0).pose;
  let r = 0;
  let low = Infinity;
  for (let c = 0; c < 8; c++) {
    const v = bb.min.clone().set(c & 1 ? bb.max.x : bb.min.x, c & 2 ? bb.max.y : bb.min.y, c & 4 ? bb.max.z : bb.min.z);
    v.applyMatrix4(m.matrixWorld).applyMatrix4(inv);
    r = Math.max(r, Math.hypot(v.x - pan[0], v.z - pan[2]));
    low = Math.min(low, v.y - pan[1]);
  }
  return { r, low };
});

/** The pan's inner radius and wall height from the model's own shape (m). */
const panShape = (page) => page.evaluate(() => {
  const sh = window.__chahan.primary.sim.shape(0);
  let r = 0;
  for (let i = 0; i + 1 < sh.outlineXZ.length; i += 2) r = Math.max(r, Math.hypot(sh.outlineXZ[i], sh.outlineXZ[i + 1]));
  return { r, wall: sh.wallHeightM };
});

export async function run(ctx) {
  const { page, errors } = await openApp(ctx);
  const shots = [];
  const { r: R, wall } = await panShape(page);

  // 1. The spatula: named, and marked on the rice.
  await page.keyboard.press('KeyH');
  await waitUntil(page, () => /spatula/.test(document.querySelector('[data-testid=tool-held]')?.textContent ?? ''), null, 20_000, 'the HUD to name the spatula');
  let s = await contact(page);
  assert(/spatula/.test(s.held) && /keys/.test(s.held), `the HUD says which tool is held and what moves it (${s.held})`);

  // 2. The ladle starts just above the rice; a short dip reaches it.
  await page.keyboard.press('KeyH');
  await waitUntil(page, () => /ladle/.test(document.querySelector('[data-testid=tool-held]')?.textContent ?? ''), null, 20_000, 'the HUD to name the ladle');
  await page.waitForTimeout(800);
  s = await contact(page);
  assert(s.c && s.c.visible, `a contact marker is drawn under the ladle (${JSON.stringify(s.c)})`);
  assert(s.c.gapM >= 0 && s.c.gapM <= 0.03, `the ladle starts just above the rice (gap ${(s.c.gapM * 100).toFixed(1)} cm, want 0–3 cm)`);
  shots.push(await screenshot(page, 'e2e-tool-aim-ladle.png'));
  await holdKey(page, 'KeyZ', 500);
  await page.waitForTimeout(600);
  s = await contact(page);
  const v0 = await volumes(page);
  void v0;
  assert(s.c.touching, `0.5 s of Z brings the ladle into the rice (gap ${(s.c.gapM * 100).toFixed(1)} cm, ${JSON.stringify(v0)})`);
  assert(/in the rice/.test(s.held), `the HUD says the tool is in the rice (${s.held})`);

  // 3. The spatula, low, pushed towards the plate: stopped by the wall, no rice over the rim.
  await page.keyboard.press('KeyH'); // none
  await page.keyboard.press('KeyH'); // spatula
  await page.waitForTimeout(500);
  await holdKey(page, 'KeyZ', 2500);
  shots.push(await screenshot(page, 'e2e-tool-aim-spatula-in-rice.png'));
  const before = await volumes(page);
  await page.keyboard.down('KeyV');
  let overMl = 0;
  let maxTip = -Infinity;
  let lowest = Infinity;
  for (let k = 0; k < 16; k++) {
    await page.waitForTimeout(300);
    const b = await blade(page);
    lowest = Math.min(lowest, b.low);
    // Below the rim the blade must stay inside the pan's wall.
    if (b.low < wall) maxTip = Math.max(maxTip, b.r);
  }
  await page.keyboard.up('KeyV');
  await page.waitForTimeout(1000);
  shots.push(await screenshot(page, 'e2e-tool-aim-at-wall.png'));
  const v = await volumes(page);
  assert(lowest < wall / 2, `the spatula was pushed low, in the rice (its blade ${(lowest * 100).toFixed(1)} cm above the floor)`);
  assert(maxTip <= R, `held low, the spatula's blade stays inside the pan's wall (reached ${(maxTip * 100).toFixed(1)} cm from the centre, wall at ${(R * 100).toFixed(1)} cm)`);
  const over = v.counter + v.plate - before.counter - before.plate;
  // The blade stops short of the wall; what it piles against the wall may still spill over the
  // rim in the model (a pile above the 6.4 cm wall): measured ~24 mL of 800 (146 mL, with the
  // blade through the wall, before). Held to 5 % of the serving.
  overMl = over * 1e6;
  assert(over < 0.05 * 800e-6, `little rice pushed over the rim (counter (counter ${(before.counter * 1e6).toFixed(1)} → ${(v.counter * 1e6).toFixed(1)} mL, plate ${(before.plate * 1e6).toFixed(1)} → ${(v.plate * 1e6).toFixed(1)} mL)`);

  // 4. Over the rim, over the plate, down: it stops above the plate.
  await holdKey(page, 'KeyX', 4000);
  await holdKey(page, 'KeyV', 4000);
  await holdKey(page, 'KeyZ', 4000);
  await page.waitForTimeout(600);
  s = await contact(page);
  assert(s.offset[0] > R, `the spatula went over to the plate (x ${(s.offset[0] * 100).toFixed(1)} cm)`);
  assert(s.c.visible && s.c.gapM > 0, `over the plate it stays above it (gap ${(s.c.gapM * 100).toFixed(1)} cm)`);
  assert(errors.length === 0, `no page errors: ${errors.join('; ')}`);
  await page.close();
  return { note: `ladle gap at start ≤ 3 cm, blade reached ${(maxTip * 100).toFixed(1)} of ${(R * 100).toFixed(1)} cm, ${overMl.toFixed(1)} mL pushed over the rim`, screenshot: shots.join(', ') };
}
