#!/usr/bin/env node
/**
 * The package as a user gets it: `npm pack`, the tarball installed into a fresh scratch project
 * (with three and vite), examples/minimal-three written into it, `vite build`, served, opened
 * in Debian's Chromium (SwiftShader WebGL, a fresh profile; never a downloaded browser), the
 * pan tilted with real mouse events until rice has left it; the pixels must change and the
 * volume books stay closed.
 *
 * Screenshots (before.png, after.png) go to packages/chahan/test-results/ (or $CHAHAN_E2E_OUT).
 * Env: CHROMIUM_PATH (default /usr/bin/chromium), CHAHAN_E2E_KEEP=1 keeps the scratch project.
 */
import { spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { createServer } from 'node:http';
import { tmpdir } from 'node:os';
import { dirname, extname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const pkgDir = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const repo = resolve(pkgDir, '..', '..');
const example = join(repo, 'examples', 'minimal-three');
const outDir = process.env.CHAHAN_E2E_OUT ?? join(pkgDir, 'test-results');
const chromiumPath = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';
const t0 = Date.now();
const log = (msg) => console.log(`[e2e-pack ${((Date.now() - t0) / 1000).toFixed(1)}s] ${msg}`);

function run(cmd, args, cwd) {
  log(`${cmd} ${args.join(' ')}  (in ${cwd})`);
  const r = spawnSync(cmd, args, { cwd, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
  if (r.status !== 0) throw new Error(`${cmd} ${args.join(' ')} failed (${r.status}):\n${r.stdout}\n${r.stderr}`);
  return r.stdout;
}
function assert(cond, msg) {
  if (!cond) throw new Error(`assertion failed: ${msg}`);
}

if (!existsSync(chromiumPath)) throw new Error(`${chromiumPath} not found: install Debian's chromium (apt-get install -y chromium) or set CHROMIUM_PATH`);
mkdirSync(outDir, { recursive: true });
const scratch = mkdtempSync(join(tmpdir(), 'chahan-e2e-pack-'));
let server;
let context;
const profile = mkdtempSync(join(tmpdir(), 'chahan-e2e-chromium-'));
try {
  // 1. npm pack (prepack builds dist/: tsc + chahan.wasm).
  const packOut = run('npm', ['pack', '--json', '--pack-destination', scratch], pkgDir);
  const packed = JSON.parse(packOut.slice(packOut.search(/^\[\s*$/m))); // after prepack's own output
  const tarball = join(scratch, packed[0].filename);
  const files = packed[0].files.map((f) => f.path);
  log(`${packed[0].filename}: ${files.length} files, ${(packed[0].size / 1024).toFixed(0)} KiB`);
  for (const f of ['dist/index.js', 'dist/index.d.ts', 'dist/three.js', 'dist/three.d.ts', 'dist/chahan.wasm', 'README.md', 'package.json']) {
    assert(files.includes(f), `the tarball holds ${f}`);
  }
  assert(!files.some((f) => f.startsWith('src/') || f.startsWith('test/')), 'the tarball holds no sources or tests');

  // 2. A fresh project: the tarball, three and vite (from npm's cache when it has them).
  const app = join(scratch, 'app');
  mkdirSync(app);
  const examplePkg = JSON.parse(readFileSync(join(example, 'package.json'), 'utf8'));
  const devDeps = JSON.parse(readFileSync(join(pkgDir, 'package.json'), 'utf8')).devDependencies;
  writeFileSync(join(app, 'package.json'), JSON.stringify({
    name: 'chahan-e2e-scratch',
    private: true,
    type: 'module',
    dependencies: { chahan: `file:${tarball}`, three: examplePkg.dependencies.three },
    devDependencies: { vite: examplePkg.devDependencies.vite, typescript: devDeps.typescript, '@types/three': devDeps['@types/three'] },
  }, null, 1));
  // A TypeScript user: the package's .d.ts files type a program, and catch a wrong type.
  writeFileSync(join(app, 'check.ts'), [
    "import { ChahanError, Simulation, tiltPose, type Volumes } from 'chahan';",
    "import { RiceObject } from 'chahan/three';",
    "import type { Object3D } from 'three';",
    "const sim: Simulation = await Simulation.create({ lattice: 'ring:10', container: 'round-pan' });",
    "const v: Volumes = sim.step(1 / 120, tiltPose(-0.5)).volumes();",
    "const heights: Float64Array = sim.view('pan').height;",
    "const rice: Object3D = new RiceObject(sim, { grains: true });",
    "// @ts-expect-error: the time step is a number",
    "sim.step('0.01');",
    "// @ts-expect-error: no such body",
    "sim.view('wok');",
    "export const used = [v, heights, rice, ChahanError];",
    '',
  ].join('\n'));
  writeFileSync(join(app, 'tsconfig.json'), JSON.stringify({
    compilerOptions: { target: 'ES2022', module: 'ESNext', moduleResolution: 'bundler', strict: true, noEmit: true, lib: ['ES2022', 'DOM'], types: [] },
    files: ['check.ts'],
  }));
  for (const f of ['index.html', 'main.js', 'vite.config.js']) copyFileSync(join(example, f), join(app, f));
  run('npm', ['install', '--prefer-offline', '--no-audit', '--no-fund', '--loglevel=error'], app);
  assert(existsSync(join(app, 'node_modules', 'chahan', 'dist', 'chahan.wasm')), 'the installed package holds chahan.wasm');
  run(join(app, 'node_modules', '.bin', 'tsc'), ['-p', 'tsconfig.json'], app);
  log('tsc: the package\'s types check a TypeScript program (and refuse a string time step)');

  // 3. vite build: the wasm must be emitted as an asset of the bundle.
  run(join(app, 'node_modules', '.bin', 'vite'), ['build', '--logLevel', 'warn'], app);
  const assets = readdirSync(join(app, 'dist', 'assets'));
  const wasmAsset = assets.find((f) => f.endsWith('.wasm'));
  assert(wasmAsset, `vite build emitted chahan.wasm (assets: ${assets.join(', ')})`);
  assert(statSync(join(app, 'dist', 'assets', wasmAsset)).size === statSync(join(pkgDir, 'dist', 'chahan.wasm')).size, 'the emitted wasm is the package\'s');

  // 4. Serve dist/ (static files, application/wasm).
  const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.css': 'text/css' };
  const root = join(app, 'dist');
  server = createServer((req, res) => {
    const path = join(root, decodeURIComponent(new URL(req.url, 'http://x').pathname).replace(/^\/$/, '/index.html'));
    if (!path.startsWith(root) || !existsSync(path) || !statSync(path).isFile()) {
      res.writeHead(404).end('not found');
      return;
    }
    res.writeHead(200, { 'content-type': types[extname(path)] ?? 'application/octet-stream' }).end(readFileSync(path));
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  const url = `http://127.0.0.1:${server.address().port}/`;
  log(`serving ${root} at ${url}`);

  // 5. Debian's Chromium, SwiftShader WebGL, a fresh profile.
  context = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath,
    headless: true,
    args: [
      '--enable-unsafe-swiftshader',
      '--use-gl=angle',
      '--use-angle=swiftshader',
      '--no-first-run',
      '--no-sandbox',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-background-timer-throttling',
      '--disable-renderer-backgrounding',
    ],
    viewport: { width: 800, height: 600 },
    deviceScaleFactor: 1,
  });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  page.on('response', (r) => r.status() >= 400 && errors.push(`HTTP ${r.status()} for ${r.url()}`));
  page.on('console', (m) => {
    if (m.type() === 'error' && !/GPU stall|GL Driver Message|fallback to software WebGL/.test(m.text())) errors.push(`console.error: ${m.text()}`);
  });
  await page.goto(url);
  const tLoad = Date.now();
  await page.waitForFunction(() => window.__chahan?.sim?.time > 0.5, null, { timeout: 90_000 });
  log(`0.5 s of simulated time took ${((Date.now() - tLoad) / 1000).toFixed(1)} s`);
  assert(errors.length === 0, `no page errors: ${errors.join('; ')}`);
  const before = await page.evaluate(() => window.__chahan.sim.volumes());
  assert(Math.abs(before.pan - before.initial) < 1e-9 * before.initial, `all the rice is in the pan at first (${JSON.stringify(before)})`);
  const shotBefore = await page.screenshot({ path: join(outDir, 'before.png') });
  log(`loaded; level pan holds ${(before.pan * 1e6).toFixed(1)} mL`);

  // 6. Real mouse events: from the left (level) to the right edge (tilted ~70° over the plate).
  await page.mouse.move(40, 300);
  for (let x = 40; x <= 790; x += 25) {
    await page.mouse.move(x, 300);
    await page.waitForTimeout(30);
  }
  const poured = await page.waitForFunction(() => {
    const v = window.__chahan.sim.volumes();
    return v.pan < 0.85 * v.initial && v.plate > 0.05 * v.initial ? v : null;
  }, null, { timeout: 120_000, polling: 250 }).then((h) => h.jsonValue()).catch(async (e) => {
    const state = await page.evaluate(() => ({ time: window.__chahan.sim.time, pose: window.__chahan.sim.pose, volumes: window.__chahan.sim.volumes() }));
    await page.screenshot({ path: join(outDir, 'timeout.png') });
    throw new Error(`the rice did not pour: ${e.message.split('\n')[0]}; ${JSON.stringify(state)}`);
  });
  const shotAfter = await page.screenshot({ path: join(outDir, 'after.png') });
  const tilt = await page.evaluate(() => {
    const q = window.__chahan.sim.pose.q;
    return (2 * Math.acos(Math.min(1, Math.abs(q[3]))) * 180) / Math.PI;
  });
  log(`poured at ${tilt.toFixed(0)}° tilt: pan ${(poured.pan * 1e6).toFixed(1)} mL, plate ${(poured.plate * 1e6).toFixed(1)} mL, counter ${(poured.counter * 1e6).toFixed(1)} mL, air ${(poured.air * 1e6).toFixed(1)} mL`);
  const sum = poured.pan + poured.air + poured.plate + poured.counter + (poured.tool ?? 0);
  assert(Math.abs(sum - poured.initial) < 1e-9 * poured.initial, `volume closure after the pour (${sum} vs ${poured.initial})`);
  assert(tilt > 30, `the mouse tilted the pan (${tilt}°)`);

  // 7. The pixels changed: both screenshots decoded in the page and compared.
  const changed = await page.evaluate(async ([a, b]) => {
    const load = async (b64) => createImageBitmap(await (await fetch(`data:image/png;base64,${b64}`)).blob());
    const [ia, ib] = await Promise.all([load(a), load(b)]);
    const read = (img) => {
      const c = new OffscreenCanvas(img.width, img.height);
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      return g.getImageData(0, 0, img.width, img.height).data;
    };
    const [da, db] = [read(ia), read(ib)];
    let n = 0;
    for (let i = 0; i < da.length; i += 4) if (Math.abs(da[i] - db[i]) + Math.abs(da[i + 1] - db[i + 1]) + Math.abs(da[i + 2] - db[i + 2]) > 30) n++;
    return n / (da.length / 4);
  }, [shotBefore.toString('base64'), shotAfter.toString('base64')]);
  log(`${(changed * 100).toFixed(1)} % of the pixels changed`);
  assert(changed > 0.02, `the picture changed as the rice poured (${(changed * 100).toFixed(2)} % of the pixels)`);
  assert(errors.length === 0, `no page errors: ${errors.join('; ')}`);
  log(`ok: screenshots in ${outDir}`);
} finally {
  await context?.close().catch(() => {});
  rmSync(profile, { recursive: true, force: true });
  server?.close();
  if (process.env.CHAHAN_E2E_KEEP === '1') log(`kept ${scratch}`);
  else rmSync(scratch, { recursive: true, force: true });
}
