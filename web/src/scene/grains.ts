/**
 * Rice grains for particles (existence-probability and free-fall) as one InstancedMesh.
 *
 * Each instance is an elongated ellipsoid (width = the particle's diameter, length twice that)
 * with a random orientation and tint chosen by hashing the particle's index: the same index
 * keeps its look from frame to frame, so grains don't flicker as the model updates them.
 * Matrices are written straight into instanceMatrix.array (no Object3D per grain).
 */
import * as THREE from 'three';

/** A few of the particles are egg, spring onion or red bits rather than rice. */
const PALETTE: { color: THREE.Color; weight: number; scale: number }[] = [
  { color: new THREE.Color('#f3dfa8'), weight: 0.38, scale: 1 },
  { color: new THREE.Color('#e9c77d'), weight: 0.3, scale: 1 },
  { color: new THREE.Color('#d9a95a'), weight: 0.16, scale: 1 },
  { color: new THREE.Color('#b57e3a'), weight: 0.06, scale: 1 },
  { color: new THREE.Color('#f4c21d'), weight: 0.06, scale: 1.25 }, // egg
  { color: new THREE.Color('#5d9e2f'), weight: 0.025, scale: 0.9 }, // spring onion
  { color: new THREE.Color('#c8464b'), weight: 0.015, scale: 1.1 }, // char siu / carrot
];

function hash(i: number, salt: number): number {
  let h = (Math.imul(i ^ salt, 0x9e3779b1) ^ 0x85ebca6b) >>> 0;
  h = Math.imul(h ^ (h >>> 16), 0x7feb352d) >>> 0;
  h = Math.imul(h ^ (h >>> 15), 0x846ca68b) >>> 0;
  return ((h ^ (h >>> 16)) >>> 0) / 4294967296;
}

export class GrainInstances {
  readonly mesh: THREE.InstancedMesh;
  private capacity: number;
  /** Per index: rotation matrix columns (9) × per-axis scale factor, cached. */
  private basis = new Float32Array(0);
  private tint = new Float32Array(0);
  private readonly geometry: THREE.BufferGeometry;
  private readonly material: THREE.Material;

  constructor(
    private readonly parent: THREE.Object3D,
    initialCapacity = 1024,
    private readonly salt = 0,
    castShadow = true,
  ) {
    this.geometry = new THREE.SphereGeometry(0.5, 10, 6);
    this.material = new THREE.MeshStandardMaterial({ color: 0xffffff, roughness: 0.45, metalness: 0 });
    this.capacity = initialCapacity;
    this.mesh = this.makeMesh(initialCapacity, castShadow);
    parent.add(this.mesh);
  }

  private makeMesh(cap: number, castShadow: boolean): THREE.InstancedMesh {
    const m = new THREE.InstancedMesh(this.geometry, this.material, cap);
    m.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
    m.castShadow = castShadow;
    m.receiveShadow = true;
    m.frustumCulled = false;
    m.count = 0;
    this.ensureKeys(cap);
    const colors = new Float32Array(3 * cap);
    colors.set(this.tint.subarray(0, 3 * cap));
    m.instanceColor = new THREE.InstancedBufferAttribute(colors, 3);
    return m;
  }

  private ensureKeys(cap: number): void {
    const old = this.basis.length / 9;
    if (old >= cap) return;
    const basis = new Float32Array(9 * cap);
    basis.set(this.basis);
    const tint = new Float32Array(3 * cap);
    tint.set(this.tint);
    const q = new THREE.Quaternion();
    const m = new THREE.Matrix4();
    const e = new THREE.Euler();
    const c = new THREE.Color();
    const total = PALETTE.reduce((s, p) => s + p.weight, 0);
    for (let i = old; i < cap; i++) {
      e.set(hash(i, this.salt + 1) * Math.PI * 2, hash(i, this.salt + 2) * Math.PI * 2, hash(i, this.salt + 3) * Math.PI * 2);
      q.setFromEuler(e);
      m.makeRotationFromQuaternion(q);
      let r = hash(i, this.salt + 4) * total;
      let entry = PALETTE[0]!;
      for (const p of PALETTE) {
        if (r < p.weight) {
          entry = p;
          break;
        }
        r -= p.weight;
      }
      const jitter = 0.85 + 0.3 * hash(i, this.salt + 5);
      const sx = entry.scale * jitter; // the unit-diameter sphere scaled to the particle diameter
      const sy = sx;
      const sz = 2 * sx; // elongated: twice as long as wide
      const el = m.elements;
      basis.set([el[0]! * sx, el[1]! * sx, el[2]! * sx, el[4]! * sy, el[5]! * sy, el[6]! * sy, el[8]! * sz, el[9]! * sz, el[10]! * sz], 9 * i);
      c.copy(entry.color).offsetHSL(0, 0, (hash(i, this.salt + 6) - 0.5) * 0.08);
      tint.set([c.r, c.g, c.b], 3 * i);
    }
    this.basis = basis;
    this.tint = tint;
  }

  /** Draws `count` particles from `data` (x, y, z, diameter per particle, in the parent's frame). */
  update(data: Float32Array, count: number): void {
    if (count > this.capacity) {
      let cap = this.capacity;
      while (cap < count) cap *= 2;
      const castShadow = this.mesh.castShadow;
      this.parent.remove(this.mesh);
      this.mesh.dispose();
      this.capacity = cap;
      (this as { mesh: THREE.InstancedMesh }).mesh = this.makeMesh(cap, castShadow);
      this.parent.add(this.mesh);
    }
    const out = this.mesh.instanceMatrix.array as Float32Array;
    const b = this.basis;
    for (let i = 0; i < count; i++) {
      const d = data[4 * i + 3]!;
      const o = 16 * i;
      const k = 9 * i;
      out[o] = b[k]! * d;
      out[o + 1] = b[k + 1]! * d;
      out[o + 2] = b[k + 2]! * d;
      out[o + 3] = 0;
      out[o + 4] = b[k + 3]! * d;
      out[o + 5] = b[k + 4]! * d;
      out[o + 6] = b[k + 5]! * d;
      out[o + 7] = 0;
      out[o + 8] = b[k + 6]! * d;
      out[o + 9] = b[k + 7]! * d;
      out[o + 10] = b[k + 8]! * d;
      out[o + 11] = 0;
      out[o + 12] = data[4 * i]!;
      out[o + 13] = data[4 * i + 1]!;
      out[o + 14] = data[4 * i + 2]!;
      out[o + 15] = 1;
    }
    this.mesh.count = count;
    this.mesh.instanceMatrix.clearUpdateRanges();
    this.mesh.instanceMatrix.addUpdateRange(0, 16 * count);
    this.mesh.instanceMatrix.needsUpdate = true;
  }

  dispose(): void {
    this.parent.remove(this.mesh);
    this.mesh.dispose();
    this.geometry.dispose();
    this.material.dispose();
  }
}
