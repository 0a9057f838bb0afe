import { describe, expect, it } from 'vitest';
import { comparePlating, describePlating, PILE_COVER_MIN_M, platingAdvice, platingReport } from '../src/study/plating';

const vol = (plate: number, counter: number) => ({ initial: 8e-4, pan: 8e-4 - plate - counter, air: 0, plate, counter, tool: 0 });

describe('platingReport', () => {
  it('measures a cone built analytically: share, height and the footprint of its base', () => {
    // A cone of radius R and height H on a square lattice of spacing s: its covered area must
    // approach the disc of radius R·(1 − cover/H), and the top is H (sampled at the apex).
    const s = 0.002;
    const R = 0.06;
    const H = 0.04;
    const heights: number[] = [];
    for (let i = -50; i <= 50; i++)
      for (let j = -50; j <= 50; j++) heights.push(Math.max(0, H * (1 - Math.hypot(i * s, j * s) / R)));
    const r = platingReport(vol(3e-4, 2e-5), heights, s * s); // a square lattice: cells of s²
    expect(r.servedShare).toBeCloseTo(3e-4 / 8e-4, 12);
    expect(r.counterM3).toBe(2e-5);
    expect(r.pileHeightM).toBeCloseTo(H, 12);
    const rCover = R * (1 - PILE_COVER_MIN_M / H);
    expect(r.footprintM2).toBeGreaterThan(Math.PI * rCover * rCover * 0.97);
    expect(r.footprintM2).toBeLessThan(Math.PI * rCover * rCover * 1.03);
    expect(r.footprintDiameterM).toBeCloseTo(2 * rCover, 2);
  });

  it('ignores empty, negative and NaN points and reports an empty plate as zero', () => {
    const r = platingReport(vol(0, 0), [0, -1, Number.NaN, PILE_COVER_MIN_M * 0.5], 1e-4);
    expect(r.servedShare).toBe(0);
    expect(r.footprintM2).toBe(0);
    expect(r.pileHeightM).toBe(PILE_COVER_MIN_M * 0.5);
    expect(platingReport({ ...vol(0, 0), initial: 0 }, [], 1e-4).servedShare).toBe(0);
  });

  it('describes the result in words with units', () => {
    const text = describePlating(platingReport(vol(4e-4, 1e-5), [0.03, 0.02], 1e-4));
    expect(text).toContain('50 % served (400 mL)');
    expect(text).toContain('10 mL on the counter');
    expect(text).toContain('3.0 cm high');
  });
});

describe('plating advice (issue item 8)', () => {
  const report = (plate: number, counter: number, pileHeightM = 0.03) => ({ ...platingReport(vol(plate, counter), [], 1e-4), pileHeightM, footprintDiameterM: 0.12 });
  it('one piece of advice from the plate: lost first, then serve more, then spread, else keep; none before anything left the pan', () => {
    expect(platingAdvice(report(0, 0), 8e-4)).toBeNull();
    expect(platingAdvice(report(5e-4, 1e-4), 8e-4)!.key).toBe('less-lost');
    expect(platingAdvice(report(5e-4, 1e-4), 8e-4)!.text).toContain('100 mL');
    expect(platingAdvice(report(3e-4, 1e-5), 8e-4)!.key).toBe('serve-more');
    expect(platingAdvice(report(7.5e-4, 1e-5, 0.08), 8e-4)!.key).toBe('spread');
    expect(platingAdvice(report(7.5e-4, 1e-5), 8e-4)!.key).toBe('keep');
  });
  it('compares a try with the last one', () => {
    const c = comparePlating(report(3.7e-4, 2e-5), report(4.2e-4, 2e-5));
    expect(c).toContain('Last try: 46 % served, 20 mL lost');
    expect(c).toContain('this try: 53 % served (+7 points), 20 mL lost (same)');
  });
});
