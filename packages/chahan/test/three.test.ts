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
});
