/**
 * The CJK characters the app can show: every one in web/src (TypeScript and CSS), index.html and
 * the web manifest. The shipped font subset (scripts/cjk-font.mjs) is cut to this list and
 * test/cjk-font.test.ts checks the committed font still covers it, so a new Japanese string
 * cannot silently render as empty boxes. Comments count too: a few glyphs more, never one fewer.
 */
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const webDir = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');

/** CJK punctuation, kana, CJK ideographs (and extension A), full-width forms. */
export const CJK = /[\u3000-\u303f\u3040-\u30ff\u3400-\u4dbf\u4e00-\u9fff\uff00-\uffef]/gu;

function files(dir) {
  return readdirSync(dir).flatMap((f) => {
    const p = join(dir, f);
    if (statSync(p).isDirectory()) return files(p);
    return /\.(ts|css)$/.test(f) ? [p] : [];
  });
}

/** The sorted, distinct CJK characters of the app's sources. */
export function appCjkChars(root = webDir) {
  const sources = [...files(join(root, 'src')), join(root, 'index.html'), join(root, 'public', 'manifest.webmanifest')];
  const set = new Set();
  for (const f of sources) for (const m of readFileSync(f, 'utf8').matchAll(CJK)) set.add(m[0]);
  return [...set].sort((a, b) => a.codePointAt(0) - b.codePointAt(0));
}
