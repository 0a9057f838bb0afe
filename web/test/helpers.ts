import type { Pose, Quat } from '../src/wasm/chahan';
import { quatAngle, rotateVec, tiltOf } from '../src/math/pose';
import { PanControl } from '../src/input/pan-control';
import { PanDriver } from '../src/input/pan-driver';

/** Runs the driver for `seconds` of simulation steps; returns the last pose. */
export function drive(control: PanControl, seconds: number, driver = new PanDriver(), dt = 1 / 120): Pose {
  let pose = driver.current();
  for (let t = 0; t < seconds - 1e-9; t += dt) pose = driver.update(control, dt);
  return pose;
}

/** World-space height change of the pan's +x rim direction (negative = +x side went down). */
export function plusXDrop(q: Quat): number {
  return rotateVec(q, [1, 0, 0])[1];
}

export function tilt(q: Quat) {
  return tiltOf(q);
}

export function angle(a: Quat, b: Quat): number {
  return quatAngle(a, b);
}

/** A key event at time `t` ms (the keyboard integrates held time from event timestamps). */
export function fakeKey(code: string, t: number, shiftKey = false) {
  return { code, shiftKey, target: null, repeat: false, timeStamp: t, preventDefault() {} };
}
