/**
 * Tuple-based vector/quaternion helpers for the input pipeline.
 *
 * Input code is plain data in and out (no three.js objects) so that it runs and is tested in
 * Node exactly as in the page, and so that what is fed to the model is easy to log and record.
 * Quaternions are [x, y, z, w], rotating local vectors into the world, as in chahan.h.
 */
import type { Pose, Quat, Vec3 } from 'chahan';

export const IDENTITY_Q: Quat = [0, 0, 0, 1];

export function quatAxisAngle(axis: Vec3, angle: number): Quat {
  const s = Math.sin(angle / 2);
  const l = Math.hypot(axis[0], axis[1], axis[2]) || 1;
  return [(axis[0] / l) * s, (axis[1] / l) * s, (axis[2] / l) * s, Math.cos(angle / 2)];
}

/** a ∘ b: first rotate by b, then by a. */
export function quatMul(a: Quat, b: Quat): Quat {
  const [ax, ay, az, aw] = a;
  const [bx, by, bz, bw] = b;
  return [
    aw * bx + ax * bw + ay * bz - az * by,
    aw * by - ax * bz + ay * bw + az * bx,
    aw * bz + ax * by - ay * bx + az * bw,
    aw * bw - ax * bx - ay * by - az * bz,
  ];
}

export function quatConj(q: Quat): Quat {
  return [-q[0], -q[1], -q[2], q[3]];
}

/** Unit quaternion; a zero one becomes identity, a NaN one stays NaN (so filters can reject it). */
export function quatNormalize(q: Quat): Quat {
  // sqrt of the sum of squares (not Math.hypot): the same bits as the model's Quat::normalized.
  const l = Math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!Number.isFinite(l)) return [Number.NaN, Number.NaN, Number.NaN, Number.NaN];
  if (!(l > 1e-12)) return [...IDENTITY_Q];
  return [q[0] / l, q[1] / l, q[2] / l, q[3] / l];
}

export function rotateVec(q: Quat, v: Vec3): Vec3 {
  const [x, y, z, w] = q;
  const tx = 2 * (y * v[2] - z * v[1]);
  const ty = 2 * (z * v[0] - x * v[2]);
  const tz = 2 * (x * v[1] - y * v[0]);
  return [v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz), v[2] + w * tz + (x * ty - y * tx)];
}

/** Angle of the rotation taking a to b, radians in [0, π]. */
export function quatAngle(a: Quat, b: Quat): number {
  const d = Math.abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
  return 2 * Math.acos(Math.min(1, d / (Math.hypot(...a) * Math.hypot(...b) || 1)));
}

/** Normalised linear interpolation along the shorter arc (bit-identical to the model's Quat::nlerp). */
export function quatNlerp(a: Quat, b: Quat, t: number): Quat {
  const dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const s = dot < 0 ? -1 : 1;
  return quatNormalize([
    a[0] + (s * b[0] - a[0]) * t,
    a[1] + (s * b[1] - a[1]) * t,
    a[2] + (s * b[2] - a[2]) * t,
    a[3] + (s * b[3] - a[3]) * t,
  ]);
}

export function vecAdd(a: Vec3, b: Vec3): Vec3 {
  return [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
}

export function vecSub(a: Vec3, b: Vec3): Vec3 {
  return [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
}

export function vecLen(a: Vec3): number {
  return Math.hypot(a[0], a[1], a[2]);
}

export function vecLerp(a: Vec3, b: Vec3, t: number): Vec3 {
  return [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t];
}

/** a ∘ b for rigid transforms: first b, then a. */
export function poseMul(a: Pose, b: Pose): Pose {
  return { p: vecAdd(a.p, rotateVec(a.q, b.p)), q: quatNormalize(quatMul(a.q, b.q)) };
}

export function poseInverse(a: Pose): Pose {
  const qi = quatConj(a.q);
  const p = rotateVec(qi, a.p);
  return { p: [-p[0], -p[1], -p[2]], q: qi };
}

export function isFinitePose(p: Pose): boolean {
  return p.p.every(Number.isFinite) && p.q.every(Number.isFinite);
}

export function clonePose(p: Pose): Pose {
  return { p: [p.p[0], p.p[1], p.p[2]], q: [p.q[0], p.q[1], p.q[2], p.q[3]] };
}

/**
 * Tilt angles of an orientation, ignoring its yaw (the twist about world y): the rotations
 * about world x and z, applied x first, whose result tilts the pan's floor normal the same way.
 */
export function tiltOf(q: Quat): { tiltX: number; tiltZ: number } {
  // The floor normal n = q·ŷ determines the tilt; yaw does not move it.
  const n = rotateVec(q, [0, 1, 0]);
  // Rz(c)·Rx(a)·ŷ = (−sin c·cos a, cos c·cos a, sin a)
  const tiltX = Math.asin(Math.max(-1, Math.min(1, n[2])));
  const tiltZ = Math.atan2(-n[0], n[1]);
  return { tiltX, tiltZ };
}

/** Orientation for tilt angles: rotate about world x by tiltX, then about world z by tiltZ. */
export function quatFromTilt(tiltX: number, tiltZ: number): Quat {
  return quatMul(quatAxisAngle([0, 0, 1], tiltZ), quatAxisAngle([1, 0, 0], tiltX));
}
