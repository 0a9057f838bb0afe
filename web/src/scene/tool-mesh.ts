/**
 * The spatula (鍋べら) and the ladle (お玉) as meshes, in the tool frame of
 * crates/chahan/src/tool.rs (origin at the carrying face's centre, y its normal, x towards the
 * tip, the handle leaving the heel towards −x and rising), with the rice the tool carries drawn
 * as grains on it (its heap's mesh heights).
 */
import * as THREE from 'three';
import { GrainInstances } from './grains';

const STEEL = new THREE.MeshStandardMaterial({ color: 0xc9ccd1, metalness: 0.85, roughness: 0.32, side: THREE.DoubleSide });
const WOOD = new THREE.MeshStandardMaterial({ color: 0x7a4a25, metalness: 0.0, roughness: 0.7 });
/** Most rice particles drawn on a tool (its heap has ≤ 160 points, a few clumps deep). */
const MAX_TOOL_PARTICLES = 1024;
/** Corner radii of the spatula's blade outline, m: a rounded tip, a squarer heel. */
const TIP_RADIUS_M = 0.022;
const HEEL_RADIUS_M = 0.006;

/** A rod from `a` to `b` (tool frame), radius r. */
function rod(a: THREE.Vector3, b: THREE.Vector3, r: number, mat: THREE.Material): THREE.Mesh {
  const len = a.distanceTo(b);
  const m = new THREE.Mesh(new THREE.CylinderGeometry(r, r, len, 12), mat);
  m.position.copy(a).add(b).multiplyScalar(0.5);
  m.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), b.clone().sub(a).normalize());
  m.castShadow = true;
  return m;
}

export function buildSpatula(): THREE.Group {
  const g = new THREE.Group();
  g.name = 'spatula';
  // The blade's outline (9 × 10 cm, the model's rectangle) with the rounded tip of a wok
  // spatula, extruded 3 mm down from the carrying face: read from any side as a blade, not a box.
  const [hx, hz] = [0.045, 0.05];
  const outline = new THREE.Shape();
  outline.moveTo(-hx + HEEL_RADIUS_M, -hz);
  outline.lineTo(hx - TIP_RADIUS_M, -hz);
  outline.quadraticCurveTo(hx, -hz, hx, -hz + TIP_RADIUS_M);
  outline.lineTo(hx, hz - TIP_RADIUS_M);
  outline.quadraticCurveTo(hx, hz, hx - TIP_RADIUS_M, hz);
  outline.lineTo(-hx + HEEL_RADIUS_M, hz);
  outline.quadraticCurveTo(-hx, hz, -hx, hz - HEEL_RADIUS_M);
  outline.lineTo(-hx, -hz + HEEL_RADIUS_M);
  outline.quadraticCurveTo(-hx, -hz, -hx + HEEL_RADIUS_M, -hz);
  const geo = new THREE.ExtrudeGeometry(outline, { depth: 0.003, bevelEnabled: false, curveSegments: 6 });
  geo.rotateX(Math.PI / 2); // shape (x, s) → (x, 0, s); the extrusion runs from y = 0 down to −3 mm
  const blade = new THREE.Mesh(geo, STEEL);
  blade.castShadow = true;
  g.add(blade);
  const rise = (25 * Math.PI) / 180;
  const heel = new THREE.Vector3(-0.045, 0, 0);
  const dir = new THREE.Vector3(-Math.cos(rise), Math.sin(rise), 0);
  const neckEnd = heel.clone().addScaledVector(dir, 0.09);
  g.add(rod(heel, neckEnd, 0.004, STEEL));
  g.add(rod(neckEnd, heel.clone().addScaledVector(dir, 0.24), 0.009, WOOD));
  return g;
}

export function buildLadle(): THREE.Group {
  const g = new THREE.Group();
  g.name = 'ladle';
  const a = 0.045;
  const d = 0.03;
  const rs = (a * a + d * d) / (2 * d);
  const cap = Math.acos((rs - d) / rs);
  const bowl = new THREE.Mesh(new THREE.SphereGeometry(rs, 32, 12, 0, Math.PI * 2, Math.PI - cap, cap), STEEL);
  bowl.position.set(0, rs, 0); // bottom of the cap at the origin
  bowl.castShadow = true;
  g.add(bowl);
  const rise = (60 * Math.PI) / 180;
  const heel = new THREE.Vector3(-a, d, 0);
  const dir = new THREE.Vector3(-Math.cos(rise), Math.sin(rise), 0);
  g.add(rod(heel, heel.clone().addScaledVector(dir, 0.17), 0.004, STEEL));
  g.add(rod(heel.clone().addScaledVector(dir, 0.17), heel.clone().addScaledVector(dir, 0.26), 0.009, WOOD));
  return g;
}

/**
 * Where the held tool meets the rice (issue 22, item 7: a depth cue): a soft dark contact
 * shadow on the rice straight below the tool's lowest point, darker and tighter as the tool
 * comes down, and a ring that turns the accent colour when the tool touches.
 */
export class ContactMarker {
  readonly root = new THREE.Group();
  private readonly shadow: THREE.Mesh<THREE.CircleGeometry, THREE.MeshBasicMaterial>;
  private readonly ring: THREE.Mesh<THREE.RingGeometry, THREE.MeshBasicMaterial>;
  /** The last gap between the tool's lowest point and the surface below it, m (NaN: none). */
  gapM = Number.NaN;

  constructor() {
    this.root.name = 'tool-contact';
    // A radial fade, black to clear (a DataTexture: no canvas needed, also in Node tests).
    const n = 32;
    const px = new Uint8Array(4 * n * n);
    for (let y = 0; y < n; y++)
      for (let x = 0; x < n; x++) {
        const r = Math.hypot(x + 0.5 - n / 2, y + 0.5 - n / 2) / (n / 2);
        px[4 * (y * n + x) + 3] = Math.round(255 * Math.max(0, 1 - r) ** 1.5);
      }
    const shadowTex = new THREE.DataTexture(px, n, n);
    shadowTex.needsUpdate = true;
    // Sized to the tools' footprints (the ladle's bowl is 9 cm across, the blade 10 cm wide).
    this.shadow = new THREE.Mesh(new THREE.CircleGeometry(0.07, 32), new THREE.MeshBasicMaterial({ color: 0x000000, map: shadowTex, transparent: true, depthWrite: false, opacity: 0.5 }));
    this.ring = new THREE.Mesh(new THREE.RingGeometry(0.05, 0.056, 48), new THREE.MeshBasicMaterial({ color: 0xffffff, transparent: true, depthWrite: false, opacity: 0.9, side: THREE.DoubleSide }));
    for (const m of [this.shadow, this.ring]) {
      m.rotation.x = -Math.PI / 2;
      m.renderOrder = 5;
      this.root.add(m);
    }
    this.shadow.position.y = 0.0015;
    this.ring.position.y = 0.002;
    this.root.visible = false;
  }

  /** The tool touches the rice (a gap under 4 mm, or rice on it). */
  touching = false;

  /** Shows the marker at `hit` (the parent's frame) for a tool `gap` m above it; null hides it. */
  place(hit: THREE.Vector3 | null, gap: number, carrying = false): void {
    this.root.visible = hit !== null;
    this.gapM = hit ? gap : Number.NaN;
    this.touching = hit !== null && (gap <= 0.004 || carrying);
    if (!hit) return;
    this.root.position.copy(hit);
    const near = Math.max(0, Math.min(1, 1 - gap / 0.12));
    this.shadow.material.opacity = 0.25 + 0.6 * near;
    this.shadow.scale.setScalar(1.4 - 0.5 * near);
    const touching = this.touching;
    this.ring.material.color.setHex(touching ? 0xf0b84a : 0xffffff);
    this.ring.scale.setScalar(touching ? 1.15 : 0.8 + 0.2 * near);
  }
}

/** Both tools, one shown at a time, and the rice on it. */
export class ToolView {
  readonly root = new THREE.Group();
  readonly contact = new ContactMarker();
  private readonly tools = [null, buildSpatula(), buildLadle()] as const;
  /** The rice on the tool, drawn as the pan's is: clumps of grains (`grains.ts`). */
  readonly rice: GrainInstances;
  private readonly particles = new Float32Array(4 * MAX_TOOL_PARTICLES);

  constructor(opts: { lowPoly?: boolean } = {}) {
    this.root.name = 'tool';
    for (const t of this.tools) if (t) this.root.add(t);
    this.rice = new GrainInstances(this.root, { nominalDiameter: 0.008, orientation: 'rest', salt: 77, castShadow: true, lowPoly: opts.lowPoly }, 256);
    this.root.visible = false;
  }

  /** Shows tool `kind` at `pose` (sim world), with its heap (x/z pairs, heights, m). */
  update(kind: number, pose: { p: number[]; q: number[] } | null, xz?: Float32Array, height?: Float32Array): void {
    this.root.visible = kind !== 0 && pose !== null;
    if (!this.root.visible || !pose) return;
    this.tools.forEach((t, i) => t && (t.visible = i === kind));
    this.root.position.fromArray(pose.p);
    this.root.quaternion.fromArray(pose.q);
    let n = 0;
    if (xz && height && height.length > 0) {
      const d = spacingOf(xz);
      const out = this.particles;
      // Each point's column as clumps one spacing across, stacked up to its height.
      for (let i = 0; i < height.length && n < MAX_TOOL_PARTICLES; i++) {
        const hgt = height[i]!;
        if (hgt < 5e-4) continue;
        const layers = Math.max(1, Math.min(6, Math.round(hgt / d)));
        for (let k = 0; k < layers && n < MAX_TOOL_PARTICLES; k++) {
          out[4 * n] = xz[2 * i]!;
          out[4 * n + 1] = (hgt * (k + 0.5)) / layers;
          out[4 * n + 2] = xz[2 * i + 1]!;
          out[4 * n + 3] = Math.min(d, 2 * hgt);
          n++;
        }
      }
      this.rice.update(out, n, 'position', d);
    } else {
      this.rice.update(this.particles, 0, 'position', 0.008);
    }
  }
}

/** Spacing of a heap's lattice from its points (x/z pairs): the nearest neighbour of the first. */
function spacingOf(xz: Float32Array): number {
  let best = Infinity;
  for (let i = 1; 2 * i + 1 < xz.length; i++) {
    const d = Math.hypot(xz[2 * i]! - xz[0]!, xz[2 * i + 1]! - xz[1]!);
    if (d > 1e-6 && d < best) best = d;
  }
  return Number.isFinite(best) ? best : 0.008;
}
