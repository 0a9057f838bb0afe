/**
 * Panels never hide the food (issue 22, item 1): at 960 × 600, 1280 × 720 and a phone's
 * 390 × 844, in every state a learner meets (the first-run guide, the HUD's details open, the
 * settings open, the controls help, the heat view's legend, the toss lesson, the study's task,
 * the fried-rice lesson, side by side with and without the settings), the pan's and the
 * plate's projected bounds intersect no visible panel, lie inside their view and are not shrunk
 * to a speck. The bounds are computed here, in the page, from the meshes' geometry and world
 * matrices through the camera as it renders each view (three.js's own projection, not the
 * app's layout code). Real clicks and keys.
 */
import { assert, openApp, screenshot } from './util.mjs';

export const name = 'layout: the pan and the plate clear of every visible panel at 960×600, 1280×720, 390×844, in every state';
export const browsers = ['chromium', 'firefox'];

const SIZES = [
  [960, 600],
  [1280, 720],
  [390, 844],
];
/** The pan (with its handle) is drawn at least this wide, CSS px. */
const MIN_PAN_PX = 80;
const PANELS = '#hud, #help, #buttons, [data-testid=gui], #guide, #study, #toss-lesson, #fried-rice, #heat-legend, #labels .label';

/** The pan's and plate's drawn rectangles per view, and every visible panel's (CSS px, page). */
function measure(page) {
  return page.evaluate((sel) => {
    const app = window.__chahan;
    const stage = app.stage;
    const n = app.worlds.length;
    const W = window.innerWidth;
    const H = window.innerHeight;
    const vw = n > 1 ? Math.floor(W / n) : W;
    const views = app.worlds.map((w, i) => {
      // The camera as this view renders it: the stage's own per-view set-up where it has one
      // (a fit for the panels), else (the app before issue 22) the camera as is for one view.
      let cam = stage.camera;
      if (typeof stage.setView === 'function') {
        cam = stage.camera.clone();
        stage.setView(cam, i, n, stage.fits?.[i] ?? null);
      } else if (n > 1) {
        cam = stage.camera.clone();
        const t = Math.tan(((cam.fov / 2) * Math.PI) / 180) * Math.min(1.6, cam.aspect / (vw / H));
        cam.fov = (2 * Math.atan(t) * 180) / Math.PI;
        cam.aspect = vw / H;
        cam.updateProjectionMatrix();
      }
      cam.updateMatrixWorld();
      const rect = (obj) => {
        obj.updateWorldMatrix(true, true);
        const r = { l: Infinity, t: Infinity, r: -Infinity, b: -Infinity };
        obj.traverse((m) => {
          if (!m.isMesh || !m.visible) return;
          if (!m.geometry.boundingBox) m.geometry.computeBoundingBox();
          const bb = m.geometry.boundingBox;
          for (let c = 0; c < 8; c++) {
            const v = bb.min.clone();
            v.set(c & 1 ? bb.max.x : bb.min.x, c & 2 ? bb.max.y : bb.min.y, c & 4 ? bb.max.z : bb.min.z);
            v.applyMatrix4(m.matrixWorld).project(cam);
            const x = i * vw + ((v.x + 1) / 2) * vw;
            const y = ((1 - v.y) / 2) * H;
            r.l = Math.min(r.l, x);
            r.r = Math.max(r.r, x);
            r.t = Math.min(r.t, y);
            r.b = Math.max(r.b, y);
          }
        });
        return r;
      };
      return { label: w.label, view: { l: i * vw, t: 0, r: (i + 1) * vw, b: H }, pan: rect(w.view.panMesh), plate: rect(w.view.plateMesh) };
    });
    const panels = [...document.querySelectorAll(sel)]
      .filter((el) => getComputedStyle(el).visibility !== 'hidden')
      .map((el) => {
        const b = el.getBoundingClientRect();
        return { what: el.id ? `#${el.id}` : el.dataset.testid ?? el.className, l: b.left, t: b.top, r: b.right, b: b.bottom };
      })
      .filter((p) => p.r - p.l > 0 && p.b - p.t > 0);
    return { views, panels, settled: app.layout ? app.layout.settled : true };
  }, PANELS);
}

const overlaps = (a, b) => a.l < b.r - 0.5 && b.l < a.r - 0.5 && a.t < b.b - 0.5 && b.t < a.b - 0.5;
const fmt = (r) => `[${Math.round(r.l)},${Math.round(r.t)} – ${Math.round(r.r)},${Math.round(r.b)}]`;

/** Waits for the framing to settle (a few re-measures), then checks every view against every panel. */
async function check(page, state, failures, shots, always = false) {
  // Settled: the framing has arrived and the panels have not moved since the last look (a
  // panel that grows as its text changes is re-measured by the app within 200 ms).
  await page.waitForTimeout(500);
  let m = await measure(page);
  for (let k = 0; k < 40; k++) {
    await page.waitForTimeout(400);
    const next = await measure(page);
    const same = JSON.stringify(next.panels) === JSON.stringify(m.panels);
    m = next;
    if (same && m.settled) break;
  }
  const size = `${await page.evaluate(() => `${innerWidth}×${innerHeight}`)}`;
  const before = failures.length;
  for (const v of m.views) {
    for (const [what, r] of [['pan', v.pan], ['plate', v.plate]]) {
      const where = `${size} ${state}${m.views.length > 1 ? ` (${v.label})` : ''}: the ${what} ${fmt(r)}`;
      if (!(r.l >= v.view.l - 1 && r.r <= v.view.r + 1 && r.t >= v.view.t - 1 && r.b <= v.view.b + 1)) failures.push(`${where} leaves its view ${fmt(v.view)}`);
      for (const p of m.panels) if (overlaps(r, p)) failures.push(`${where} is under ${p.what} ${fmt(p)}`);
    }
    // Not shrunk to a speck to stay clear: at least MIN_PAN_PX wide (a half view beside the open settings leaves ~170 px).
    const w = v.pan.r - v.pan.l;
    if (!(w >= MIN_PAN_PX)) failures.push(`${size} ${state}${m.views.length > 1 ? ` (${v.label})` : ''}: the pan is drawn ${Math.round(w)} px wide, under ${MIN_PAN_PX} px`);
  }
  if (failures.length > before || always) shots.push(await screenshot(page, `e2e-layout-${size.replace('×', 'x')}-${state.replace(/[^a-z0-9]+/gi, '-')}.png`));
}

const clickIf = async (page, sel) => {
  if (await page.isVisible(sel)) await page.click(sel, { timeout: 30_000 });
};
const guiOpen = (page) => page.evaluate(() => !document.querySelector('[data-testid=gui]').classList.contains('lil-closed'));
async function setGui(page, open) {
  if ((await guiOpen(page)) !== open) await page.click('[data-testid=gui] .lil-title');
}

export async function run(ctx) {
  const failures = [];
  const shots = [];
  const t0 = Date.now();
  const log = (what) => process.env.E2E_VERBOSE && console.log(`    ${((Date.now() - t0) / 1000).toFixed(0)} s: ${what}`);
  const setDetails = (page, open) => page.evaluate((open) => {
    const d = document.querySelector('[data-testid=hud-details]');
    if (d) d.open = open;
  }, open);
  const setHelp = (page, open) => page.evaluate((open) => {
    const d = document.getElementById('help');
    if (d) d.open = open;
  }, open);

  // One view: a first run (the guide), then every panel a learner opens, at each size.
  const { page, errors } = await openApp(ctx, '', { guide: true });
  for (const [width, height] of SIZES) {
    await page.setViewportSize({ width, height });
    await setGui(page, false);
    // The first size meets the guide as a first run; later sizes bring it back by the HUD's "guide".
    if (!(await page.isVisible('[data-testid=guide]'))) await clickIf(page, '[data-testid=guide-button]');
    const guide = await page.isVisible('[data-testid=guide]');
    if (!guide) failures.push(`${width}×${height}: no first-run guide shown`);
    await check(page, guide ? 'the first-run guide' : 'first run (no guide)', failures, shots, true);
    log(`${width}×${height} guide`);
    await clickIf(page, '[data-testid=guide-close]');
    // Everything that opens in place at once: the HUD's details, the settings, the controls, the heat legend.
    await setDetails(page, true);
    await setGui(page, true);
    await setHelp(page, true);
    await page.keyboard.press('KeyU');
    await check(page, 'details, settings, controls and heat legend open', failures, shots);
    await page.keyboard.press('KeyU');
    await setDetails(page, false);
    await setHelp(page, false);
    await setGui(page, false);
    log(`${width}×${height} furniture`);
    await page.click('[data-testid=toss-lesson-button]');
    await check(page, 'toss lesson', failures, shots);
    await page.keyboard.press('Escape');
    log(`${width}×${height} toss lesson`);
    await page.click('[data-testid=study]');
    await page.fill('[data-testid=study-participant]', `P-layout-${width}`);
    await page.click('[data-testid=study-start]');
    await page.waitForSelector('[data-testid=study-next]');
    await check(page, 'study task', failures, shots);
    await page.keyboard.press('Escape');
    log(`${width}×${height} study`);
    await page.click('[data-testid=fried-rice-button]');
    await check(page, 'fried-rice lesson', failures, shots);
    await page.keyboard.press('Escape');
    log(`${width}×${height} fried rice`);
  }
  assert(errors.length === 0, `no page errors: ${errors.join('; ')}`);
  await page.close();

  // Side by side (thesis | lattice-only), the settings closed and open.
  const side = await openApp(ctx, '?compare=1');
  for (const [width, height] of SIZES) {
    await side.page.setViewportSize({ width, height });
    await setGui(side.page, false);
    await check(side.page, 'side by side', failures, shots);
    await setGui(side.page, true);
    await check(side.page, 'side by side, settings open', failures, shots, width === 960);
    log(`${width}×${height} side by side`);
  }
  assert(side.errors.length === 0, `no page errors: ${side.errors.join('; ')}`);
  await side.page.close();
  assert(failures.length === 0, `the food is covered or off screen:\n  ${failures.join('\n  ')}\n  screenshots: ${shots.join(', ')}`);
  return { note: `${SIZES.length} sizes × 7 states: the pan and the plate clear of every panel` };
}
