/**
 * One parser (issue 11): the page reads recordings only through chahan.wasm's
 * chahan_recording_parse, i.e. crates/chahan/src/recording.rs. Every fuzz seed
 * (fuzz/corpus/recording_parse: valid-* parse, bad-* are refused, as
 * crates/chahan/tests/fuzz_corpus_replay.rs names them) and every shipped recording goes
 * through the bridge, and each verdict and message must equal the table
 * fuzz/recording_parse_messages.tsv: the text `chahan replay FILE` prints after the file name,
 * which crates/chahan-capi/tests/recording_messages.rs checks against the Rust parser itself.
 */
import { readdirSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { RecordingParseError, type ChahanModule } from 'chahan';
import { loadChahan } from './wasm-module';

const root = resolve(__dirname, '../..');
let mod: ChahanModule;
beforeAll(async () => {
  mod = await loadChahan();
});

/** file (from the repository root) → the parser's message, or null where it accepts. */
function table(): Map<string, string | null> {
  const rows = readFileSync(resolve(root, 'fuzz/recording_parse_messages.tsv'), 'utf8')
    .split('\n')
    .filter((l) => l !== '' && !l.startsWith('#'))
    .map((l) => {
      const tab = l.indexOf('\t');
      const msg = l.slice(tab + 1);
      return [l.slice(0, tab), msg === 'accepted' ? null : msg] as const;
    });
  return new Map(rows);
}

/** The file as chahan_recording_parse reads bytes: invalid UTF-8 as U+FFFD (TextDecoder's default). */
function text(file: string): string {
  return new TextDecoder('utf-8').decode(readFileSync(resolve(root, file)));
}

function verdict(file: string): { message: string | null; line: number } {
  try {
    mod.parseRecording(text(file));
    return { message: null, line: 0 };
  } catch (e) {
    expect(e).toBeInstanceOf(RecordingParseError);
    return { message: (e as RecordingParseError).message, line: (e as RecordingParseError).line };
  }
}

describe('recordings are read by the model\'s own parser', () => {
  const corpus = readdirSync(resolve(root, 'fuzz/corpus/recording_parse')).map((f) => `fuzz/corpus/recording_parse/${f}`);
  const shipped = readdirSync(resolve(root, 'recordings'))
    .filter((f) => f.endsWith('.jsonl'))
    .map((f) => `recordings/${f}`);

  it('covers the seed corpus (valid and bad) and the shipped recordings', () => {
    expect(corpus.filter((f) => f.includes('/valid-')).length).toBeGreaterThanOrEqual(3);
    expect(corpus.filter((f) => f.includes('/bad-')).length).toBeGreaterThanOrEqual(10);
    expect(shipped.length).toBeGreaterThanOrEqual(5);
    const t = table();
    for (const f of [...corpus, ...shipped]) expect(t.has(f), `${f} missing from the table`).toBe(true);
  });

  it.each([...table().entries()])('%s: same verdict and message as `chahan replay`', (file, expected) => {
    const name = file.slice(file.lastIndexOf('/') + 1);
    const got = verdict(file);
    if (name.startsWith('bad-')) expect(expected).not.toBeNull();
    else expect(expected).toBeNull();
    expect(got.message).toBe(expected);
    if (expected !== null) expect(`line ${got.line}:`).toBe(expected.slice(0, expected.indexOf(':') + 1));
  });

  it('reads a shipped tool recording whole: tool poses, scene and description', () => {
    const rec = mod.parseRecording(text('recordings/scoop-to-plate.jsonl'));
    const lines = text('recordings/scoop-to-plate.jsonl').trimEnd().split('\n');
    expect(rec.samples).toHaveLength(lines.length - 1);
    const head = JSON.parse(lines[0]!) as Record<string, unknown>;
    expect(rec.header.tool).toBe(head.tool);
    expect(rec.header.version).toBe(2);
    expect(rec.header.description).toBe(head.description);
    expect(rec.header.scene).toEqual(head.scene);
    const last = JSON.parse(lines[lines.length - 1]!) as { t: number; p: number[]; q: number[]; tp: number[]; tq: number[] };
    const s = rec.samples[rec.samples.length - 1]!;
    expect([s.t, ...s.p, ...s.q]).toEqual([last.t, ...last.p, ...last.q]);
    expect([...s.tool!.p, ...s.tool!.q]).toEqual([...last.tp, ...last.tq]);
    // and the model's writer gives back the file's own bytes
    expect(mod.writeRecording(rec)).toBe(text('recordings/scoop-to-plate.jsonl'));
  });

  it('leaves no handle or text behind: memory stays put over many parses', () => {
    const good = text('recordings/shake.jsonl');
    const bad = text('fuzz/corpus/recording_parse/bad-jump.jsonl');
    for (let i = 0; i < 20; i++) {
      mod.parseRecording(good);
      expect(() => mod.parseRecording(bad)).toThrow(RecordingParseError);
    }
    const bytes = mod.exports.memory.buffer.byteLength;
    for (let i = 0; i < 200; i++) {
      mod.parseRecording(good);
      expect(() => mod.parseRecording(bad)).toThrow(RecordingParseError);
    }
    expect(mod.exports.memory.buffer.byteLength).toBe(bytes);
    // 440 parses of a 6 s recording: seconds on a busy 2-core machine (not a timing check).
  }, 60_000);
});
