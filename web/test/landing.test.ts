/** Where a pour lands, as drawn (issue 22, item 10): a landing column is drawn heaped, volume kept. */
import { describe, expect, it } from 'vitest';
import { DRAWN_SLOPE, LandingRelax } from '../src/scene/landing';

/** A square lattice of n × n points, spacing h, two triangles per cell. */
function grid(n: number, h: number) {
  const xz = new Float32Array(2 * n * n);
  const tris: number[] = [];
  for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) xz.set([i * h, j * h], 2 * (j * n + i));
  for (let j = 0; j + 1 < n; j++)
    for (let i = 0; i + 1 < n; i++) {
      const a = j * n + i;
      tris.push(a, a + 1, a + n, a + 1, a + n + 1, a + n);
    }
  return { xz, tris: Uint32Array.from(tris) };
}

describe('landing relax', () => {
  it('draws a 20 cm column as a heap no steeper than the drawn slope, keeping its volume', () => {
    const n = 21;
    const h = 0.01;
    const { xz, tris } = grid(n, h);
    const heights = new Float32Array(n * n);
    heights[10 * n + 10] = 0.2;
    const r = new LandingRelax();
    const out = r.relax(heights, xz, tris);
    expect(Math.max(...out)).toBeLessThan(0.05);
    expect(out.reduce((s, x) => s + x, 0)).toBeCloseTo(0.2, 5);
    expect(r.passes).toBeGreaterThan(0);
    expect(heights[10 * n + 10]).toBeCloseTo(0.2, 7); // the model's buffer is not touched
    for (let k = 0; k < tris.length; k += 3) {
      const a = tris[k]!;
      const b = tris[k + 1]!;
      if (Math.abs(out[a]! - out[b]!) > 1e-9) expect(Math.abs(out[a]! - out[b]!) / h).toBeLessThan(DRAWN_SLOPE * 1.6);
    }
  });

  it('leaves a pile under the slope as the model has it', () => {
    const n = 9;
    const { xz, tris } = grid(n, 0.01);
    const heights = Float32Array.from({ length: n * n }, (_, i) => 0.02 + 0.002 * (i % n));
    const r = new LandingRelax();
    expect([...r.relax(heights, xz, tris)]).toEqual([...heights]);
    expect(r.passes).toBe(0);
  });
});
