/**
 * Text everywhere (issue 22, item 9): the shipped Noto Sans JP subset maps every CJK character
 * the app's sources contain, in both weights, and its licence ships beside it. A new Japanese
 * string fails this until `node scripts/cjk-font.mjs` cuts the subset again.
 */
import { existsSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { describe, expect, it } from 'vitest';
// @ts-expect-error: plain .mjs helpers shared with the scripts (no type declarations)
import { appCjkChars } from '../scripts/lib/cjk-chars.mjs';
// @ts-expect-error: as above
import { woff2CodePoints } from '../scripts/lib/woff2-cmap.mjs';

const web = resolve(__dirname, '..');

describe('the shipped CJK font subset', () => {
  const chars: string[] = appCjkChars();

  it('finds the app’s Japanese strings', () => {
    // The study's questions and the thank-you line: a collector that finds nothing tests nothing.
    for (const c of ['自', '然', '皿', 'あ', 'り', 'が', '？', '：']) expect(chars).toContain(c);
  });

  for (const weight of [400, 700]) {
    it(`covers every one of them (weight ${weight})`, () => {
      const font = readFileSync(resolve(web, `src/assets/fonts/noto-sans-jp-subset-${weight}.woff2`));
      const mapped: Set<number> = woff2CodePoints(font);
      const missing = chars.filter((c) => !mapped.has(c.codePointAt(0)!));
      expect(missing.join(''), 'characters without a glyph: run `node scripts/cjk-font.mjs`').toBe('');
      // A subset, not the whole font (the full face is ≈ 5 MB).
      expect(font.length).toBeLessThan(200 * 1024);
    });
  }

  it('ships the SIL Open Font License', () => {
    const ofl = resolve(web, 'public/fonts/OFL.txt');
    expect(existsSync(ofl)).toBe(true);
    expect(readFileSync(ofl, 'utf8')).toContain('SIL OPEN FONT LICENSE Version 1.1');
  });
});
