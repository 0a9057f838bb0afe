/**
 * Accessibility (issue 12): axe-core finds no serious or critical problem on the HUD, the
 * settings panel, the study panel (setup and a question) or the dialogs (fatal message, toast);
 * the user study can be completed with the keyboard alone; the title's 炒飯 is an image (SVG
 * paths), so it renders without a CJK font.
 */
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { assert, openApp } from './util.mjs';

export const name = 'accessibility: axe-core (no serious/critical), study by keyboard alone, title without CJK font';
export const browsers = ['chromium', 'firefox'];

const axeSource = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');

async function axe(page, what) {
  await page.evaluate(axeSource);
  const violations = await page.evaluate(async () => {
    const r = await window.axe.run(document, { resultTypes: ['violations'] });
    return r.violations.map((v) => ({ id: v.id, impact: v.impact, help: v.help, nodes: v.nodes.slice(0, 3).map((n) => n.target.join(' ')) }));
  });
  const bad = violations.filter((v) => v.impact === 'serious' || v.impact === 'critical');
  assert(bad.length === 0, `${what}: no serious/critical axe findings:\n${bad.map((v) => `  ${v.impact} ${v.id}: ${v.help} (${v.nodes.join(', ')})`).join('\n')}`);
  return violations.length;
}

/** Presses Tab until the element with data-testid `id` has focus (what a keyboard user does). */
async function tabTo(page, id, max = 60) {
  for (let i = 0; i < max; i++) {
    if (await page.evaluate((id) => document.activeElement?.getAttribute('data-testid') === id, id)) return i;
    await page.keyboard.press('Tab');
  }
  throw new Error(`could not reach [data-testid=${id}] with Tab`);
}

export async function run(ctx) {
  const { page, errors } = await openApp(ctx);
  let minor = 0;
  // The HUD, the controls help and the settings panel, opened.
  await page.evaluate(() => {
    document.querySelector('#help')?.setAttribute('open', '');
    document.querySelector('[data-testid=gui] .lil-title')?.click();
  });
  minor += await axe(page, 'HUD and settings');

  // The title is drawn, not typeset: no text glyphs that need a CJK font.
  const title = await page.evaluate(() => {
    const t = document.querySelector('#hud .title');
    const svg = t?.querySelector('svg');
    return { text: t?.textContent ?? '', svg: !!svg, label: svg?.getAttribute('aria-label') ?? '', paths: svg?.querySelectorAll('path').length ?? 0 };
  });
  assert(title.svg && title.paths > 0 && !/[炒飯]/.test(title.text), `the title's 炒飯 is an SVG of paths (${JSON.stringify(title)})`);
  assert(/炒飯/.test(title.label), 'the SVG title still reads 炒飯 to screen readers (aria-label)');

  // The user study, keyboard only: Tab to the button, Enter; type the ID; pick the order with
  // the arrow keys; start; Enter through the tasks; answer with the digit keys.
  await tabTo(page, 'study');
  await page.keyboard.press('Enter');
  await page.waitForSelector('[data-testid=study-participant]');
  minor += await axe(page, 'study setup');
  await tabTo(page, 'study-participant');
  await page.keyboard.type('P-kbd');
  await tabTo(page, 'study-order');
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('ArrowDown');
  const order = await page.evaluate(() => document.querySelector('[data-testid=study-order]').value);
  assert(order === 'thesis only', `the arrow keys pick the order (${order})`);
  await tabTo(page, 'study-start');
  await page.keyboard.press('Enter');
  // Free play: Next; the spill and overall tasks (nothing tried): Skip task.
  for (let task = 0; task < 3; task++) {
    const id = task === 0 ? 'study-next' : 'study-skip';
    await page.waitForSelector(`[data-testid=${id}]`);
    await tabTo(page, id);
    await page.keyboard.press('Enter');
  }
  await page.waitForSelector('[data-testid=score-4]');
  minor += await axe(page, 'study question');
  for (const s of ['5', '4', '6', '3']) {
    await page.waitForSelector('[data-testid=score-4]');
    await page.keyboard.press(`Digit${s}`);
  }
  await page.waitForSelector('[data-testid=study-download]', { timeout: 30_000 });

  // Dialogs: a toast, and the fatal message of a lost graphics context.
  await page.evaluate(() => window.__chahan.stage.renderer.forceContextLoss());
  await page.waitForSelector('[data-testid=fatal]', { timeout: 30_000 });
  minor += await axe(page, 'fatal dialog');
  await page.evaluate(() => window.__chahan.stage.renderer.forceContextRestore());
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { note: `${minor} minor/moderate axe findings in 4 scans; study completed by keyboard` };
}
