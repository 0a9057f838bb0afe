/**
 * How the pan's spill is drawn as it falls (issue 22, item 10: a pour that looks poured).
 *
 * The model collects the spill at the lattice point nearest to where it crosses the rim and
 * lets whole particles go from there, one point per step: drawn as they are, successive steps
 * stack into a thin vertical streak, and a particle that has just left sits on the rim with
 * half of it above the lip. Rice poured from a pan leaves as a sheet over the whole stretch of
 * rim the pile meets. So, for drawing only (the model's particles, volumes and landings are
 * untouched):
 *
 *   - the spilling stretch is the run of rim points, on the side the spill leaves by, whose
 *     rice stands at least half as high as the highest there (`spillStretch`);
 *   - each falling particle (one at or past the rim; ingredients poured from above are drawn
 *     where they are) is moved along the rim by the chord from its exit point to a point of the
 *     stretch chosen by a fixed hash of its index — a constant shift, so its flight stays the
 *     model's parabola, started at another point of the rim;
 *   - its centre is never drawn above the lip (a quarter of its size below it at most), and while it is level with the lip it sits just
 *     outside the wall (not in it);
 *   - its size varies by a fixed hash (0.65–1.35 × the model's diameter, or for the carry's
 *     slivers under a millimetre, of 0.4 spacing): grains and clumps of different sizes, not one
 *     look repeated.
 */
import * as THREE from 'three';
import { hash01 } from './grains';

/** Half-width limit of the spilling stretch around the exit direction, rad. */
const MAX_HALF_ANGLE = Math.PI / 3;
/** A rim point belongs to the stretch when its rice is at least this share of the highest there. */
const STRETCH_SHARE = 0.5;
/** The smallest falling particle drawn, in lattice spacings (a grain of rice on the thesis's lattices). */
const MIN_GRAIN_SHARE = 0.4;
/** Rice below this height does not count at the rim, m. */
const MIN_RICE_M = 0.0005;

export interface PanRim {
  /** Outer radius of the pan's rim, pan-local m (largest outline vertex). */
  radius: number;
  /** Wall height (the lip), pan-local m. */
  lip: number;
  spacing: number;
  /** Lattice points within 1.5 spacings of the rim, and their angles. */
  points: Int32Array;
  angles: Float32Array;
}

export function panRim(outlineXZ: Float32Array, wallHeightM: number, spacing: number, latticeXZ: Float32Array): PanRim {
  let radius = 0;
  for (let i = 0; i + 1 < outlineXZ.length; i += 2) radius = Math.max(radius, Math.hypot(outlineXZ[i]!, outlineXZ[i + 1]!));
  const pts: number[] = [];
  for (let i = 0; 2 * i + 1 < latticeXZ.length; i++) {
    if (Math.hypot(latticeXZ[2 * i]!, latticeXZ[2 * i + 1]!) >= radius - 1.5 * spacing) pts.push(i);
  }
  const points = Int32Array.from(pts);
  const angles = Float32Array.from(pts, (i) => Math.atan2(latticeXZ[2 * i + 1]!, latticeXZ[2 * i]!));
  return { radius, lip: wallHeightM, spacing, points, angles };
}

const wrap = (t: number) => Math.atan2(Math.sin(t), Math.cos(t));

/**
 * The stretch of rim the spill uses: angles (relative to `phi`, the exit direction) of the rim
 * points on that side whose rice is at least STRETCH_SHARE of the highest there. [0, 0] when
 * no rim point has rice.
 */
export function spillStretch(rim: PanRim, heights: ArrayLike<number>, phi: number): [number, number] {
  let top = 0;
  for (let k = 0; k < rim.points.length; k++) {
    const h = heights[rim.points[k]!]!;
    if (h > top && Math.abs(wrap(rim.angles[k]! - phi)) <= MAX_HALF_ANGLE) top = h;
  }
  if (!(top > MIN_RICE_M)) return [0, 0];
  let lo = 0;
  let hi = 0;
  for (let k = 0; k < rim.points.length; k++) {
    const h = heights[rim.points[k]!]!;
    const d = wrap(rim.angles[k]! - phi);
    if (Math.abs(d) > MAX_HALF_ANGLE || !(h >= STRETCH_SHARE * top)) continue;
    lo = Math.min(lo, d);
    hi = Math.max(hi, d);
  }
  return [lo, hi];
}

/** Draws the free fall as a sheet: writes the drawn particles (x, y, z, diameter) into `out`. */
export class PourDrawing {
  private out = new Float32Array(0);
  private readonly inv = new THREE.Matrix4();
  /** The last frame's stretch, rad relative to the exit direction, and that direction (tests). */
  stretch: [number, number] = [0, 0];
  phi = 0;

  constructor(readonly rim: PanRim) {}

  /**
   * `data`: the model's free-fall particles in the frame `pan` is posed in (the view's root);
   * `pan`: the pan's pose there (its matrix is brought up to date); `heights`: the pan's rice
   * heights per lattice point. Returns the particles to draw (same count and order).
   */
  draw(data: Float32Array, count: number, pan: THREE.Object3D, heights: ArrayLike<number>): Float32Array {
    if (this.out.length < 4 * count) this.out = new Float32Array(Math.max(4 * count, 2 * this.out.length, 256));
    const out = this.out;
    out.set(data.subarray(0, 4 * count));
    if (count === 0) return out;
    pan.updateMatrix();
    const m = pan.matrix.elements;
    const v = this.inv.copy(pan.matrix).invert().elements;
    const { radius: R, lip, spacing: h } = this.rim;
    // The exit direction: the mean heading of the particles at or past the rim.
    let cx = 0;
    let cz = 0;
    let spilled = 0;
    for (let i = 0; i < count; i++) {
      const x = data[4 * i]!;
      const y = data[4 * i + 1]!;
      const z = data[4 * i + 2]!;
      const lx = v[0]! * x + v[4]! * y + v[8]! * z + v[12]!;
      const lz = v[2]! * x + v[6]! * y + v[10]! * z + v[14]!;
      const r = Math.hypot(lx, lz);
      if (r < R - 1.5 * h || r === 0) continue;
      cx += lx / r;
      cz += lz / r;
      spilled++;
    }
    if (spilled === 0) return out;
    const phi = Math.atan2(cz, cx);
    const [lo, hi] = spillStretch(this.rim, heights, phi);
    this.stretch = [lo, hi];
    this.phi = phi;
    for (let i = 0; i < count; i++) {
      const x = data[4 * i]!;
      const y = data[4 * i + 1]!;
      const z = data[4 * i + 2]!;
      const d = data[4 * i + 3]!;
      let lx = v[0]! * x + v[4]! * y + v[8]! * z + v[12]!;
      let ly = v[1]! * x + v[5]! * y + v[9]! * z + v[13]!;
      let lz = v[2]! * x + v[6]! * y + v[10]! * z + v[14]!;
      const r = Math.hypot(lx, lz);
      if (r < R - 1.5 * h) continue; // an ingredient poured in from above: drawn where it is
      // The model also lets go slivers of its carry (under a millimetre): each is drawn as at
      // least one grain's worth (MIN_GRAIN_SHARE of a particle), or the stream would be dust.
      const dd = Math.max(d, MIN_GRAIN_SHARE * h) * (0.65 + 0.7 * hash01(i, 5531));
      // Moved along the rim: from its exit point to its point of the stretch (a chord).
      const a0 = Math.atan2(lz, lx);
      const a1 = phi + lo + hash01(i, 7127) * (hi - lo);
      lx += R * (Math.cos(a1) - Math.cos(a0));
      lz += R * (Math.sin(a1) - Math.sin(a0));
      // Never above the lip (its top a little over it at most); level with it, just outside the wall.
      if (ly > lip - 0.25 * dd) ly = lip - 0.25 * dd;
      if (ly > lip - 1.5 * dd) {
        const rr = Math.hypot(lx, lz);
        const min = R + 0.5 * dd;
        if (rr < min && rr > 0) {
          lx *= min / rr;
          lz *= min / rr;
        }
      }
      out[4 * i] = m[0]! * lx + m[4]! * ly + m[8]! * lz + m[12]!;
      out[4 * i + 1] = m[1]! * lx + m[5]! * ly + m[9]! * lz + m[13]!;
      out[4 * i + 2] = m[2]! * lx + m[6]! * ly + m[10]! * lz + m[14]!;
      out[4 * i + 3] = dd;
    }
    return out;
  }
}
