/** Clear messages instead of a blank page: no WebAssembly, WebGL context loss; recording I/O. */
import { assert, holdKey, openApp } from './util.mjs';

export const name = 'robustness messages, record-and-download, shipped recording replay';

export async function run(ctx) {
  // 1. A browser without WebAssembly.
  const noWasm = await ctx.context.newPage();
  await noWasm.addInitScript(() => {
    delete globalThis.WebAssembly;
  });
  await noWasm.goto(ctx.url);
  await noWasm.waitForSelector('[data-testid=fatal]', { timeout: 30_000 });
  const t1 = await noWasm.textContent('[data-testid=fatal]');
  assert(/WebAssembly/.test(t1), `a message names WebAssembly (${t1.slice(0, 80)})`);
  await noWasm.close();

  // 2. A browser without WebGL2.
  const noGl = await ctx.context.newPage();
  await noGl.addInitScript(() => {
    const orig = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (type, ...rest) {
      return type === 'webgl2' ? null : orig.call(this, type, ...rest);
    };
  });
  await noGl.goto(ctx.url);
  await noGl.waitForSelector('[data-testid=fatal]', { timeout: 30_000 });
  assert(/WebGL2/.test(await noGl.textContent('[data-testid=fatal]')), 'a message names WebGL2');
  await noGl.close();

  // 3. Record, then stop: a recording in the CLI format is downloaded.
  const { page, errors } = await openApp(ctx);
  await page.click('[data-testid=record]');
  await holdKey(page, 'ArrowLeft', 500);
  await page.waitForTimeout(1500);
  const download = page.waitForEvent('download', { timeout: 30_000 });
  await page.click('[data-testid=record]');
  const dl = await download;
  const text = await (await dl.createReadStream()).toArray().then((chunks) => Buffer.concat(chunks).toString('utf8'));
  const lines = text.trim().split('\n');
  const header = JSON.parse(lines[0]);
  assert(header.format === 'chahan-recording' && header.version === 1 && header.frame === 'world, y up, gravity -y', 'recording header');
  assert(lines.length > 10, `recording has samples (${lines.length - 1})`);
  const last = JSON.parse(lines[lines.length - 1]);
  assert(Array.isArray(last.p) && last.p.length === 3 && last.q.length === 4, 'sample lines have p and q');

  // 4. Replay a shipped recording (when the repository ships some).
  const options = await page.$$eval('[data-testid=shipped-recordings] option', (o) => o.map((x) => x.value).filter(Boolean));
  if (options.length > 0) {
    await page.selectOption('[data-testid=shipped-recordings]', options.includes('tilt-to-spill.jsonl') ? 'tilt-to-spill.jsonl' : options[0]);
    await page.waitForFunction(() => /replaying/.test(document.querySelector('[data-testid=status]').textContent), null, { timeout: 30_000 });
    // The replayed poses drive the pan: tilt-to-spill rotates it about z by −tilt (qz < 0).
    await page.waitForFunction(() => window.__chahan.debugState().pose.q[2] < -0.01, null, { timeout: 60_000 });
  }

  // 5. WebGL context loss shows a message (and the page keeps its state).
  await page.evaluate(() => window.__chahan.stage.renderer.forceContextLoss());
  await page.waitForSelector('[data-testid=fatal]', { timeout: 30_000 });
  assert(/graphics context was lost/i.test(await page.textContent('[data-testid=fatal]')), 'context-loss message');
  // ...and when the context comes back the page carries on with its state.
  const simTime = () => page.evaluate(() => Number(document.querySelector('[data-testid=model]').textContent.match(/t = ([\d.]+)/)?.[1]));
  await page.evaluate(() => window.__chahan.stage.renderer.forceContextRestore());
  await page.waitForSelector('[data-testid=fatal]', { state: 'detached', timeout: 30_000 });
  const t0 = await simTime();
  await page.waitForFunction((t0) => Number(document.querySelector('[data-testid=model]').textContent.match(/t = ([\d.]+)/)?.[1]) > t0, t0, { timeout: 30_000 });
  // forceContextLoss logs nothing as an error; anything else is a failure.
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { note: `recording ${lines.length - 1} samples; shipped recordings: ${options.join(', ') || 'none'}` };
}
