#!/usr/bin/env node
/**
 * Cuts the shipped CJK font: Noto Sans JP (SIL Open Font License 1.1) subset to the characters
 * the app shows (scripts/lib/cjk-chars.mjs), as WOFF2, regular and bold, into src/assets/fonts/
 * (style.css's @font-face; Vite bundles them, so the service worker precaches them) with the
 * licence in public/fonts/OFL.txt. Run it after adding Japanese text: test/cjk-font.test.ts
 * fails until the committed subset covers every character again.
 *
 *   node scripts/cjk-font.mjs            fetches the pinned source font with `npm pack`
 *   NOTO_SANS_JP_DIR=dir node …          uses an unpacked @expo-google-fonts/noto-sans-jp
 *
 * Source: @expo-google-fonts/noto-sans-jp 0.4.3, Google Fonts' static Noto Sans JP TTFs. The
 * Reserved Font Name is "Source", which the subset does not use.
 */
import { execFileSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import subsetFont from 'subset-font';
import { webDir } from './lib/harness.mjs';
import { appCjkChars } from './lib/cjk-chars.mjs';
import { woff2CodePoints } from './lib/woff2-cmap.mjs';

const SOURCE = '@expo-google-fonts/noto-sans-jp@0.4.3';
const WEIGHTS = [
  [400, '400Regular/NotoSansJP_400Regular.ttf'],
  [700, '700Bold/NotoSansJP_700Bold.ttf'],
];

function sourceDir() {
  if (process.env.NOTO_SANS_JP_DIR) return process.env.NOTO_SANS_JP_DIR;
  const cache = join(webDir, 'node_modules', '.cache', 'chahan-cjk-font');
  const dir = join(cache, 'package');
  if (!existsSync(join(dir, WEIGHTS[0][1]))) {
    mkdirSync(cache, { recursive: true });
    console.log(`[cjk-font] npm pack ${SOURCE} (≈ 29 MB, once)`);
    const tgz = execFileSync('npm', ['pack', SOURCE, '--silent'], { cwd: cache, encoding: 'utf8' }).trim().split('\n').pop();
    execFileSync('tar', ['xzf', tgz, 'package/LICENSE_FONT', ...WEIGHTS.map(([, f]) => `package/${f}`)], { cwd: cache });
  }
  return dir;
}

const chars = appCjkChars();
// Only the CJK characters: style.css lists the face after the system fonts and limits it to the
// CJK blocks (unicode-range), so Latin text inside a Japanese line keeps the system's face.
const text = chars.join('');
const src = sourceDir();
const out = join(webDir, 'src', 'assets', 'fonts');
mkdirSync(out, { recursive: true });
for (const [weight, file] of WEIGHTS) {
  const woff2 = await subsetFont(readFileSync(join(src, file)), text, { targetFormat: 'woff2' });
  const path = join(out, `noto-sans-jp-subset-${weight}.woff2`);
  writeFileSync(path, woff2);
  const covered = woff2CodePoints(woff2);
  const missing = chars.filter((c) => !covered.has(c.codePointAt(0)));
  if (missing.length) throw new Error(`the source font lacks ${missing.join('')}`);
  console.log(`[cjk-font] ${path}: ${chars.length} CJK characters, ${(woff2.length / 1024).toFixed(1)} KiB`);
}
mkdirSync(join(webDir, 'public', 'fonts'), { recursive: true });
copyFileSync(join(src, 'LICENSE_FONT'), join(webDir, 'public', 'fonts', 'OFL.txt'));
