/**
 * Ingredients (issue 18): the egg key pours 40 mL of egg into the pan; it lands, the HUD shows
 * its Lacey index and the model books exactly the pour; grains are drawn as egg; the panel's
 * button pours scallion; a replay of toss-in-the-egg.jsonl (egg laid on one side, 20 tosses)
 * ends better mixed than it started, with `chahan replay`'s bits.
 */
import { assert, openApp, screenshot, waitUntil } from './util.mjs';

export const name = 'ingredients: the egg key pours egg, the HUD shows its mixing, toss-in-the-egg mixes it';

export async function run(ctx) {
  const { page, errors } = await openApp(ctx);
  const state = () => page.evaluate(() => window.__chahan.debugState());

  // The egg key (Y): a real key press; the frame pours 40 mL near the pan's middle.
  await page.keyboard.press('KeyY');
  await waitUntil(page, () => window.__chahan.debugState().ingredients.some((g) => g.name === 'egg'), null, 30_000, 'the egg pour');
  const falling = await state();
  // It lands and joins the heap: all of it in the pan, the HUD's mixing row names it.
  await waitUntil(page, () => {
    const egg = window.__chahan.debugState().ingredients.find((g) => g.name === 'egg');
    return egg && Math.abs(egg.panM3 - 40e-6) < 40e-6 * 1e-9;
  }, null, 120_000, 'the egg to land in the pan');
  await waitUntil(page, () => /egg \d\.\d\d/.test(document.querySelector('[data-testid=lacey]')?.textContent ?? ''), null, 30_000, 'the HUD to show the egg Lacey index');
  const landed = await state();
  const egg = landed.ingredients.find((g) => g.name === 'egg');
  assert(Math.abs(egg.everywhereM3 - 40e-6) / 40e-6 < 1e-9, `the model's egg volume is the pour (${egg.everywhereM3} m³)`);
  assert(Math.abs(egg.panM3 - 40e-6) / 40e-6 < 1e-9, `all of the egg is in the pan (${egg.panM3} m³)`);
  assert(landed.volumes.initial > 8e-4 + 40e-6 - 1e-12, `the serving grew by the egg (${landed.volumes.initial})`);
  // While it falls the model draws its pieces as egg; on the rice, egg pieces are drawn where it lies.
  assert(falling.modelKinds.freeFall[1] > 0 || falling.ingredients[0].panM3 > 0, `the falling pieces are egg (${falling.modelKinds.freeFall})`);
  assert(falling.modelKinds.freeFall.slice(2).every((n) => n === 0), `nothing else falls (${falling.modelKinds.freeFall})`);
  assert(landed.drawnKinds[1] > 0, `egg-coloured grains are drawn (${landed.drawnKinds})`);
  assert(landed.drawnKinds[2] === 0 && landed.drawnKinds[3] === 0, `no scallion or ham drawn (${landed.drawnKinds})`);
  const hudLacey = await page.evaluate(() => Number(document.querySelector('[data-testid=lacey-egg]').dataset.value));
  assert(Math.abs(hudLacey - egg.lacey) < 0.05, `the HUD's Lacey index is the model's (${hudLacey} vs ${egg.lacey})`);
  const eggShot = await screenshot(page, 'e2e-ingredients-egg.png');

  // The panel's button pours scallion (opening the settings if they are folded).
  const button = page.getByText('pour scallion (O)');
  if (!(await button.isVisible())) await page.locator('[data-testid=gui] .lil-title').first().click();
  await button.click();
  await waitUntil(page, () => window.__chahan.debugState().ingredients.some((g) => g.name === 'scallion' && g.everywhereM3 > 0), null, 30_000, 'the scallion pour');
  await waitUntil(page, () => /scallion \d\.\d\d/.test(document.querySelector('[data-testid=lacey]')?.textContent ?? ''), null, 120_000, 'the HUD to show the scallion Lacey index');

  // toss-in-the-egg: egg laid on one side; 20 chef's tosses mix it in.
  await page.selectOption('[data-testid=shipped-recordings]', 'toss-in-the-egg.jsonl');
  await waitUntil(page, () => /replaying/.test(document.querySelector('[data-testid=status]').textContent), null, 30_000, 'the replay to start');
  const start = await state();
  const eggStart = start.ingredients.find((g) => g.name === 'egg');
  assert(eggStart && Math.abs(eggStart.everywhereM3 - 5e-5) < 1e-15, `the scene's egg is laid (${JSON.stringify(start.ingredients)})`);
  assert(!start.ingredients.some((g) => g.name === 'scallion'), 'the replay runs in its own scene (no scallion)');
  const replayStartShot = await screenshot(page, 'e2e-ingredients-replay-start.png');
  await waitUntil(page, () => !/replaying/.test(document.querySelector('[data-testid=status]').textContent), null, 400_000, 'the replay to finish');
  const end = await state();
  const eggEnd = end.ingredients.find((g) => g.name === 'egg');
  assert(eggEnd.lacey > eggStart.lacey + 0.05, `twenty tosses mixed the egg in (Lacey ${eggStart.lacey.toFixed(3)} → ${eggEnd.lacey.toFixed(3)})`);
  assert(Math.abs(eggEnd.everywhereM3 - 5e-5) / 5e-5 < 1e-9, `the egg is conserved (${eggEnd.everywhereM3})`);
  const bits = await page.evaluate(async () => {
    const a = window.__chahan;
    const text = await (await fetch('recordings/toss-in-the-egg.jsonl')).text();
    const expected = a.module.replay(text, { container: 0, latticeKind: 0, latticeParam: 10, model: 0, seed: 1, volumeM3: 0.0008 }, 120).volumes;
    return { live: a.lastReplay.volumes, expected };
  });
  for (const k of ['pan', 'air', 'plate', 'counter']) {
    assert(Object.is(bits.live[k], bits.expected[k]), `the live replay ends with chahan replay's bits: ${k} ${bits.live[k]} vs ${bits.expected[k]}`);
  }
  const path = await screenshot(page, 'e2e-ingredients-replay-end.png');
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return {
    screenshot: path,
    note: `egg poured (falling kinds ${falling.modelKinds.freeFall}), landed Lacey ${egg.lacey.toFixed(2)}; toss-in-the-egg Lacey ${eggStart.lacey.toFixed(3)} → ${eggEnd.lacey.toFixed(3)}; shots ${eggShot}, ${replayStartShot}`,
  };
}
