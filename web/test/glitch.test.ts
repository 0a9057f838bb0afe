import { describe, expect, it } from 'vitest';
import { PoseGlitchFilter, ScalarGlitchFilter } from '../src/input/glitch-filter';
import { quatAxisAngle } from '../src/math/pose';
import type { Pose } from 'chahan';

const at = (x: number, angle = 0): Pose => ({ p: [x, 0.15, 0], q: quatAxisAngle([0, 0, 1], angle) });

describe('PoseGlitchFilter', () => {
  it('passes plausible samples (and normalises quaternions)', () => {
    const f = new PoseGlitchFilter();
    expect(f.push(at(0))!.p[0]).toBe(0);
    expect(f.push(at(0.1, 0.5))!.p[0]).toBe(0.1);
    const scaled = f.push({ p: [0.1, 0.15, 0], q: [0, 0, 0, 2] })!;
    expect(Math.hypot(...scaled.q)).toBeCloseTo(1, 12);
    expect(f.rejected).toBe(0);
  });
  it('holds the last good value on NaN, infinity and zero quaternions', () => {
    const f = new PoseGlitchFilter();
    f.push(at(0.05));
    for (const bad of [
      { p: [Number.NaN, 0, 0], q: [0, 0, 0, 1] },
      { p: [0, Number.POSITIVE_INFINITY, 0], q: [0, 0, 0, 1] },
      { p: [0, 0, 0], q: [0, 0, 0, Number.NaN] },
      { p: [0, 0, 0], q: [0, 0, 0, 0] },
    ] as Pose[]) {
      expect(f.push(bad)!.p[0]).toBe(0.05);
    }
    expect(f.rejected).toBe(4);
  });
  it('holds on a jump > 0.5 m or a turn > 90° in one sample', () => {
    const f = new PoseGlitchFilter();
    f.push(at(0));
    expect(f.push(at(0.6))!.p[0]).toBe(0);
    expect(f.push(at(0, 2))!.q).toEqual(at(0).q);
    expect(f.push(at(0.01, 0.1))!.p[0]).toBe(0.01); // back to normal: accepted
  });
  it('a single spike between good samples is dropped, and nothing before the first good sample is invented', () => {
    const f = new PoseGlitchFilter();
    expect(f.push({ p: [Number.NaN, 0, 0], q: [0, 0, 0, 1] })).toBeNull();
    f.push(at(0));
    expect(f.push(at(3))!.p[0]).toBe(0);
    expect(f.push(at(0.002))!.p[0]).toBe(0.002);
  });
  it('accepts a persistent relocation after reacquireSamples consistent samples', () => {
    const f = new PoseGlitchFilter();
    f.push(at(0));
    let out = at(0);
    for (let i = 0; i < f.options.reacquireSamples; i++) out = f.push(at(1 + i * 0.001))!;
    expect(out.p[0]).toBeGreaterThan(1);
  });
});

describe('ScalarGlitchFilter', () => {
  it('holds on non-finite and on jumps', () => {
    const f = new ScalarGlitchFilter(5);
    expect(f.push(1)).toBe(1);
    expect(f.push(Number.NaN)).toBe(1);
    expect(f.push(100)).toBe(1);
    expect(f.push(3)).toBe(3);
  });
});
