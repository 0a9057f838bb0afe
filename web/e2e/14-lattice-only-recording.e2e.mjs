/**
 * Regression (issue 17): a recording made in the lattice-only model ([14]) replays in
 * lattice-only. The app used to write its settings key ('lattice-only [14]') where the scene
 * needs the model's name, so the file had no model and replayed in the thesis model. Now the
 * model writes the scene it runs in: record in lattice-only, switch to thesis, load the file
 * through the file picker, and the replay runs in lattice-only to `chahan replay`'s bits.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { assert, holdKey, openApp, resultsDir, waitUntil } from './util.mjs';

export const name = 'a lattice-only recording made in the app replays in lattice-only';

export async function run(ctx) {
  const { page, errors } = await openApp(ctx, '?model=lattice-only&lattice=ring-10');
  const click = (sel) => page.click(sel, { timeout: 60_000 });
  const model = () => page.evaluate(() => window.__chahan.settings.model);
  assert((await model()) === 'lattice-only [14]', `the app starts in lattice-only (${await model()})`);
  await click('[data-testid=record]');
  await holdKey(page, 'ArrowRight', 1500);
  await page.waitForTimeout(500);
  const download = page.waitForEvent('download', { timeout: 60_000 });
  await click('[data-testid=record]');
  const file = join(resultsDir, 'e2e-lattice-only-recording.jsonl');
  await (await download).saveAs(file);
  const text = readFileSync(file, 'utf8');
  const scene = JSON.parse(text.split('\n', 1)[0]).scene;
  assert(scene.model === 'lattice-only', `the file's scene names the model lattice-only (${JSON.stringify(scene)})`);

  // Back to the thesis model, then replay the file as a user would: through the file picker.
  await page.evaluate(() => {
    window.__chahan.settings.model = 'thesis';
    window.__chahan.rebuild();
  });
  assert((await model()) === 'thesis', 'switched to the thesis model before the replay');
  await page.setInputFiles('[data-testid=recording-file]', file);
  await waitUntil(page, () => /replaying/.test(document.querySelector('[data-testid=status]').textContent), null, 30_000, 'the replay to start');
  const during = await model();
  await waitUntil(page, () => window.__chahan.lastReplay !== null, null, 200_000, 'the replay to finish');
  const r = await page.evaluate((recording) => {
    const a = window.__chahan;
    const expected = a.module.replay(recording, { container: 0, latticeKind: 0, latticeParam: 10, model: 2, seed: a.settings.seed, volumeM3: a.settings.riceML / 1e6 }, 120);
    return { model: a.settings.model, label: a.primary.label, live: a.lastReplay.volumes, steps: a.lastReplay.steps, expected };
  }, text);
  assert(during === 'lattice-only [14]' && r.label === 'lattice-only', `the replay ran in lattice-only (settings during it ${during}, world ${r.label})`);
  assert(r.model === 'thesis', `after it the settings are the user's again (${r.model}; e2e/19-replay-settings)`);
  assert(r.steps === r.expected.steps, `the replay took chahan replay's ${r.expected.steps} steps (${r.steps})`);
  for (const k of ['pan', 'air', 'plate', 'counter']) {
    assert(Object.is(r.live[k], r.expected.volumes[k]), `the live replay ends with lattice-only's bits: ${k} ${r.live[k]} vs ${r.expected.volumes[k]}`);
  }
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { note: `recorded ${text.split('\n').length - 2} samples in lattice-only; replayed in ${r.label}` };
}
