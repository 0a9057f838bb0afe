/**
 * Shared by the e2e tests and the screenshot tool: serve dist/ with vite's preview server on
 * 127.0.0.1 at a free port, and launch Debian's Chromium through playwright-core (never a
 * downloaded browser) with SwiftShader WebGL and a fresh profile.
 */
import { mkdtempSync, rmSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { preview } from 'vite';
import { chromium } from 'playwright-core';

export const webDir = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');

export const CHROMIUM_ARGS = [
  '--enable-unsafe-swiftshader',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--no-sandbox',
  // SwiftShader frames are slow; keep timers and rAF running in a headless "background" page.
  '--disable-background-timer-throttling',
  '--disable-renderer-backgrounding',
];

export function chromiumPath() {
  const p = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';
  if (!existsSync(p)) {
    throw new Error(`${p} not found: install Debian's chromium (apt-get install -y chromium) or set CHROMIUM_PATH`);
  }
  return p;
}

/** Starts `vite preview` on dist/ at a free port; returns { url, close }. */
export async function startPreview() {
  if (!existsSync(join(webDir, 'dist', 'index.html'))) {
    throw new Error('dist/ is missing: run `npm run build` first');
  }
  const server = await preview({
    root: webDir,
    configFile: join(webDir, 'vite.config.ts'),
    logLevel: 'warn',
    preview: { host: '127.0.0.1', port: 0, strictPort: false, open: false },
  });
  const addr = server.httpServer.address();
  const url = `http://127.0.0.1:${addr.port}/`;
  return { url, close: () => new Promise((r) => server.httpServer.close(() => r())) };
}

/** Launches Chromium with a fresh user-data dir; returns { context, close }. */
export async function launchBrowser({ width = 960, height = 600, headless = true } = {}) {
  const profile = mkdtempSync(join(tmpdir(), 'chahan-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath(),
    headless,
    args: CHROMIUM_ARGS,
    viewport: { width, height },
    deviceScaleFactor: 1,
    acceptDownloads: true,
  });
  return {
    context,
    close: async () => {
      await context.close().catch(() => {});
      rmSync(profile, { recursive: true, force: true });
    },
  };
}
