/**
 * Where the held tool may be (issue 22, item 7: the tool never passes through the pan's wall or
 * the plate, and never drags rice through a wall). The tool is sampled at the points of its
 * outline (the spatula's blade corners and edges, the ladle's bowl rim and bottom) and along its
 * handle, in the tool frame of scene/tool-mesh.ts; a pose is allowed when no sample lies below
 * the top of the pan's wall outside its inner radius (inside the wall, or outside the pan below
 * its rim; the spatula's blade keeps PUSH_CLEARANCE_M from the wall), none lies inside the
 * plate's disc below its rim, and none under the counter.
 * Pure arithmetic on poses (sim world, m); the App gives it the bodies' poses once a frame and
 * ToolControl asks it before each move.
 */
import type { Pose, Quat, Vec3 } from '../wasm/chahan';

/** A container the tool must not pass through: its pose, inner radius and wall height (m). */
export interface Container {
  pose: Pose;
  radiusM: number;
  wallM: number;
}

export interface ToolWorld {
  pan: Container;
  plate: Container;
}

/** Kept between the tool and a wall, the plate or the counter, m. */
export const TOOL_CLEARANCE_M = 0.004;
/**
 * Kept between the spatula's blade and the pan's wall, m: rice the blade pushes
 * piles up in front of it, and a blade that reaches the wall drives that pile over the rim.
 */
export const PUSH_CLEARANCE_M = 0.03;
/** How many of each tool's samples keep PUSH_CLEARANCE_M: the spatula's blade (the ladle scoops, it does not push). */
const CARRYING = { 1: 9, 2: 0 } as const;

function rot(q: Quat, v: Vec3): Vec3 {
  const [x, y, z, w] = q;
  const [vx, vy, vz] = v;
  // t = 2 q × v; v' = v + w t + q × t
  const tx = 2 * (y * vz - z * vy);
  const ty = 2 * (z * vx - x * vz);
  const tz = 2 * (x * vy - y * vx);
  return [vx + w * tx + (y * tz - z * ty), vy + w * ty + (z * tx - x * tz), vz + w * tz + (x * ty - y * tx)];
}

const conj = (q: Quat): Quat => [-q[0], -q[1], -q[2], q[3]];

/** Sample points of each tool (tool frame, m): the carrying part's outline, then the handle. */
export const TOOL_SAMPLES: Record<1 | 2, Vec3[]> = (() => {
  const spatula: Vec3[] = [];
  const [hx, hz] = [0.045, 0.05];
  for (const x of [-hx, 0, hx]) for (const z of [-hz, 0, hz]) spatula.push([x, 0, z]);
  const rise = (25 * Math.PI) / 180;
  for (const s of [0.03, 0.06, 0.09, 0.13, 0.18, 0.24]) spatula.push([-hx - Math.cos(rise) * s, Math.sin(rise) * s, 0]);
  const ladle: Vec3[] = [[0, 0, 0]];
  const [a, d] = [0.045, 0.03];
  for (let k = 0; k < 8; k++) ladle.push([a * Math.cos((k * Math.PI) / 4), d, a * Math.sin((k * Math.PI) / 4)]);
  for (let k = 0; k < 4; k++) ladle.push([0.7 * a * Math.cos((k * Math.PI) / 2 + Math.PI / 4), 0.01, 0.7 * a * Math.sin((k * Math.PI) / 2 + Math.PI / 4)]);
  const lrise = (60 * Math.PI) / 180;
  for (const s of [0.03, 0.07, 0.12, 0.17, 0.22, 0.26]) ladle.push([-a - Math.cos(lrise) * s, d + Math.sin(lrise) * s, 0]);
  return { 1: spatula, 2: ladle };
})();

/** The tool's sample points in the sim world. */
export function toolPoints(kind: 1 | 2, pose: Pose): Vec3[] {
  return TOOL_SAMPLES[kind].map((s) => {
    const r = rot(pose.q, s);
    return [pose.p[0] + r[0], pose.p[1] + r[1], pose.p[2] + r[2]] as Vec3;
  });
}

/** `p` (sim world) in container `c`'s frame. */
function local(c: Container, p: Vec3): Vec3 {
  return rot(conj(c.pose.q), [p[0] - c.pose.p[0], p[1] - c.pose.p[1], p[2] - c.pose.p[2]]);
}

/** Why pose `pose` of tool `kind` is not allowed (the first sample that is not), or null. */
export function toolBlocked(kind: 0 | 1 | 2, pose: Pose, world: ToolWorld): string | null {
  if (kind === 0) return null;
  const m = TOOL_CLEARANCE_M;
  const points = toolPoints(kind, pose);
  for (let i = 0; i < points.length; i++) {
    const p = points[i]!;
    if (p[1] < m) return 'under the counter';
    const a = local(world.pan, p);
    const wall = i < CARRYING[kind] ? PUSH_CLEARANCE_M : m;
    // (Below the floor is the model's: it sets the tool on the floor, so a press reaches the bottom.)
    if (a[1] < world.pan.wallM + m && Math.hypot(a[0], a[2]) > world.pan.radiusM - wall) return 'through the pan’s wall';
    const b = local(world.plate, p);
    if (b[1] < world.plate.wallM + m && Math.hypot(b[0], b[2]) < world.plate.radiusM + m) return 'through the plate';
  }
  return null;
}

/** A body's outline radius (its outline's largest distance from the body's origin), m. */
export function outlineRadius(outlineXZ: ArrayLike<number>): number {
  let r = 0;
  for (let i = 0; i + 1 < outlineXZ.length; i += 2) r = Math.max(r, Math.hypot(outlineXZ[i]!, outlineXZ[i + 1]!));
  return r;
}
