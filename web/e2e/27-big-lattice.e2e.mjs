/**
 * Issue 22, item 6: big lattices never stall the class. At 10⁵ points a toss stalled the page
 * (0 fps); switching back to 817 points took 27 s and began with 486 mL in the air.
 *
 * With the app's own step budget (?budget=40&substeps=6: the first wins over openApp's
 * defaults): the settings mark the lattices this machine cannot step in real time as
 * "offline (slowed)"; picked there it is stepped by a worker (src/sim/remote.ts) and, tossed, the
 * page keeps producing animation frames (no gap of 1.5 s: before, a single step stopped it for
 * 0.25–1.1 s and drawing the toss's 10⁵ grains for 5–15 s) and the HUD says the simulation is
 * slowed; switching back to ring n=16 mid-toss starts clean (nothing in the air, the whole
 * serving in the pan) within 5 s. Chromium and Firefox.
 */
import { assert, openApp, screenshot, volumes, waitUntil } from './util.mjs';

export const browsers = ['chromium', 'firefox'];

export const name = 'a 100 000-point lattice is marked offline, a toss there keeps frames coming, and switching back starts clean';

/** Longest wait between two requestAnimationFrame callbacks we accept on SwiftShader (ms). */
const MAX_GAP_MS = 1500;

const latticeSelect = (page) => page.locator('[data-testid=gui] .lil-controller').filter({ has: page.locator('.lil-name', { hasText: /^lattice$/ }) }).locator('select');

/** Picks the settings' lattice by its index (Playwright's selectOption; in Firefox's shim, the select's own change). */
async function pickLattice(page, index) {
  if (typeof page.locator === 'function') return latticeSelect(page).selectOption({ index });
  return page.evaluate((i) => {
    const s = document.querySelector('[data-testid=lattice-select]');
    s.selectedIndex = i;
    s.dispatchEvent(new Event('change', { bubbles: true }));
  }, index);
}

async function optionLabel(page, key) {
  return page.evaluate((key) => {
    const c = document.querySelector('[data-testid=lattice-select]') ?? [...document.querySelectorAll('[data-testid=gui] .lil-controller')].find((e) => e.querySelector('.lil-name')?.textContent === 'lattice')?.querySelector('select');
    const labels = [...(c?.options ?? [])].map((o) => o.textContent);
    const keys = ['ring-10', 'ring-16', 'ring-21', 'ring-26', 'square-5k', 'square-20k', 'square-50k', 'square-100k'];
    return labels[keys.indexOf(key)] ?? '';
  }, key);
}

const points = (page) => page.evaluate(() => Number(document.querySelector('[data-testid=lattice-points]')?.textContent));

export async function run(ctx) {
  const { page, errors } = await openApp(ctx, '?budget=40&substeps=6');
  // Frames as the page produces them: the longest gap since the last reset.
  await page.evaluate(() => {
    const g = (window.__gaps = { last: performance.now(), max: 0, frames: 0 });
    const tick = (t) => {
      g.max = Math.max(g.max, t - g.last);
      g.last = t;
      g.frames++;
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  const resetGaps = () => page.evaluate(() => ((window.__gaps.max = 0), (window.__gaps.frames = 0), (window.__gaps.last = performance.now())));
  const gaps = () => page.evaluate(() => ({ max: window.__gaps.max, frames: window.__gaps.frames }));

  // The settings open (closed by default at 960 × 600), the step cost measured: 100k is offline.
  await page.evaluate(() => {
    const gui = document.querySelector('[data-testid=gui]');
    if (gui.classList.contains('lil-closed')) gui.querySelector(':scope > .lil-title').click();
  });
  // Every finding is collected (the app before issue 22's item 6 fails several), then reported.
  const fails = [];
  const check = (cond, msg) => cond || fails.push(msg);
  // The judgment settles: a slow step or two while the page loads (a collection, software
  // rendering on the other core) can mark the small lattice offline until its peak fades (a
  // half-life of 30 s, sim/realtime.ts), so the labels are read once 100k is offline and ring
  // n=16 is not, or after 90 s.
  const settled = () => {
    const labels = [...(document.querySelector('[data-testid=lattice-select]')?.options ?? [])].map((o) => o.textContent);
    return labels.length === 8 && /offline/.test(labels[7]) && !/offline/.test(labels[1]);
  };
  await page.waitForFunction(settled, null, { timeout: 90_000, polling: 250 }).catch(() => {});
  const big = await optionLabel(page, 'square-100k');
  const small = await optionLabel(page, 'ring-16');
  check(/offline/.test(big) && /slowed/.test(big), `square ≈100k is marked "offline (slowed)": "${big}"`);
  check(!/offline/.test(small), `ring n=16 is offered as real time: "${small}"`);

  // Pick 100k in the settings and toss there.
  await pickLattice(page, 7);
  await waitUntil(page, () => Number(document.querySelector('[data-testid=lattice-points]')?.textContent) > 90_000, null, 60_000, 'the 100k lattice running');
  const shot = await screenshot(page, 'e2e-big-lattice-settings.png');
  await page.waitForTimeout(1500);
  await resetGaps();
  await page.keyboard.down('KeyT');
  await page.keyboard.up('KeyT');
  await waitUntil(page, () => Number(document.querySelector('[data-testid=volume-air]').dataset.m3) > 1e-4, null, 60_000, 'rice in the air at 100k points');
  await page.waitForTimeout(4000);
  const tossed = await gaps();
  const hud = await page.evaluate(() => document.querySelector('[data-testid=slowed]')?.textContent ?? '');
  const airMid = (await volumes(page)).air;
  const offMain = await page.evaluate(() => window.__chahan.steppedOffMainThread);
  check(offMain, 'the 100k lattice is stepped off the main thread (a worker)');
  check(tossed.frames >= 3, `frames kept coming during the toss (${tossed.frames} in ~4 s)`);
  check(tossed.max < MAX_GAP_MS, `no animation frame waited ${MAX_GAP_MS} ms or more during the toss (longest ${tossed.max.toFixed(0)} ms)`);
  check(/offline|slowed/.test(hud), `the HUD says the simulation is slowed: "${hud}"`);
  // A screenshot needs a frame: on a stalled page it times out (the app before item 6 did).
  await page.screenshot({ path: shot.replace('settings', 'toss'), timeout: 20_000 }).catch(() => fails.push('no frame for a screenshot within 20 s during the toss'));

  // Back to ring n=16, mid-toss: a clean start, quickly.
  const t0 = Date.now();
  await pickLattice(page, 1);
  await waitUntil(page, () => Number(document.querySelector('[data-testid=lattice-points]')?.textContent) === 817, null, 60_000, 'ring n=16 running');
  const switchS = (Date.now() - t0) / 1000;
  const v0 = await volumes(page);
  await page.waitForTimeout(2000);
  const v1 = await volumes(page);
  check(switchS < 5, `switching back took ${switchS.toFixed(1)} s (< 5 s)`);
  for (const [when, v] of [['at the switch', v0], ['2 s later', v1]]) {
    check(v.air === 0, `nothing in the air ${when} (${(v.air * 1e6).toFixed(1)} mL)`);
    check(Math.abs(v.pan - 8e-4) < 1e-9, `the serving in the pan ${when} (${(v.pan * 1e6).toFixed(1)} mL)`);
  }
  assert(fails.length === 0, `big lattices stall the class:\n  ${fails.join('\n  ')}`);
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { screenshot: shot, note: `100k: "${big}"${offMain ? ' (a worker steps it)' : ''}; toss: ${tossed.frames} frames, longest gap ${tossed.max.toFixed(0)} ms, ${(airMid * 1e6).toFixed(0)} mL in the air, HUD "${hud}"; back to 817 points in ${switchS.toFixed(1)} s` };
}
