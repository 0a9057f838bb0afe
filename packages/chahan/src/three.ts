/**
 * chahan/three: a three.js adapter. `RiceObject` is an Object3D in the simulation's world
 * frame (metres, y up) that draws the pan, the rice heightfield, its grains and the spill from
 * a Simulation's typed-array views. Call `update()` once a frame, after stepping.
 *
 *   const rice = new RiceObject(sim);
 *   scene.add(rice);
 *   renderer.setAnimationLoop(() => { sim.step(1 / 60, pose); rice.update(); renderer.render(scene, camera); });
 *
 * Self-contained and deliberately plain (standard materials, no textures): the web app in this
 * repository draws the same views with its own, richer scene code.
 */
import * as THREE from 'three';
import { Body } from './abi.js';
import { ChahanError, type BodyFrame, type BodyShape } from './bridge.js';
import type { Simulation } from './simulation.js';

export interface RiceObjectOptions {
  /** Draw a simple pan (floor, wall from the model's outline, handle). Default true. */
  pan?: boolean;
  /** Draw the plate and the rice on it. Default true. */
  plate?: boolean;
  /** Draw the rice spilled onto the counter (the counter itself is yours to draw). Default true. */
  counter?: boolean;
  /** Draw the existence-probability particles as grains on the heightfields. Default true. */
  grains?: boolean;
  /** Draw the free-fall spill and tossed rice as grains. Default true. */
  spill?: boolean;
  /** Most grains drawn per body (and for the spill). Default 20 000. */
  maxGrains?: number;
  riceColor?: THREE.ColorRepresentation;
  panColor?: THREE.ColorRepresentation;
  plateColor?: THREE.ColorRepresentation;
}

/** Rice thinner than this, m, is bare floor: its triangles are not drawn. */
const EMPTY_BELOW_M = 0.0006;
/** Bare lattice points sink this far under the floor, so the rice's edge meets the floor. */
const SINK_M = 0.001;
/** Grain shape: an ellipsoid of length 1 along x (scaled by the particle's diameter). */
const GRAIN_ASPECT = 0.42;

/** A stable pseudo-random number in [0, 1) for an integer (grain orientation). */
function hash01(i: number): number {
  let x = (i + 0x9e3779b9) | 0;
  x = Math.imul(x ^ (x >>> 16), 0x85ebca6b);
  x = Math.imul(x ^ (x >>> 13), 0xc2b2ae35);
  x ^= x >>> 16;
  return (x >>> 0) / 4294967296;
}

/** The rice surface of one body from its lattice, mesh heights and the model's triangles. */
class Heightfield {
  readonly mesh: THREE.Mesh;
  private readonly geometry = new THREE.BufferGeometry();
  private count = -1;
  private triangles = new Uint32Array(0);
  private index = new Uint32Array(0);
  private position = new Float32Array(0);

  constructor(material: THREE.Material) {
    this.mesh = new THREE.Mesh(this.geometry, material);
    this.mesh.frustumCulled = false; // bounds change every frame
    this.mesh.castShadow = true;
    this.mesh.receiveShadow = true;
  }

  /** `stepped`: the model draws mesh heights from its first step on; before it, the rice heights. */
  update(frame: BodyFrame, stepped: boolean): void {
    const n = frame.count;
    const tris = frame.triangles;
    if (n !== this.count || tris.length !== this.triangles.length) this.rebuild(frame);
    const pos = this.position;
    const xz = frame.latticeXZ;
    const h: ArrayLike<number> = stepped ? frame.meshHeight : frame.height;
    for (let i = 0; i < n; i++) {
      const hi = h[i]!;
      pos[3 * i] = xz[2 * i]!;
      pos[3 * i + 1] = hi > EMPTY_BELOW_M ? hi : -SINK_M;
      pos[3 * i + 2] = xz[2 * i + 1]!;
    }
    // Only triangles with rice at one corner at least: bare floor stays bare.
    const src = this.triangles;
    const idx = this.index;
    let m = 0;
    for (let t = 0; t < src.length; t += 3) {
      const a = src[t]!;
      const b = src[t + 1]!;
      const c = src[t + 2]!;
      if (h[a]! > EMPTY_BELOW_M || h[b]! > EMPTY_BELOW_M || h[c]! > EMPTY_BELOW_M) {
        idx[m++] = a;
        idx[m++] = b;
        idx[m++] = c;
      }
    }
    const g = this.geometry;
    g.setDrawRange(0, m);
    g.index!.needsUpdate = true;
    (g.getAttribute('position') as THREE.BufferAttribute).needsUpdate = true;
    g.computeVertexNormals();
    this.mesh.visible = m > 0;
  }

  private rebuild(frame: BodyFrame): void {
    this.count = frame.count;
    this.position = new Float32Array(3 * frame.count);
    // A copy (views are valid for this frame only), wound counter-clockwise seen from +y.
    const xz = frame.latticeXZ;
    const t = frame.triangles.slice();
    for (let k = 0; k < t.length; k += 3) {
      const a = t[k]!;
      const b = t[k + 1]!;
      const c = t[k + 2]!;
      const cross = (xz[2 * b + 1]! - xz[2 * a + 1]!) * (xz[2 * c]! - xz[2 * a]!) - (xz[2 * b]! - xz[2 * a]!) * (xz[2 * c + 1]! - xz[2 * a + 1]!);
      if (cross < 0) {
        t[k + 1] = c;
        t[k + 2] = b;
      }
    }
    this.triangles = t;
    this.index = new Uint32Array(t.length);
    // A mottled colour per lattice point (fried rice is not one flat colour): the rice's
    // colour times 0.82…1.06, and now and then a golden speck.
    const colour = new Float32Array(3 * frame.count);
    for (let i = 0; i < frame.count; i++) {
      const r = hash01(7 * i + 3);
      const k = 0.82 + 0.24 * hash01(i);
      const gold = r > 0.9 ? 0.85 : 1;
      colour[3 * i] = k;
      colour[3 * i + 1] = k * gold;
      colour[3 * i + 2] = k * gold * gold;
    }
    const g = this.geometry;
    g.setAttribute('color', new THREE.BufferAttribute(colour, 3));
    g.setAttribute('position', new THREE.BufferAttribute(this.position, 3).setUsage(THREE.DynamicDrawUsage));
    g.setIndex(new THREE.BufferAttribute(this.index, 1).setUsage(THREE.DynamicDrawUsage));
  }

  dispose(): void {
    this.geometry.dispose();
  }
}

/**
 * Per kind (0 rice, 1 egg, 2 scallion, 3 ham): the instance's colour and its shape as scales of
 * the grain ellipsoid (length, thickness, width): a rice grain, a flat egg bit, a thin disc of
 * scallion, a small cube-ish dice of ham.
 */
interface KindLook {
  colour: THREE.Color;
  scale: [number, number, number];
}
const SHAPE_SCALE: Record<string, [number, number, number]> = {
  grain: [1, GRAIN_ASPECT, GRAIN_ASPECT],
  bits: [0.9, 0.28, 0.75],
  ring: [0.7, 0.18, 0.7],
  cube: [0.6, 0.5, 0.6],
};

/** Particles (x, y, z, diameter) drawn as grain-shaped instances, coloured by their kind. */
class Grains {
  readonly mesh: THREE.InstancedMesh;
  private readonly colours: Float32Array;
  private readonly q = new THREE.Quaternion();
  private readonly e = new THREE.Euler();
  private readonly m = new THREE.Matrix4();
  private readonly v = new THREE.Vector3();
  private readonly s = new THREE.Vector3();

  constructor(
    geometry: THREE.BufferGeometry,
    material: THREE.Material,
    readonly capacity: number,
    private readonly tumble: boolean,
    private readonly salt: number,
    private readonly looks: readonly KindLook[],
  ) {
    this.mesh = new THREE.InstancedMesh(geometry, material, capacity);
    this.mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
    this.colours = new Float32Array(3 * capacity).fill(1);
    this.mesh.instanceColor = new THREE.InstancedBufferAttribute(this.colours, 3).setUsage(THREE.DynamicDrawUsage);
    this.mesh.frustumCulled = false;
    this.mesh.castShadow = true;
    this.mesh.count = 0;
  }

  /** `kinds`: one byte per particle (the model's *_kinds view), or none for all rice. */
  update(data: Float32Array, count: number, kinds?: Uint8Array): void {
    const n = Math.min(count, this.capacity);
    const out = this.mesh.instanceMatrix.array as Float32Array;
    const col = this.colours;
    const looks = this.looks;
    for (let i = 0; i < n; i++) {
      const x = data[4 * i]!;
      const y = data[4 * i + 1]!;
      const z = data[4 * i + 2]!;
      const d = data[4 * i + 3]!;
      const look = looks[kinds?.[i] ?? 0] ?? looks[0]!;
      const [sl, st, sw] = look.scale;
      col[3 * i] = look.colour.r;
      col[3 * i + 1] = look.colour.g;
      col[3 * i + 2] = look.colour.b;
      const r = hash01(i + this.salt);
      if (this.tumble) {
        this.e.set(r * 6.283, hash01(i + 7 * this.salt) * 6.283, hash01(i + 13 * this.salt) * 6.283);
        this.q.setFromEuler(this.e);
        this.m.compose(this.v.set(x, y, z), this.q, this.s.set(d * sl, d * st, d * sw));
        this.m.toArray(out, 16 * i);
      } else {
        // Lying on the rice: a yaw, the piece's half-thickness above the particle's centre.
        const c = Math.cos(r * 6.283);
        const s = Math.sin(r * 6.283);
        const l = d * sl;
        const t = d * st;
        const w = d * sw;
        const o = 16 * i;
        out[o] = c * l; out[o + 1] = 0; out[o + 2] = -s * l; out[o + 3] = 0;
        out[o + 4] = 0; out[o + 5] = t; out[o + 6] = 0; out[o + 7] = 0;
        out[o + 8] = s * w; out[o + 9] = 0; out[o + 10] = c * w; out[o + 11] = 0;
        out[o + 12] = x; out[o + 13] = y; out[o + 14] = z; out[o + 15] = 1;
      }
    }
    this.mesh.count = n;
    this.mesh.instanceMatrix.needsUpdate = true;
    this.mesh.instanceColor!.needsUpdate = true;
  }
}

/** Floor and walls from a body's outline polygon (body-local, floor at y = 0). */
function buildContainer(shape: BodyShape, material: THREE.Material, handle: boolean): THREE.Group {
  const g = new THREE.Group();
  const xz = shape.outlineXZ;
  const n = xz.length / 2;
  if (n < 3) return g;
  const outline = new THREE.Shape();
  for (let i = 0; i < n; i++) {
    // The shape's xy plane, rotated −90° about x: its y becomes −z.
    if (i === 0) outline.moveTo(xz[0]!, -xz[1]!);
    else outline.lineTo(xz[2 * i]!, -xz[2 * i + 1]!);
  }
  const floor = new THREE.Mesh(new THREE.ShapeGeometry(outline), material);
  floor.rotation.x = -Math.PI / 2;
  floor.receiveShadow = true;
  g.add(floor);
  const wall = Math.max(shape.wallHeightM, 0.004);
  const pos: number[] = [];
  for (let i = 0; i < n; i++) {
    const j = (i + 1) % n;
    const [ax, az, bx, bz] = [xz[2 * i]!, xz[2 * i + 1]!, xz[2 * j]!, xz[2 * j + 1]!];
    pos.push(ax, 0, az, bx, 0, bz, bx, wall, bz, ax, 0, az, bx, wall, bz, ax, wall, az);
  }
  const wg = new THREE.BufferGeometry();
  wg.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
  wg.computeVertexNormals();
  const walls = new THREE.Mesh(wg, material);
  walls.castShadow = walls.receiveShadow = true;
  g.add(walls);
  if (handle) {
    let minX = 0;
    for (let i = 0; i < n; i++) minX = Math.min(minX, xz[2 * i]!);
    const h = new THREE.Mesh(new THREE.BoxGeometry(0.2, 0.018, 0.03), material);
    h.position.set(minX - 0.1, wall * 0.8, 0);
    h.rotation.z = -0.12;
    h.castShadow = true;
    g.add(h);
  }
  return g;
}

const BODY_NAMES = ['pan', 'plate', 'counter'] as const;

/**
 * Draws one Simulation: a child group per body (posed from the model each frame) with its
 * container, rice heightfield and grains, and the spill in the simulation's world frame.
 */
export class RiceObject extends THREE.Object3D {
  readonly riceMaterial: THREE.MeshStandardMaterial;
  readonly grainMaterial: THREE.MeshStandardMaterial;
  readonly containerMaterials: THREE.MeshStandardMaterial[] = [];
  /** One group per drawn body, named 'pan', 'plate', 'counter'; follows the body's pose. */
  readonly bodies: THREE.Group[] = [];
  private readonly drawn: { body: Body; group: THREE.Group; field: Heightfield; grains: Grains | null }[] = [];
  private readonly spill: Grains[] = [];
  private readonly grainGeometry = new THREE.SphereGeometry(0.5, 8, 5);
  /** Colour and shape per ingredient kind (from the model's presets). */
  readonly kindLooks: readonly KindLook[];

  constructor(
    readonly sim: Simulation,
    options: RiceObjectOptions = {},
  ) {
    super();
    if (typeof sim !== 'object' || sim === null || typeof (sim as Simulation).view !== 'function') {
      throw new ChahanError('RiceObject: the first argument must be a Simulation (from Simulation.create())', -1);
    }
    this.name = 'chahan-rice';
    const o = { pan: true, plate: true, counter: true, grains: true, spill: true, maxGrains: 20000, ...options };
    this.riceMaterial = new THREE.MeshStandardMaterial({ color: o.riceColor ?? 0xe9cf8a, roughness: 0.7, metalness: 0, vertexColors: true });
    // White: each grain's colour is its kind's (per instance), rice in riceColor.
    this.grainMaterial = new THREE.MeshStandardMaterial({ color: 0xffffff, roughness: 0.55, metalness: 0 });
    const looks: KindLook[] = sim.ingredients.map((p) => ({
      colour: new THREE.Color(p.kind === 0 ? (o.riceColor ?? 0xf3e2b0) : p.colour),
      scale: SHAPE_SCALE[p.shape] ?? SHAPE_SCALE.grain!,
    }));
    if (looks.length === 0) looks.push({ colour: new THREE.Color(o.riceColor ?? 0xf3e2b0), scale: SHAPE_SCALE.grain! });
    this.kindLooks = looks;
    const wanted: [Body, boolean][] = [[Body.Pan, true], [Body.Plate, o.plate], [Body.Counter, o.counter]];
    for (const [body, on] of wanted) {
      if (!on) continue;
      const group = new THREE.Group();
      group.name = BODY_NAMES[body];
      const field = new Heightfield(this.riceMaterial);
      group.add(field.mesh);
      let grains: Grains | null = null;
      if (o.grains) {
        grains = new Grains(this.grainGeometry, this.grainMaterial, o.maxGrains, false, 1000 * body + 1, looks);
        group.add(grains.mesh);
      }
      const drawContainer = body === Body.Pan ? o.pan : body === Body.Plate;
      if (drawContainer) {
        const m = new THREE.MeshStandardMaterial({
          color: body === Body.Pan ? (o.panColor ?? 0x2b2c30) : (o.plateColor ?? 0xf4f4f0),
          roughness: body === Body.Pan ? 0.45 : 0.3,
          metalness: body === Body.Pan ? 0.6 : 0,
          side: THREE.DoubleSide,
        });
        this.containerMaterials.push(m);
        group.add(buildContainer(sim.shape(body), m, body === Body.Pan));
      }
      this.add(group);
      this.bodies.push(group);
      this.drawn.push({ body, group, field, grains });
    }
    if (o.spill) {
      for (const salt of [777, 4242]) {
        const g = new Grains(this.grainGeometry, this.grainMaterial, o.maxGrains, salt === 777, salt, looks);
        this.add(g.mesh);
        this.spill.push(g);
      }
    }
    this.update();
  }

  /** Re-reads the simulation's views (once a frame, after its steps) into the meshes. */
  update(): void {
    if (this.sim.disposed) return;
    const stepped = this.sim.time > 0;
    for (const d of this.drawn) {
      const frame = this.sim.view(d.body);
      const p = frame.pose;
      d.group.position.set(p[0]!, p[1]!, p[2]!);
      d.group.quaternion.set(p[3]!, p[4]!, p[5]!, p[6]!).normalize();
      d.field.update(frame, stepped);
      d.grains?.update(frame.ep, frame.epCount, frame.epKinds);
    }
    if (this.spill.length === 2) {
      const ff = this.sim.freeFall();
      this.spill[0]!.update(ff.data, ff.count, ff.kinds);
      const air = this.sim.airborne();
      this.spill[1]!.update(air.data, air.count, air.kinds);
    }
  }

  /** Frees the GPU resources (not the simulation). */
  override dispose(): void {
    this.traverse((o) => {
      const m = o as THREE.Mesh;
      if (m.isMesh && m.geometry !== this.grainGeometry) m.geometry.dispose();
    });
    this.grainGeometry.dispose();
    this.riceMaterial.dispose();
    this.grainMaterial.dispose();
    for (const m of this.containerMaterials) m.dispose();
    for (const d of this.drawn) d.field.dispose();
    this.removeFromParent();
    super.dispose();
  }
}
