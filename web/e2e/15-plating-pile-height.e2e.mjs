/**
 * Regression (issue 17): the plating report's pile height equals the model's from `chahan
 * replay` on the same recording. The report used to read the drawn mesh's heights (f32, up
 * to a spacing low, thin rice left out) where it now reads the model's f64 rice heights: after
 * a live replay of tip-out (which ends with the model's own replay bits, e2e/08-replay) the
 * report's height is the CLI's `plate_pile_height_m` to the last bit.
 */
import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { webDir } from '../scripts/lib/harness.mjs';
import { assert, openApp, waitUntil } from './util.mjs';

export const name = "the plating report's pile height equals chahan replay's on the same recording";

export async function run(ctx) {
  const root = join(webDir, '..');
  const cli = join(root, 'target', 'release', 'chahan');
  assert(existsSync(cli), `${cli} is missing: build it with cargo build --release -p chahan-cli`);
  const recording = join(root, 'recordings', 'tip-out.jsonl');
  const expected = JSON.parse(execFileSync(cli, ['replay', recording, '--json'], { encoding: 'utf8' }));
  const { page, errors } = await openApp(ctx);
  await page.selectOption('[data-testid=shipped-recordings]', 'tip-out.jsonl');
  await waitUntil(page, () => window.__chahan.lastReplay !== null, null, 200_000, 'the replay to finish');
  const r = await page.evaluate(() => {
    const a = window.__chahan;
    return { report: a.platingNow(), plate: a.lastReplay.volumes.plate };
  });
  assert(r.plate === expected.volume_plate_m3, `the live replay served chahan replay's ${expected.volume_plate_m3} m³ (${r.plate})`);
  assert(expected.plate_pile_height_m > 0.002, `tip-out piles rice on the plate (${expected.plate_pile_height_m} m)`);
  assert(
    r.report.pileHeightM === expected.plate_pile_height_m,
    `the report's pile height ${r.report.pileHeightM} m is chahan replay's ${expected.plate_pile_height_m} m`,
  );
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { note: `pile ${(r.report.pileHeightM * 1000).toFixed(2)} mm high (chahan replay: ${(expected.plate_pile_height_m * 1000).toFixed(2)} mm)` };
}
