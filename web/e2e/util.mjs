/** Helpers shared by the e2e tests. */
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { webDir } from '../scripts/lib/harness.mjs';

export const resultsDir = join(webDir, 'test-results');
mkdirSync(resultsDir, { recursive: true });

/** Benign messages from headless Chromium/SwiftShader that are not the page's errors. */
const IGNORED = [/GPU stall due to ReadPixels/, /GL Driver Message/, /Automatic fallback to software WebGL/];

/**
 * Opens the app with `query` (quality=low and more substeps by default: SwiftShader renders a
 * few frames per second) and waits until it is running. Returns { page, errors }.
 * The first-run guide (issue 22) is marked as seen unless `guide: true`: a test of something
 * else meets the app as a returning user. With `guide: true` the page starts as a first run
 * (the guide's memory cleared once; a reload keeps what the page remembered).
 */
export async function openApp(ctx, query = '', { guide = false } = {}) {
  const page = await ctx.context.newPage();
  await page.addInitScript((guide) => {
    try {
      if (!guide) localStorage.setItem('chahan.guide', 'dismissed');
      else if (!sessionStorage.getItem('chahan.guide.fresh')) {
        sessionStorage.setItem('chahan.guide.fresh', '1');
        localStorage.removeItem('chahan.guide');
      }
    } catch {
      // storage unavailable (about:blank before the app): nothing to set
    }
  }, guide);
  const errors = [];
  page.on('console', (m) => {
    if (m.type() === 'error' && !IGNORED.some((r) => r.test(m.text()))) errors.push(`console.error: ${m.text()}`);
  });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  const sep = query.includes('?') ? '&' : '?';
  await page.goto(`${ctx.url}${query}${sep}quality=low&substeps=30&budget=400`);
  await page.waitForFunction(() => document.body.dataset.ready === '1' || !!document.getElementById('fatal'), null, { timeout: 90_000 });
  return { page, errors };
}

export async function volumes(page) {
  return page.evaluate(() => {
    const read = (k) => Number(document.querySelector(`[data-testid=volume-${k}]`).dataset.m3);
    return { pan: read('pan'), air: read('air'), plate: read('plate'), counter: read('counter') };
  });
}

/** Polls `fn` (a page function) until it returns truthy; fails after timeoutMs (safety net). */
export async function waitUntil(page, fn, arg, timeoutMs, what) {
  try {
    return await page.waitForFunction(fn, arg, { timeout: timeoutMs, polling: 250 });
  } catch (e) {
    throw new Error(`timed out waiting for ${what}: ${e.message.split('\n')[0]}`);
  }
}

export function assert(cond, msg) {
  if (!cond) throw new Error(`assertion failed: ${msg}`);
}

/** Holds a key for `ms` of page time (real key events through the browser's input pipeline). */
export async function holdKey(page, code, ms) {
  await page.keyboard.down(code);
  await page.waitForTimeout(ms);
  await page.keyboard.up(code);
}

export async function screenshot(page, name) {
  const path = join(resultsDir, name);
  await page.screenshot({ path, timeout: 120_000 });
  return path;
}

// --- rigid transforms in plain JS (x, y, z, w quaternions) for driving the emulated controller
export function qmul(a, b) {
  return [
    a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
    a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
    a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
    a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2],
  ];
}
export const qconj = (q) => [-q[0], -q[1], -q[2], q[3]];
export function qrot(q, v) {
  const r = qmul(qmul(q, [v[0], v[1], v[2], 0]), qconj(q));
  return [r[0], r[1], r[2]];
}
export const qaxis = (axis, a) => [axis[0] * Math.sin(a / 2), axis[1] * Math.sin(a / 2), axis[2] * Math.sin(a / 2), Math.cos(a / 2)];
export function pmul(a, b) {
  const r = qrot(a.q, b.p);
  return { p: [a.p[0] + r[0], a.p[1] + r[1], a.p[2] + r[2]], q: qmul(a.q, b.q) };
}
export function pinv(a) {
  const qi = qconj(a.q);
  const p = qrot(qi, a.p);
  return { p: [-p[0], -p[1], -p[2]], q: qi };
}
