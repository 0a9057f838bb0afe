import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { newHeader, type Recording } from 'chahan';
import { ChahanError, Model, RecordingParseError, type ChahanModule } from 'chahan';
import { loadChahan } from './wasm-module';
import { Recorder } from 'chahan';
import { quatAngle, quatAxisAngle } from '../src/math/pose';

const HEADER = '{"format":"chahan-recording","version":1,"units":{"time":"s","position":"m","orientation":"quaternion xyzw, pan-local to world"},"frame":"world, y up, gravity -y","description":"test","hz":120}';

function awkward(n: number): Recording {
  // Numbers that do not survive a naive fixed-precision round trip.
  const samples = Array.from({ length: n }, (_, i) => {
    const a = (i * Math.PI) / 7e3;
    const q = quatAxisAngle([0.3, 1, -0.2], a);
    return { t: i / 120 + 1e-13 * i, p: [Math.sin(i) * 0.1 + 1 / 3, 0.15 + 1e-17 * i, -Math.E * 1e-5] as [number, number, number], q };
  });
  return { header: newHeader({ description: 'round trip: 炒飯 "toss"\n' }), samples };
}

let mod: ChahanModule;
beforeAll(async () => {
  mod = await loadChahan();
});
/** The model's parser and writer (crates/chahan/src/recording.rs) through chahan.wasm. */
const parseRecording = (text: string): Recording => mod.parseRecording(text);
const writeRecording = (rec: Recording): string => mod.writeRecording(rec);

describe('recording format', () => {
  it('reads and writes version 2 (a tool pose per sample) as the CLI does; shipped v2 files parse', () => {
    const text = readFileSync(new URL('../../recordings/scoop-to-plate.jsonl', import.meta.url), 'utf8');
    const rec = parseRecording(text);
    expect(rec.header.tool).toBe('ladle');
    expect(rec.samples.every((s) => s.tool)).toBe(true);
    // The model writes the shipped file's own bytes (the CLI wrote it with Recording::to_jsonl).
    expect(writeRecording(rec)).toBe(text);
    const shake = readFileSync(new URL('../../recordings/shake.jsonl', import.meta.url), 'utf8');
    expect(writeRecording(parseRecording(shake)).startsWith('{"format":"chahan-recording","version":1,')).toBe(true);
    const stray = HEADER + '\n{"t":0,"p":[0,0.15,0],"q":[0,0,0,1],"tp":[0,0,0],"tq":[0,0,0,1]}\n';
    expect(() => parseRecording(stray)).toThrow(/no "tool" in the header/);
  });
  it('write → parse is bit exact', () => {
    const rec = awkward(500);
    const back = parseRecording(writeRecording(rec));
    expect(back.samples).toEqual(rec.samples);
    for (let i = 0; i < rec.samples.length; i++) {
      expect(Object.is(back.samples[i]!.p[0], rec.samples[i]!.p[0])).toBe(true);
    }
    expect(back.header.description).toBe('round trip: 炒飯 "toss"\n');
  });
  it('parse → write is stable, header first in the documented key order', () => {
    const text = `${HEADER}\n{"t":0,"p":[0,0.15,0],"q":[0,0,0,1]}\n{"t":0.008333333333333333,"p":[0,0.15,0],"q":[0,0,-0.0043633093,0.9999904807]}\n`;
    const once = writeRecording(parseRecording(text));
    expect(writeRecording(parseRecording(once))).toBe(once);
    expect(once.split('\n')[0]).toBe(HEADER.replace(',"hz":120', ''));
  });
  it('refuses to write what it would refuse to read, naming the sample', () => {
    const at = (t: number, x: number, w = 1) => ({ t, p: [x, 0.15, 0] as [number, number, number], q: [0, 0, 0, w] as [number, number, number, number] });
    const write = (...samples: ReturnType<typeof at>[]) => () => writeRecording({ header: newHeader(), samples });
    expect(write(at(0, 0), at(0.1, 2))).toThrow('sample 1: jump of 2.000 m in one sample (at most 0.5 m)');
    expect(write(at(0, 0), at(0.1, 0, 1.5))).toThrow(/^sample 1: quaternion is not unit/);
    expect(write(at(0, 0), at(Number.NaN, 0))).toThrow('sample 1: value 0 is NaN, not a finite number');
    expect(write()).toThrow(ChahanError);
  });
  it('accepts CRLF and trailing blank lines', () => {
    const r = parseRecording(`${HEADER}\r\n{"t":0,"p":[0,0.15,0],"q":[0,0,0,1]}\r\n\r\n\n`);
    expect(r.samples).toHaveLength(1);
  });
  it.each([
    ['', 1, /empty/],
    ['{"t":0,"p":[0,0,0],"q":[0,0,0,1]}', 1, /no "format"/],
    [HEADER.replace('"version":1', '"version":3'), 1, /unsupported version/],
    [HEADER.replace('"m"', '"mm"'), 1, /units/],
    [HEADER.replace('gravity -y', 'gravity -z'), 1, /frame/],
    [HEADER.replace('"hz":120', '"hz":0'), 1, /hz/],
    [HEADER, 2, /no samples/],
    [`${HEADER}\n{"t":0,"p":[0,0.15,0],"q":[0,0,0,1]}\n\n{"t":1,"p":[0,0.15,0],"q":[0,0,0,1]}`, 3, /blank line/],
    [`${HEADER}\n{"t":0,"p":[0,0.15],"q":[0,0,0,1]}`, 2, /"p"/],
    [`${HEADER}\n{"t":0,"p":[0,0.15,0],"q":[0,0,0,"1"]}`, 2, /"q"/],
    [`${HEADER}\n{"time":0,"p":[0,0.15,0],"q":[0,0,0,1]}`, 2, /"t"/],
    [`${HEADER}\n{"t":-1,"p":[0,0.15,0],"q":[0,0,0,1]}`, 2, /negative/],
    [`${HEADER}\n{"t":1,"p":[0,0.15,0],"q":[0,0,0,1]}\n{"t":1,"p":[0,0.15,0],"q":[0,0,0,1]}`, 3, /time does not advance \(1 s twice\)/],
    [`${HEADER}\n{"t":0,"p":[0,0.15,0],"q":[0,0,0,1]`, 2, /JSON/],
    [`${HEADER}\n[1,2]`, 2, /object/],
  ])('rejects malformed input %#, naming line %i', (text, line, msg) => {
    let err: unknown;
    try {
      parseRecording(text);
    } catch (e) {
      err = e;
    }
    expect(err).toBeInstanceOf(RecordingParseError);
    expect((err as RecordingParseError).line).toBe(line);
    expect((err as Error).message).toMatch(msg);
  });
  it('refuses position jumps and non-unit quaternions with the CLI\'s messages (it used to warn)', () => {
    const rest = '{"t":0,"p":[0,0.15,0],"q":[0,0,0,1]}';
    const jump = [HEADER, rest, '{"t":0.1,"p":[2,0.15,0],"q":[0,0,0,1]}'].join('\n');
    expect(() => parseRecording(jump)).toThrow('line 3: jump of 2.000 m in one sample (at most 0.5 m)');
    const skew = [HEADER, rest, '{"t":0.1,"p":[0,0.15,0],"q":[0,0,0,1.5]}'].join('\n');
    expect(() => parseRecording(skew)).toThrow('line 3: quaternion is not unit (norm 1.500000, tolerance 0.001)');
  });
});

describe('a recording held by the model (ModelRecording)', () => {
  it('interpolates position linearly and orientation by nlerp, clamping at the ends (Recording::pose_at)', () => {
    const q1 = quatAxisAngle([0, 0, 1], -0.4);
    const text = writeRecording({
      header: newHeader(),
      samples: [
        { t: 1, p: [0, 0.1, 0], q: [0, 0, 0, 1] },
        { t: 2, p: [0.2, 0.1, 0], q: q1 },
      ],
    });
    const pl = mod.openRecording(text);
    try {
      expect(pl.duration).toBe(2);
      expect(pl.poseAt(0.5).p[0]).toBe(0); // before the first sample: clamped
      expect(pl.poseAt(1.5).p[0]).toBeCloseTo(0.1, 12);
      expect(quatAngle(pl.poseAt(1.5).q, quatAxisAngle([0, 0, 1], -0.2))).toBeLessThan(1e-6);
      expect(pl.poseAt(5).p[0]).toBeCloseTo(0.2, 12);
      expect(pl.poseAt(1).p[0]).toBe(0); // rewinding works
      expect(() => pl.poseAt(Number.NaN)).toThrow('pose_at time: NaN is not a finite number');
    } finally {
      pl.free();
    }
    expect(() => pl.poseAt(0)).toThrow(/after free/);
  });
  it("plays the tool track as the pan's (Recording::tool_pose_at), and covers the file in replay.rs's steps", () => {
    const text = readFileSync(new URL('../../recordings/spatula-push.jsonl', import.meta.url), 'utf8');
    const rec = parseRecording(text);
    const pl = mod.openRecording(text);
    const [a, b] = [rec.samples[10]!, rec.samples[11]!];
    expect(pl.toolPoseAt(a.t)).toEqual(a.tool);
    const mid = pl.toolPoseAt((a.t + b.t) / 2)!;
    for (let i = 0; i < 3; i++) expect(mid.p[i]).toBeCloseTo((a.tool!.p[i]! + b.tool!.p[i]!) / 2, 12);
    expect(pl.toolPoseAt(1e9)).toEqual(rec.samples[rec.samples.length - 1]!.tool);
    // ceil(duration · hz − 1e-9): 13.9 s at 120 Hz is 1668 steps (the CLI's count).
    expect(pl.duration).toBe(13.9);
    expect(pl.stepCount(120)).toBe(1668);
    expect(pl.stepCount(60)).toBe(834);
    expect(() => pl.stepCount(5)).toThrow(/step rate 5 Hz/);
    pl.free();
    const still = mod.openRecording(writeRecording({ header: newHeader(), samples: [{ t: 0, p: [0, 0.15, 0], q: [0, 0, 0, 1] }] }));
    expect(still.toolPoseAt(0)).toBeNull();
    still.free();
  });
});

describe('Recorder', () => {
  it('writes a CLI-compatible recording starting at t = 0, in the scene the model runs', () => {
    const sim = mod.createSim({ model: Model.LatticeOnly });
    const r = new Recorder(mod, sim.sceneJson(120));
    sim.free();
    for (let i = 0; i < 10; i++) r.push(5 + i / 120, { p: [i * 0.001, 0.15, 0], q: quatAxisAngle([0, 0, 1], -i * 0.01) });
    const parsed = parseRecording(r.text());
    expect(parsed.samples[0]!.t).toBe(0);
    expect(parsed.samples).toHaveLength(10);
    expect(parsed.samples[9]!.t).toBeCloseTo(9 / 120, 6);
    expect(parsed.header.scene).toMatchObject({ model: 'lattice-only', hz: 120 });
    expect(parsed.header.description).toMatch(/^Recorded in the Chahan web app on /);
  });
});
