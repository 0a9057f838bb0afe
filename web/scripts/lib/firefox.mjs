/**
 * Debian's Firefox ESR (/usr/bin/firefox-esr, or FIREFOX_PATH) driven by puppeteer-core over
 * WebDriver BiDi — never a downloaded browser. Headless Firefox has no WebGL (Mozilla bug
 * 1375585), so it runs headed on a private Xvfb display (Debian's xvfb) unless DISPLAY is set
 * by the caller; its WebGL then runs on Mesa's llvmpipe (software).
 *
 * The pages it hands out are wrapped in the few Playwright-style calls the shared e2e tests use
 * (goto, waitForFunction(fn, arg, opts), textContent, selectOption, waitForTimeout, mouse,
 * keyboard, screenshot, addInitScript, isVisible, setViewportSize, fill), so one test file runs in both browsers.
 */
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import puppeteer from 'puppeteer-core';

export function firefoxPath() {
  const p = process.env.FIREFOX_PATH ?? '/usr/bin/firefox-esr';
  if (!existsSync(p)) throw new Error(`${p} not found: install Debian's Firefox ESR (apt-get install -y firefox-esr xvfb) or set FIREFOX_PATH`);
  return p;
}

/** Starts Xvfb on a free display number; returns { display, close }. */
async function startXvfb(width, height) {
  if (!existsSync('/usr/bin/Xvfb')) throw new Error('Xvfb not found (headless Firefox has no WebGL): apt-get install -y xvfb');
  const x = spawn('/usr/bin/Xvfb', ['-displayfd', '1', '-screen', '0', `${width}x${height}x24`, '-nolisten', 'tcp'], { stdio: ['ignore', 'pipe', 'ignore'] });
  const display = await new Promise((resolve, reject) => {
    x.once('error', reject);
    x.once('exit', (code) => reject(new Error(`Xvfb exited (${code})`)));
    x.stdout.once('data', (d) => resolve(`:${String(d).trim()}`));
  });
  x.removeAllListeners('exit');
  return { display, close: () => x.kill() };
}

/** Wraps a puppeteer Page in the Playwright-style calls the e2e tests use. */
function wrapPage(page, downloads) {
  const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
  const w = {
    raw: page,
    browserName: 'firefox',
    goto: (url) => page.goto(url, { waitUntil: 'load', timeout: 120_000 }),
    evaluate: (fn, arg) => page.evaluate(fn, arg),
    waitForFunction: (fn, arg, opts = {}) => page.waitForFunction(fn, { timeout: opts.timeout ?? 30_000, polling: opts.polling ?? 100 }, arg),
    waitForSelector: (sel, opts = {}) => page.waitForSelector(sel, { timeout: opts.timeout ?? 30_000, hidden: opts.state === 'detached' || opts.state === 'hidden', visible: opts.state === 'visible' }),
    isVisible: (sel) => page.evaluate((sel) => { const e = document.querySelector(sel); return !!e && e.getClientRects().length > 0 && getComputedStyle(e).visibility !== 'hidden'; }, sel),
    setViewportSize: ({ width, height }) => page.setViewport({ width, height }),
    fill: (sel, value) => page.$eval(sel, (e, v) => { e.value = v; e.dispatchEvent(new Event('input', { bubbles: true })); e.dispatchEvent(new Event('change', { bubbles: true })); }, value),
    waitForTimeout: sleep,
    textContent: (sel) => page.$eval(sel, (e) => e.textContent),
    $: (sel) => page.$(sel),
    $$eval: (sel, fn) => page.$$eval(sel, fn),
    click: (sel) => page.$eval(sel, (e) => e.click()),
    selectOption: (sel, value) => page.select(sel, typeof value === 'string' ? value : value.value),
    addInitScript: (fn, arg) => page.evaluateOnNewDocument(fn, arg),
    screenshot: ({ path }) => page.screenshot({ path }),
    mouse: page.mouse,
    keyboard: page.keyboard,
    setOffline: (offline) => page.setOfflineMode(offline),
    reload: () => page.reload({ waitUntil: 'load', timeout: 120_000 }),
    on: (ev, cb) => {
      if (ev === 'console') page.on('console', (m) => cb({ type: () => m.type(), text: () => m.text() }));
      else if (ev === 'pageerror') page.on('pageerror', cb);
    },
    close: () => page.close(),
    downloads,
  };
  return w;
}

/** Launches Firefox with a fresh profile; returns { context, close } like launchBrowser(). */
export async function launchFirefox({ width = 960, height = 600 } = {}) {
  const profile = mkdtempSync(join(tmpdir(), 'chahan-firefox-'));
  const xvfb = process.env.DISPLAY ? null : await startXvfb(width + 100, height + 200);
  const browser = await puppeteer.launch({
    browser: 'firefox',
    executablePath: firefoxPath(),
    headless: false,
    userDataDir: profile,
    defaultViewport: { width, height },
    env: { ...process.env, ...(xvfb ? { DISPLAY: xvfb.display } : {}) },
    extraPrefsFirefox: {
      // Automation: no first-run pages, no update checks, keep rAF going when not focused.
      'browser.shell.checkDefaultBrowser': false,
      'app.update.enabled': false,
      'dom.min_background_timeout_value': 4,
      'browser.download.folderList': 2,
      'browser.download.dir': profile,
      'browser.helperApps.neverAsk.saveToDisk': 'application/x-ndjson,text/csv',
    },
  });
  const pages = new Set();
  const context = {
    browserName: 'firefox',
    async newPage() {
      const p = wrapPage(await browser.newPage(), profile);
      pages.add(p);
      return p;
    },
    pages: () => [...pages],
  };
  return {
    context,
    close: async () => {
      await browser.close().catch(() => {});
      xvfb?.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}
