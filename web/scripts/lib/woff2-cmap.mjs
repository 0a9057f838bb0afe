/**
 * Reads which code points a WOFF2 font maps (its cmap), with Node's own Brotli: enough for the
 * test that the shipped CJK subset covers the app's strings, without a font library. WOFF2
 * layout (W3C WOFF2 §4–5): a 48-byte header, a table directory of variable-length entries, then
 * one Brotli stream holding the tables back to back; cmap is never transformed.
 */
import { brotliDecompressSync } from 'node:zlib';

/** UIntBase128 (WOFF2 §4.1): 7 bits a byte, high bit set on all but the last. */
function base128(buf, at) {
  let v = 0;
  for (let i = 0; i < 5; i++) {
    const b = buf[at.i++];
    v = v * 128 + (b & 0x7f);
    if (!(b & 0x80)) return v;
  }
  throw new Error('bad UIntBase128');
}

/** The decompressed bytes of one table, by tag; null when the font has none. */
export function woff2Table(file, tag) {
  const buf = Buffer.from(file);
  if (buf.toString('latin1', 0, 4) !== 'wOF2') throw new Error('not a WOFF2 file');
  const numTables = buf.readUInt16BE(12);
  const compressed = buf.readUInt32BE(20);
  const at = { i: 48 };
  const tables = [];
  for (let t = 0; t < numTables; t++) {
    const flags = buf[at.i++];
    const known = flags & 0x3f;
    let name = KNOWN_TAGS[known];
    if (known === 63) {
      name = buf.toString('latin1', at.i, at.i + 4);
      at.i += 4;
    }
    const orig = base128(buf, at);
    const version = flags >> 6;
    // glyf and loca: version 0 is the transform, 3 none; every other table: 0 is none.
    const transformed = name === 'glyf' || name === 'loca' ? version !== 3 : version !== 0;
    const length = transformed ? base128(buf, at) : orig;
    tables.push({ name, length });
  }
  const data = brotliDecompressSync(buf.subarray(at.i, at.i + compressed));
  let offset = 0;
  for (const t of tables) {
    if (t.name === tag) return data.subarray(offset, offset + t.length);
    offset += t.length;
  }
  return null;
}

/** The set of code points the font's Unicode cmap subtables (formats 4 and 12) map to a glyph. */
export function woff2CodePoints(file) {
  const cmap = woff2Table(file, 'cmap');
  if (!cmap) throw new Error('the font has no cmap');
  const out = new Set();
  const n = cmap.readUInt16BE(2);
  for (let s = 0; s < n; s++) {
    const off = cmap.readUInt32BE(4 + s * 8 + 4);
    const format = cmap.readUInt16BE(off);
    if (format === 4) {
      const segs = cmap.readUInt16BE(off + 6) / 2;
      const ends = off + 14;
      const starts = ends + segs * 2 + 2;
      const deltas = starts + segs * 2;
      const ranges = deltas + segs * 2;
      for (let k = 0; k < segs; k++) {
        const end = cmap.readUInt16BE(ends + k * 2);
        const start = cmap.readUInt16BE(starts + k * 2);
        const delta = cmap.readInt16BE(deltas + k * 2);
        const ro = cmap.readUInt16BE(ranges + k * 2);
        for (let c = start; c <= end && c !== 0xffff; c++) {
          const glyph = ro === 0 ? (c + delta) & 0xffff : cmap.readUInt16BE(ranges + k * 2 + ro + (c - start) * 2);
          if (glyph !== 0) out.add(c);
        }
      }
    } else if (format === 12) {
      const groups = cmap.readUInt32BE(off + 12);
      for (let g = 0; g < groups; g++) {
        const base = off + 16 + g * 12;
        const start = cmap.readUInt32BE(base);
        const end = cmap.readUInt32BE(base + 4);
        if (cmap.readUInt32BE(base + 8) !== 0 || start !== end) for (let c = start; c <= end; c++) out.add(c);
      }
    }
  }
  return out;
}

// WOFF2 §5.1's table of known tags, by index.
const KNOWN_TAGS = ['cmap', 'head', 'hhea', 'hmtx', 'maxp', 'name', 'OS/2', 'post', 'cvt ', 'fpgm', 'glyf', 'loca', 'prep', 'CFF ', 'VORG', 'EBDT', 'EBLC', 'gasp', 'hdmx', 'kern', 'LTSH', 'PCLT', 'VDMX', 'vhea', 'vmtx', 'BASE', 'GDEF', 'GPOS', 'GSUB', 'EBSC', 'JSTF', 'MATH', 'CBDT', 'CBLC', 'COLR', 'CPAL', 'SVG ', 'sbix', 'acnt', 'avar', 'bdat', 'bloc', 'bsln', 'cvar', 'fdsc', 'feat', 'fmtx', 'fvar', 'gvar', 'hsty', 'just', 'lcar', 'mort', 'morx', 'opbd', 'prop', 'trak', 'Zapf', 'Silf', 'Glat', 'Gloc', 'Feat', 'Sill'];
