/**
 * chahan/three without a GPU: RiceObject builds its meshes from the views and follows them
 * (three's scene graph runs in Node; only drawing needs WebGL, see test/e2e-pack.mjs).
 */
import { readFileSync } from 'node:fs';
import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { loadChahan, Simulation, tiltPose } from '../src/index.js';
import { RiceObject } from '../src/three.js';

describe('RiceObject', () => {
  it('draws the pan, the rice, its grains and the spill from the views, once a frame', async () => {
    const module = await loadChahan(readFileSync(new URL('../dist/chahan.wasm', import.meta.url)));
    const sim = new Simulation(module, { lattice: 'ring:10' });
    const rice = new RiceObject(sim);
    expect(rice).toBeInstanceOf(THREE.Object3D);
    expect(rice.bodies.map((b) => b.name)).toEqual(['pan', 'plate', 'counter']);
    const pan = rice.bodies[0]!;
    expect(pan.position.y).toBeCloseTo(0.15, 9);
    const meshes: THREE.Mesh[] = [];
    pan.traverse((o) => (o as THREE.Mesh).isMesh && meshes.push(o as THREE.Mesh));
    const field = meshes.find((m) => !(m as THREE.InstancedMesh).isInstancedMesh && m.geometry.index !== null && m.geometry.getAttribute('position').count === 331)!;
    expect(field.geometry.drawRange.count).toBe(sim.view('pan').triangles.length); // evenly spread: every triangle has rice
    const grains = meshes.find((m) => (m as THREE.InstancedMesh).isInstancedMesh) as THREE.InstancedMesh;
    expect(grains.count).toBe(sim.view('pan').epCount);
    for (let i = 1; i <= 360; i++) {
      sim.step(1 / 120, tiltPose((-Math.min(1, i / 120) * 70 * Math.PI) / 180));
      rice.update();
    }
    expect(pan.quaternion.angleTo(new THREE.Quaternion())).toBeCloseTo((70 * Math.PI) / 180, 6);
    const spilled = sim.freeFall().count + sim.view('plate').epCount + sim.view('counter').epCount;
    expect(spilled).toBeGreaterThan(0);
    const plateGrains = rice.bodies[1]!.children.find((o) => (o as THREE.InstancedMesh).isInstancedMesh) as THREE.InstancedMesh;
    expect(plateGrains.count).toBe(sim.view('plate').epCount);
    expect(field.geometry.drawRange.count).toBeLessThan(sim.view('pan').triangles.length); // bare floor where the rice left
    rice.dispose();
    sim.dispose();
    expect(() => new RiceObject({} as never)).toThrow(/RiceObject: the first argument must be a Simulation/);
  });

  it("colours each grain by its kind with the model's preset colours", async () => {
    const module = await loadChahan(readFileSync(new URL('../dist/chahan.wasm', import.meta.url)));
    const sim = new Simulation(module, { lattice: 'ring:10' });
    sim.layIngredient('egg', 50e-6, [-0.05, 0], 0.06);
    const rice = new RiceObject(sim);
    const grains = rice.bodies[0]!.children.find((o) => (o as THREE.InstancedMesh).isInstancedMesh) as THREE.InstancedMesh;
    const kinds = sim.view('pan').epKinds;
    const egg = new THREE.Color(sim.ingredients[1]!.colour);
    const c = new THREE.Color();
    const near = (a: THREE.Color, b: THREE.Color) => Math.abs(a.r - b.r) + Math.abs(a.g - b.g) + Math.abs(a.b - b.b) < 1e-5;
    let eggs = 0;
    for (let i = 0; i < grains.count; i++) {
      grains.getColorAt(i, c);
      if (kinds[i] === 1) {
        eggs++;
        expect(near(c, egg)).toBe(true);
      } else expect(near(c, egg)).toBe(false);
    }
    expect(eggs).toBeGreaterThan(0);
    // A pour of scallion falls as scallion-green pieces.
    sim.pourIngredient('scallion', 20e-6, [0.02, 0], 0.04).step();
    rice.update();
    const ff = sim.freeFall();
    const spill = rice.children.find((o) => (o as THREE.InstancedMesh).isInstancedMesh) as THREE.InstancedMesh;
    expect(spill.count).toBe(ff.count);
    spill.getColorAt(0, c);
    expect(near(c, new THREE.Color(sim.ingredients[2]!.colour))).toBe(true);
    rice.dispose();
    sim.dispose();
  });
});
