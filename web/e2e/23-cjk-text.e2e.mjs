/**
 * Text everywhere (issue 22, item 9): on a system without a CJK font (this machine has only
 * DejaVu), every Japanese character the app contains renders as its glyph, not as an empty box.
 * Three measures, each of which a box fails: a full-width advance (1 em; Chromium's .notdef box
 * and Firefox's hex box are narrower or wider), an ink image unlike the box that a character no
 * font has draws (U+E000), and distinct images for distinct characters (all boxes look alike in
 * Chromium). Then the study's Japanese line on screen, by the same advance, and a screenshot.
 */
import { appCjkChars } from '../scripts/lib/cjk-chars.mjs';
import { assert, openApp, screenshot, waitUntil } from './util.mjs';

export const name = 'Japanese text renders with the shipped Noto Sans JP subset (no empty boxes)';
export const browsers = ['chromium', 'firefox'];

export async function run(ctx) {
  const { page, errors } = await openApp(ctx);
  const chars = appCjkChars();
  const r = await page.evaluate(async (chars) => {
    await document.fonts.ready;
    const family = getComputedStyle(document.body).fontFamily;
    const px = 48;
    const c = document.createElement('canvas');
    c.width = c.height = 64;
    const g = c.getContext('2d', { willReadFrequently: true });
    const draw = (ch) => {
      g.clearRect(0, 0, 64, 64);
      g.font = `${px}px ${family}`;
      g.fillStyle = '#000';
      g.fillText(ch, 8, 52);
      const a = g.getImageData(0, 0, 64, 64).data;
      let s = '';
      for (let i = 3; i < a.length; i += 4 * 3) s += a[i] > 127 ? '1' : '0';
      return { w: g.measureText(ch).width, img: s };
    };
    const box = draw('\ue000');
    const seen = new Set();
    const bad = [];
    for (const ch of chars) {
      const d = draw(ch);
      seen.add(d.img);
      // The ideographic space (U+3000) has no ink; its advance still tells.
      const inkOk = ch === '\u3000' || (d.img !== box.img && d.img.includes('1'));
      if (Math.abs(d.w - px) > 1 || !inkOk) bad.push(`${ch} (advance ${d.w.toFixed(1)} px${inkOk ? '' : ', draws the box'})`);
    }
    const faces = [...document.fonts].filter((f) => f.family.replace(/['"]/g, '') === 'Chahan Noto Sans JP').map((f) => f.status);
    return { family, bad, distinct: seen.size, faces, check: document.fonts.check(`${px}px 'Chahan Noto Sans JP'`, '米') };
  }, chars);
  assert(r.bad.length === 0, `${r.bad.length} of ${chars.length} characters render as boxes in ${r.family}: ${r.bad.slice(0, 12).join(', ')}`);
  assert(r.distinct >= chars.length - 1, `each character draws its own glyph (${r.distinct} distinct images for ${chars.length})`);
  assert(r.faces.length === 2 && r.faces.every((s) => s === 'loaded'), `both weights of the shipped subset are loaded (${JSON.stringify(r.faces)})`);
  assert(r.check, 'document.fonts.check: the subset is ready for 米');

  // On screen: the study's first task, English over Japanese.
  await page.click('[data-testid=study]');
  await page.waitForSelector('[data-testid=study-participant]');
  await page.click('[data-testid=study-participant]');
  await page.keyboard.type('P-ja');
  await page.keyboard.press('Enter');
  await waitUntil(page, () => !!document.querySelector('#study .ja'), null, 30_000, 'the study’s first task');
  const line = await page.evaluate(() => {
    const el = document.querySelector('#study .ja');
    const range = document.createRange();
    range.selectNodeContents(el);
    return { text: el.textContent, width: range.getBoundingClientRect().width, px: parseFloat(getComputedStyle(el).fontSize) };
  });
  const perChar = line.width / [...line.text].length;
  assert(Math.abs(perChar - line.px) < 0.5, `the study’s “${line.text}” is ${[...line.text].length} full-width glyphs (${perChar.toFixed(1)} px each at ${line.px} px)`);
  const shot = await screenshot(page, `e2e-cjk-study-${ctx.context.browserName ?? 'chromium'}.png`);
  assert(errors.length === 0, `no console errors:\n${errors.join('\n')}`);
  await page.close();
  return { screenshot: shot, note: `${chars.length} characters, each a full-width glyph of its own; “${line.text}” on screen` };
}
