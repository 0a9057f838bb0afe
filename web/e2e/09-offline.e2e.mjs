/**
 * Offline and installable: load once, the service worker caches the app, the model and the
 * shipped recordings; then the server goes away (really offline: its port refuses connections)
 * and a reload still runs the simulation and lists the recordings. Uses its own preview server,
 * since stopping the shared one would take the other tests offline too.
 */
import { startPreview } from '../scripts/lib/harness.mjs';
import { assert, waitUntil } from './util.mjs';

export const name = 'offline: load, lose the network, reload, it still runs (service worker, manifest)';
export const browsers = ['chromium', 'firefox'];

export async function run(ctx) {
  const server = await startPreview();
  const page = await ctx.context.newPage();
  try {
    await page.goto(`${server.url}?quality=low`);
    await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 90_000 });
    const manifest = await page.evaluate(async () => {
      const href = document.querySelector('link[rel=manifest]')?.getAttribute('href');
      return href ? (await fetch(href)).json() : null;
    });
    assert(manifest?.name && manifest.start_url && manifest.icons?.length && manifest.display, `a web app manifest with name, start_url, icons, display (${JSON.stringify(manifest)?.slice(0, 80)})`);
    // Installed and activated: everything precached.
    await waitUntil(page, () => navigator.serviceWorker?.controller !== null || navigator.serviceWorker.ready.then(() => true), null, 60_000, 'the service worker');
    await page.evaluate(() => navigator.serviceWorker.ready);
    const cached = await page.evaluate(async () => {
      const keys = await (await caches.open('chahan-v1')).keys();
      return keys.map((r) => new URL(r.url).pathname);
    });
    assert(cached.some((p) => p.endsWith('/chahan.wasm')), `the model is cached (${cached.length} entries)`);
    assert(cached.some((p) => p.endsWith('/recordings/tip-out.jsonl')), 'the shipped recordings are cached');
    assert(cached.some((p) => /\/assets\/.*\.js$/.test(p)), 'the bundle is cached');
    assert(cached.filter((p) => /\/assets\/noto-sans-jp-subset-\d+-.*\.woff2$/.test(p)).length === 2, 'the Japanese font subset (both weights) is cached');
    assert(cached.some((p) => p.endsWith('/fonts/OFL.txt')), 'the font’s licence is cached');

    await server.close(); // offline from here on
    const refused = await page.evaluate(() => fetch(`/no-such-file-${Math.random()}`).then(() => false, () => true));
    assert(refused, 'the network is really gone (an uncached URL fails)');
    await page.reload();
    await page.waitForFunction(() => document.body.dataset.ready === '1' || !!document.getElementById('fatal'), null, { timeout: 90_000 });
    assert(!(await page.$('#fatal')), 'offline reload: no fatal message');
    const t0 = await page.evaluate(() => window.__chahan.primary.sim.time());
    await waitUntil(page, (t0) => window.__chahan.primary.sim.time() > t0 + 0.2, t0, 60_000, 'the simulation to run offline');
    await waitUntil(page, () => document.querySelectorAll('[data-testid=shipped-recordings] option').length > 1, null, 30_000, 'the shipped recordings listed offline');
    const font = await page.evaluate(() => [...document.fonts].filter((f) => f.family.includes('Chahan Noto Sans JP')).map((f) => f.status));
    assert(font.length === 2 && font.every((s) => s === 'loaded'), `offline: the Japanese font loads from the cache (${JSON.stringify(font)})`);
    return { note: `${cached.length} cached entries; offline reload runs` };
  } finally {
    await page.close();
    await server.close().catch(() => {});
  }
}
