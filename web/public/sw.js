/*
 * Chahan's service worker: a learner who has opened the app once can open it again without a
 * network (issue 12). On install it caches the app shell (index.html, the bundle's files listed
 * in precache.json, written by the build), the WebAssembly model and the shipped recordings.
 * Requests go to the network first, so a connected learner always gets the current version,
 * and fall back to the cache when the network fails; every successful same-origin GET
 * refreshes its cached copy.
 */
const CACHE = 'chahan-v1';

async function precacheList() {
  const list = ['./', 'index.html', 'chahan.wasm', 'manifest.webmanifest', 'icon.svg', 'recordings/index.json', 'fonts/OFL.txt'];
  try {
    const bundle = await (await fetch('precache.json', { cache: 'no-store' })).json();
    list.push(...bundle.files);
  } catch {
    // dev server: no bundle list; runtime caching still covers what the page loads
  }
  try {
    const rec = await (await fetch('recordings/index.json', { cache: 'no-store' })).json();
    list.push(...rec.files.map((f) => `recordings/${f}`));
  } catch {
    // no shipped recordings
  }
  return list;
}

self.addEventListener('install', (event) => {
  event.waitUntil(
    (async () => {
      const cache = await caches.open(CACHE);
      // One by one: a missing optional file must not fail the whole install.
      await Promise.all((await precacheList()).map((url) => cache.add(new Request(url, { cache: 'reload' })).catch(() => {})));
      await self.skipWaiting();
    })(),
  );
});

self.addEventListener('activate', (event) => {
  event.waitUntil(
    (async () => {
      for (const key of await caches.keys()) if (key !== CACHE) await caches.delete(key);
      await self.clients.claim();
    })(),
  );
});

self.addEventListener('fetch', (event) => {
  const req = event.request;
  if (req.method !== 'GET' || new URL(req.url).origin !== self.location.origin) return;
  event.respondWith(
    (async () => {
      const cache = await caches.open(CACHE);
      try {
        const res = await fetch(req);
        if (res.ok) await cache.put(req, res.clone());
        return res;
      } catch (e) {
        // Offline: the cached copy (ignoreVary: the server varies on Origin, and a module
        // script's request carries one while the precache's did not); a page URL with a query
        // string is still the app shell.
        const hit = (await cache.match(req, { ignoreSearch: req.mode === 'navigate', ignoreVary: true })) ?? (req.mode === 'navigate' ? await cache.match('index.html') : undefined);
        if (hit) return hit;
        throw e;
      }
    })(),
  );
});
