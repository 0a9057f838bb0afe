/**
 * A pour that looks poured (issue 22, item 10): while the pan is tilted until rice spills, the
 * drawn free-fall grains (the meshes' instances, read back and put into the pan's frame)
 *   - are never above the pan's lip,
 *   - leave over the stretch of rim the spill uses (their spread along the rim is at least that
 *     stretch's width: the rim points with rice on the side the spill leaves by),
 *   - are of varied size (a sheet of grains, not one particle's look repeated),
 * where it lands on the plate it is heaped (the model's landing columns once stood 15–40 cm
 * tall for a second, drawn as thin streaks on the plate; it now rolls landing rice down what
 * is steeper than repose), and when frames are slow (adaptive quality fed slow frame times) fewer of the model's
 * particles in the air are drawn.
 */
import { assert, openApp, screenshot } from './util.mjs';

export const name = 'a pour leaves over the spilling stretch of rim as a sheet of varied grains, never above the lip; fewer drawn when frames are slow';
export const browsers = ['chromium', 'firefox'];

/** What is drawn of the free fall, in the pan's frame, against the model's own. */
function measure() {
  const a = window.__chahan;
  const view = a.primary.view;
  const sim = a.primary.sim;
  const shape = sim.shape(0);
  const lip = shape.wallHeightM;
  let R = 0;
  for (let i = 0; i < shape.outlineXZ.length; i += 2) R = Math.max(R, Math.hypot(shape.outlineXZ[i], shape.outlineXZ[i + 1]));
  const rig = view.panRig;
  rig.updateMatrix();
  const inv = rig.matrix.clone().invert().elements; // sim frame (the view's root) → pan frame
  const toPan = (x, y, z) => [inv[0] * x + inv[4] * y + inv[8] * z + inv[12], inv[1] * x + inv[5] * y + inv[9] * z + inv[13], inv[2] * x + inv[6] * y + inv[10] * z + inv[14]];
  // The model's free fall: its mean exit direction around the pan's axis.
  const ff = sim.freeFall();
  let cx = 0;
  let cz = 0;
  for (let i = 0; i < ff.count; i++) {
    const p = toPan(ff.data[4 * i], ff.data[4 * i + 1], ff.data[4 * i + 2]);
    const r = Math.hypot(p[0], p[2]) || 1;
    cx += p[0] / r;
    cz += p[2] / r;
  }
  const phi = Math.atan2(cz, cx);
  const wrap = (t) => Math.atan2(Math.sin(t), Math.cos(t));
  // The spilling stretch: the rim points on that side (within 60°) whose rice stands at least
  // half as high as the highest there (the run of rim the pile meets).
  const body = sim.body(0);
  const h = shape.spacingM;
  const rim = [];
  for (let i = 0; i < body.count; i++) {
    const x = body.latticeXZ[2 * i];
    const z = body.latticeXZ[2 * i + 1];
    const d = wrap(Math.atan2(z, x) - phi);
    if (Math.hypot(x, z) >= R - 1.5 * h && Math.abs(d) <= Math.PI / 3) rim.push([d, body.height[i]]);
  }
  const top = Math.max(0, ...rim.map((p) => p[1]));
  let sMin = Infinity;
  let sMax = -Infinity;
  for (const [d, hh] of rim) {
    if (!(top > 0.0005) || hh < 0.5 * top) continue;
    sMin = Math.min(sMin, d);
    sMax = Math.max(sMax, d);
  }
  const stretchM = sMax >= sMin ? (sMax - sMin) * R + h : 0;
  // The drawn grains.
  const drawn = view.ff;
  let count = 0;
  let above = 0;
  let worst = -Infinity;
  let dMin = Infinity;
  let dMax = -Infinity;
  const sizes = [];
  for (const mesh of drawn.meshes) {
    const e = mesh.instanceMatrix.array;
    for (let j = 0; j < mesh.count; j++) {
      const o = 16 * j;
      const p = toPan(e[o + 12], e[o + 13], e[o + 14]);
      const size = Math.cbrt(Math.hypot(e[o], e[o + 1], e[o + 2]) * Math.hypot(e[o + 4], e[o + 5], e[o + 6]) * Math.hypot(e[o + 8], e[o + 9], e[o + 10]));
      count++;
      // Sizes of the grains one sees: the model also lets go slivers of its carry (under a
      // millimetre) that are drawn to scale, too small to see.
      if (size > 0.3 * h) sizes.push(size);
      worst = Math.max(worst, p[1] - lip);
      if (p[1] > lip + 0.001) above++;
      const r = Math.hypot(p[0], p[2]);
      if (r > R - 0.01 && r < R + 0.08 && p[1] > lip - 0.08) {
        const d = wrap(Math.atan2(p[2], p[0]) - phi);
        dMin = Math.min(dMin, d);
        dMax = Math.max(dMax, d);
      }
    }
  }
  // Where it lands: the plate's drawn rice mesh (plate frame) against the model's heights there.
  const plateGeom = view.rigs[1].field.mesh.geometry.getAttribute('position');
  let plateDrawnM = 0;
  for (let i = 0; i < plateGeom.count; i++) plateDrawnM = Math.max(plateDrawnM, plateGeom.getY(i));
  const plate = sim.body(1);
  let plateModelM = 0;
  for (let i = 0; i < plate.count; i++) plateModelM = Math.max(plateModelM, plate.height[i]);
  const mean = sizes.reduce((s, x) => s + x, 0) / Math.max(1, sizes.length);
  const sd = Math.sqrt(sizes.reduce((s, x) => s + (x - mean) ** 2, 0) / Math.max(1, sizes.length));
  return { model: ff.count, airModel: sim.airborne().count, drawn: count, airDrawn: view.air.count, above, worstAboveMm: worst * 1000, spreadM: dMax >= dMin ? (dMax - dMin) * R : 0, stretchM, sizeCv: mean > 0 ? sd / mean : 0, level: a.quality.level, plateDrawnM, plateModelM, seen: sizes.length, sizeMaxMm: 1000 * Math.max(0, ...sizes), sizeMedMm: 1000 * (sizes.sort((x, y) => x - y)[sizes.length >> 1] ?? 0), plateM3: sim.volumes().plate };
}

/** Holds → until the model has rice falling, lets go (the pan stays tilted), then samples frames. */
async function pour(page, frames) {
  await page.keyboard.down('ArrowRight');
  await page.waitForFunction(() => window.__chahan.primary.sim.freeFall().count >= 6, null, { timeout: 150_000, polling: 'raf' });
  await page.keyboard.up('ArrowRight');
  const samples = [];
  for (let k = 0; k < frames; k++) {
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    samples.push(await page.evaluate(measure));
  }
  return samples.filter((s) => s.model >= 6 && s.stretchM > 0);
}

/**
 * Sizes vary (judged on a dozen grains or more): drawn at 0.65–1.35 × their size, grains of one
 * model size have a CV of 0.20 in expectation, but a dozen grains give it ±0.04 (a CI run in
 * Firefox saw 0.14 of 14); one size for all, as before, gave 0.06.
 */
const sizesOk = (s) => s.seen < 12 || s.sizeCv >= 0.1;

async function refill(page) {
  await page.keyboard.press('Backspace');
  await page.waitForFunction(() => {
    const d = window.__chahan.debugState();
    return Math.abs(d.volumes.pan - d.volumes.initial) < 1e-9 && Math.abs(d.pose.q[2]) < 1e-9 && window.__chahan.primary.sim.freeFall().count === 0;
  }, null, { timeout: 30_000, polling: 250 });
}

export async function run(ctx) {
  const { page, errors } = await openApp(ctx);
  const poured = await pour(page, 8);
  const shot = await screenshot(page, 'e2e-pour-sheet.png');
  const show = (s) => `model ${s.model}, drawn ${s.drawn}, above lip ${s.above} (worst ${s.worstAboveMm.toFixed(1)} mm), spread ${(s.spreadM * 100).toFixed(1)} cm vs stretch ${(s.stretchM * 100).toFixed(1)} cm, size CV ${s.sizeCv.toFixed(2)} of ${s.seen} (median ${s.sizeMedMm.toFixed(1)} mm, largest ${s.sizeMaxMm.toFixed(1)} mm), plate ${(s.plateM3 * 1e6).toFixed(0)} mL drawn ${(s.plateDrawnM * 100).toFixed(1)} cm high (model's tallest point ${(s.plateModelM * 100).toFixed(1)} cm)`;
  const note = poured.map(show).join('; ');
  assert(poured.length >= 1, `the pour was sampled while rice fell (${note})`);
  for (const s of poured) {
    assert(s.above === 0, `no drawn falling grain above the lip (${note})`);
    assert(s.drawn < 12 || s.spreadM >= 0.8 * s.stretchM, `the drawn stream spreads along the spilling stretch of rim (${note})`);
    assert(sizesOk(s), `the falling grains vary in size (${note})`);
    // The stream lands as a heap, not as columns standing taller than the pan's lip.
    assert(s.plateM3 > 400e-6 || s.plateDrawnM <= 0.064, `the rice landing on the plate is drawn heaped, not as tall columns (${note})`);
  }

  // Slow frames: from a middle rung, adaptive quality fed slow frame times steps down to its
  // lowest and draws fewer of the grains in the air. Both drawn from the same model state (the
  // view redrawn at once after each change), so the two counts compare.
  await refill(page);
  await page.evaluate(() => {
    const a = window.__chahan;
    a.quality.pin(2);
    a.applyQuality();
  });
  await pour(page, 0);
  const [a0, slow] = await page.evaluate((src) => {
    const measure = (0, eval)(`(${src})`);
    const a = window.__chahan;
    a.quality.pin(2);
    a.applyQuality();
    a.primary.view.update();
    const mid = measure();
    a.quality.pin(null);
    for (let k = 0; k < 400 && a.quality.level < a.quality.levels.length - 1; k++) if (a.quality.frame(0.5)) a.applyQuality();
    a.primary.view.update();
    return [mid, measure()];
  }, measure.toString());
  const ratio = (s) => s.drawn / Math.max(1, s.model);
  const slowNote = `level ${a0.level}: ${a0.drawn}/${a0.model} drawn; after slow frames level ${slow.level}: ${slow.drawn}/${slow.model} drawn`;
  assert(slow.level > a0.level, `slow frames step adaptive quality down (${slowNote})`);
  assert(slow.model >= 6 && ratio(slow) <= 0.8 * ratio(a0), `fewer falling grains drawn when frames are slow (${slowNote})`);
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { screenshot: shot, note: `${note}; ${slowNote}` };
}
