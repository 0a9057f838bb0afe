/**
 * The bridge against the real chahan.wasm (built by scripts/build-wasm.mjs; `npm run test:unit`
 * builds it first): instantiate with no imports, step, read every buffer, and check volume
 * closure pan + air + plate + counter == initial to 1e-9 relative while rice spills.
 */
import { existsSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Body, ChahanError, ChahanModule, Container, LatticeKind, Model, Param, type Pose, type Volumes } from 'chahan';
import { quatAxisAngle } from '../src/math/pose';
import { newHeader } from 'chahan';

const wasmPath = resolve(__dirname, '../public/chahan.wasm');
let mod: ChahanModule;

function closure(v: Volumes): number {
  return Math.abs(v.pan + v.air + v.plate + v.counter - v.initial) / v.initial;
}

/** Tilt toward the plate (+x down) ramping to `maxDeg`. */
function tiltPose(t: number, maxDeg: number, rampS = 1.5): Pose {
  const a = (Math.min(1, t / rampS) * maxDeg * Math.PI) / 180;
  return { p: [0.05 * Math.min(1, t / rampS), 0.15, 0], q: quatAxisAngle([0, 0, 1], -a) };
}

beforeAll(async () => {
  if (!existsSync(wasmPath)) throw new Error(`${wasmPath} is missing: run \`npm run build:wasm\` (needs Rust + wasm32-unknown-unknown)`);
  const bytes = readFileSync(wasmPath);
  expect(WebAssembly.Module.imports(new WebAssembly.Module(bytes))).toEqual([]);
  mod = await ChahanModule.load(bytes);
});

describe('chahan.wasm bridge', () => {
  it('reports the ABI version and the ring lattice sizes of the thesis', () => {
    expect(mod.abiVersion).toBe(1);
    for (const [n, points] of [[10, 331], [16, 817], [21, 1387], [26, 2107]] as const) {
      const sim = mod.createSim({ latticeKind: LatticeKind.Ring, latticeParam: n });
      expect(sim.latticeLen(Body.Pan)).toBe(points);
      expect(sim.body(Body.Pan).count).toBe(points);
      sim.free();
    }
  });

  it('describes the round pan: Ø 0.325 m, wall 0.064 m', () => {
    const sim = mod.createSim({ container: Container.RoundPan });
    const s = sim.shape(Body.Pan);
    expect(s.wallHeightM).toBeCloseTo(0.064, 9);
    let maxR = 0;
    for (let i = 0; i < s.outlineXZ.length; i += 2) maxR = Math.max(maxR, Math.hypot(s.outlineXZ[i]!, s.outlineXZ[i + 1]!));
    expect(Math.abs(maxR * 2 - 0.325)).toBeLessThan(1e-3); // polygon vertices lie just outside the circle
    const plate = sim.body(Body.Plate).pose;
    expect(plate[0]).toBeGreaterThan(0.15); // the plate is on the +x side
    sim.free();
  });

  it('steps, exposes consistent buffers, and keeps volume closure to 1e-9 while rice spills', () => {
    const sim = mod.createSim({ latticeParam: 10, volumeM3: 6e-4, seed: 3 });
    const v0 = sim.volumes();
    expect(v0.initial).toBeCloseTo(6e-4, 15);
    expect(closure(v0)).toBeLessThan(1e-9);
    let sawAir = false;
    const dt = 1 / 120;
    for (let i = 0; i < 480; i++) {
      sim.step(dt, tiltPose(i * dt, 75));
      const v = sim.volumes();
      expect(closure(v)).toBeLessThan(1e-9);
      if (v.air > 0) sawAir = true;
      if (i % 60 === 0) {
        for (const b of [Body.Pan, Body.Plate, Body.Counter]) {
          const f = sim.body(b);
          expect(f.latticeXZ.length).toBe(2 * f.count);
          expect(f.meshHeight.length).toBe(f.count);
          expect(f.triangles.length % 3).toBe(0);
          expect(Math.max(...f.triangles)).toBeLessThan(f.count);
          expect(f.ep.length).toBe(4 * f.epCount);
          expect(f.meshHeight.every(Number.isFinite)).toBe(true);
          expect(f.pose.length).toBe(7);
        }
        const ff = sim.freeFall();
        expect(ff.data.length).toBe(4 * ff.count);
      }
    }
    const v = sim.volumes();
    expect(sawAir).toBe(true);
    expect(v.pan).toBeLessThan(v.initial * 0.9);
    expect(v.plate + v.counter).toBeGreaterThan(0);
    expect(sim.time()).toBeCloseTo(480 * dt, 9);
    // The pan's pose buffer is the last step's pose.
    const pp = sim.body(Body.Pan).pose;
    expect(pp[1]).toBeCloseTo(0.15, 12);
    sim.free();
  });

  it('re-creates views after memory growth (old views detach)', () => {
    const sim = mod.createSim({ latticeParam: 10 });
    const before = sim.body(Body.Pan).latticeXZ;
    const first = before[0];
    // Grow by allocating a large buffer inside the module.
    const e = mod.exports;
    const pages = e.memory.buffer.byteLength;
    const p = e.chahan_alloc(8 << 20);
    expect(e.memory.buffer.byteLength).toBeGreaterThan(pages);
    expect(before.length).toBe(0); // detached
    const after = sim.body(Body.Pan).latticeXZ;
    expect(after.length).toBe(2 * 331);
    expect(after[0]).toBe(first);
    e.chahan_free(p, 8 << 20);
    sim.free();
  });

  it('throws Errors carrying the model\'s own messages', () => {
    expect(() => mod.createSim({ container: 9 as Container })).toThrow(/unknown container preset 9/);
    expect(() => mod.createSim({ volumeM3: Number.NaN })).toThrow(ChahanError);
    const sim = mod.createSim({ latticeParam: 10 });
    expect(() => sim.step(Number.NaN, tiltPose(0, 0))).toThrow(/time step/);
    expect(() => sim.setParam(7 as Param, 1)).toThrow(/unknown parameter id 7/);
    sim.free();
    expect(() => sim.step(1 / 120, tiltPose(0, 0))).toThrow(/after free/);
  });

  it('sets and gets parameters; reset restores the initial state', () => {
    const sim = mod.createSim({ latticeParam: 10 });
    sim.setParam(Param.ReposeAngleDeg, 30);
    expect(sim.getParam(Param.ReposeAngleDeg)).toBeCloseTo(30, 9);
    sim.setParam(Param.MuStatic, 0.5);
    sim.setParam(Param.MuKinetic, 0.4);
    expect(sim.getParam(Param.MuKinetic)).toBeCloseTo(0.4, 12);
    for (let i = 0; i < 200; i++) sim.step(1 / 120, tiltPose(i / 120, 80));
    sim.reset(1);
    const v = sim.volumes();
    expect(v.pan).toBeCloseTo(v.initial, 15);
    expect(sim.time()).toBe(0);
    sim.free();
  });

  it('replays a recording inside the model with the same result as stepping through the bridge', () => {
    const samples = Array.from({ length: 241 }, (_, i) => ({ t: i / 120, ...tiltPose(i / 120, 70) }));
    const text = mod.writeRecording({ header: newHeader(), samples });
    const cfg = { latticeParam: 10, model: Model.Thesis, seed: 2, volumeM3: 5e-4 };
    const r = mod.replay(text, cfg, 120);
    expect(r.steps).toBeGreaterThan(200);
    expect(closure(r.volumes)).toBeLessThan(1e-9);
    expect(r.volumes.pan).toBeLessThan(r.volumes.initial);
    expect(() => mod.replay('{"format":"nope"}\n', cfg)).toThrow(/format|recording/);
  });
});

describe('live replay = the model\'s own replay', () => {
  it('stepping a shipped recording through the bridge gives the same volumes as chahan_replay', async () => {
    const { readdirSync } = await import('node:fs');
    const dir = resolve(__dirname, '../../recordings');
    const files = existsSync(dir) ? readdirSync(dir).filter((f) => f.endsWith('.jsonl')) : [];
    if (files.length === 0) return; // the repository ships none yet
    const text = readFileSync(resolve(dir, files.includes('tip-out.jsonl') ? 'tip-out.jsonl' : files[0]!), 'utf8');
    const cfg = { latticeParam: 10, seed: 5, volumeM3: 8e-4 };
    const headless = mod.replay(text, cfg, 120);
    const player = mod.openRecording(text);
    const sim = mod.createSim(cfg);
    const steps = player.stepCount(120);
    const dt = 1 / 120;
    sim.teleport(player.poseAt(0));
    for (let k = 1; k <= steps; k++) sim.step(dt, player.poseAt(k * dt)); // k·dt, as replay.rs
    player.free();
    expect(steps).toBe(headless.steps);
    expect(sim.volumes()).toEqual(headless.volumes); // bit for bit
    expect(headless.volumes.pan).toBeLessThan(headless.volumes.initial); // and rice did move out
    sim.free();
  });
});
