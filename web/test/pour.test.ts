/** The spill drawn as a sheet (issue 22, item 10): over the spilling stretch, never above the lip, varied sizes. */
import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { panRim, PourDrawing, spillStretch } from '../src/scene/pour';

/** A round pan of radius 0.14 m, lip 0.064 m, with a ring of lattice points at its rim. */
function pan() {
  const n = 64;
  const outline = new Float32Array(2 * n);
  const xz = new Float32Array(2 * n);
  for (let i = 0; i < n; i++) {
    const a = (2 * Math.PI * i) / n;
    outline.set([0.14 * Math.cos(a), 0.14 * Math.sin(a)], 2 * i);
    xz.set([0.135 * Math.cos(a), 0.135 * Math.sin(a)], 2 * i);
  }
  const rim = panRim(outline, 0.064, 0.01, xz);
  // Rice piled against the +x rim: high within ±30°, lower to ±50°, none beyond.
  const heights = Float64Array.from({ length: n }, (_, i) => {
    const d = Math.abs(Math.atan2(xz[2 * i + 1]!, xz[2 * i]!));
    return d < Math.PI / 6 ? 0.03 : d < (5 * Math.PI) / 18 ? 0.01 : 0;
  });
  return { rim, heights };
}

describe('pour drawing', () => {
  it('finds the stretch of rim where the pile stands high', () => {
    const { rim, heights } = pan();
    const [lo, hi] = spillStretch(rim, heights, 0);
    expect(lo).toBeCloseTo(-Math.PI / 6, 1);
    expect(hi).toBeCloseTo(Math.PI / 6, 1);
    expect(spillStretch(rim, new Float64Array(heights.length), 0)).toEqual([0, 0]);
  });

  it('spreads particles leaving at one point over the stretch, below the lip, in varied sizes', () => {
    const { rim, heights } = pan();
    const panObj = new THREE.Object3D();
    panObj.position.set(0.1, 0.2, 0);
    panObj.quaternion.setFromAxisAngle(new THREE.Vector3(0, 0, 1), -0.6); // tilted towards +x
    panObj.updateMatrix();
    // 200 particles at one exit point, just over the lip, falling (pan frame → world).
    const n = 200;
    const data = new Float32Array(4 * n);
    const p = new THREE.Vector3();
    for (let i = 0; i < n; i++) {
      p.set(0.145 + 0.001 * (i % 7), 0.068 - 0.002 * (i % 11), 0).applyMatrix4(panObj.matrix);
      data.set([p.x, p.y, p.z, 0.01], 4 * i);
    }
    const drawn = new PourDrawing(rim).draw(data, n, panObj, heights);
    const inv = panObj.matrix.clone().invert();
    const angles: number[] = [];
    const sizes: number[] = [];
    for (let i = 0; i < n; i++) {
      p.set(drawn[4 * i]!, drawn[4 * i + 1]!, drawn[4 * i + 2]!).applyMatrix4(inv);
      expect(p.y).toBeLessThanOrEqual(0.064);
      if (p.y > 0.064 - 0.015) expect(Math.hypot(p.x, p.z)).toBeGreaterThanOrEqual(0.14);
      angles.push(Math.atan2(p.z, p.x));
      sizes.push(drawn[4 * i + 3]!);
    }
    const [lo, hi] = spillStretch(rim, heights, 0);
    expect(Math.max(...angles) - Math.min(...angles)).toBeGreaterThan(0.85 * (hi - lo));
    const mean = sizes.reduce((s, x) => s + x, 0) / n;
    expect(mean).toBeGreaterThan(0.009);
    expect(mean).toBeLessThan(0.011);
    expect(Math.max(...sizes) / Math.min(...sizes)).toBeGreaterThan(1.6);
  });

  it('leaves ingredients poured in from above where the model has them', () => {
    const { rim, heights } = pan();
    const panObj = new THREE.Object3D();
    const data = Float32Array.from([0.02, 0.114, -0.01, 0.008]);
    const drawn = new PourDrawing(rim).draw(data, 1, panObj, heights);
    expect([...drawn.subarray(0, 4)]).toEqual([...data]);
  });
});
