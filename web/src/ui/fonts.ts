/**
 * Text everywhere (issue 22, item 9): the app ships Noto Sans JP (SIL Open Font License 1.1,
 * public/fonts/OFL.txt) cut to the characters it shows (scripts/cjk-font.mjs), so Japanese lines
 * never render as empty boxes on a system without a CJK font. Canvas text (the VR panel) names
 * the same stack as style.css.
 */
import regular from '../assets/fonts/noto-sans-jp-subset-400.woff2?url';
import bold from '../assets/fonts/noto-sans-jp-subset-700.woff2?url';

export const CJK_FAMILY = 'Chahan Noto Sans JP';

/** style.css's :root font stack: the system's faces first, the shipped subset for what they lack. */
export const UI_FONT_STACK = `system-ui, -apple-system, 'Segoe UI', 'Hiragino Sans', 'Noto Sans JP', '${CJK_FAMILY}', sans-serif`;

/** The CJK blocks the subset serves: Latin inside a Japanese line keeps the system's face. */
const CJK_RANGE = 'U+3000-30FF, U+3400-4DBF, U+4E00-9FFF, U+FF00-FFEF';

/**
 * Adds both weights to the page and loads them. Faces made here, not in style.css: a CSS face
 * loads only when a Japanese line first appears (a flash of boxes), and a canvas draws with
 * whatever is loaded at that moment. The files are bundle assets, so the service worker
 * precaches them. Never rejects: without the font the text still renders, in boxes.
 */
export function loadCjkFont(): Promise<void> {
  if (typeof document === 'undefined' || !document.fonts || typeof FontFace !== 'function') return Promise.resolve();
  const faces = [
    new FontFace(CJK_FAMILY, `url(${regular}) format('woff2')`, { weight: '400', unicodeRange: CJK_RANGE, display: 'swap' }),
    new FontFace(CJK_FAMILY, `url(${bold}) format('woff2')`, { weight: '700', unicodeRange: CJK_RANGE, display: 'swap' }),
  ];
  for (const f of faces) document.fonts.add(f);
  return Promise.all(faces.map((f) => f.load())).then(
    () => undefined,
    (e: unknown) => console.warn(`The Japanese font could not be loaded: ${(e as Error).message}`),
  );
}
