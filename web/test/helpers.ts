import type { Pose, Quat } from 'chahan';
import { quatAngle, rotateVec, tiltOf } from '../src/math/pose';
import { PanControl } from '../src/input/pan-control';
import { PanDriver } from '../src/input/pan-driver';
import { KeyboardInput } from '../src/input/keyboard';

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

let keyClock = 0;
/** A key event at time `t` ms that is also "now" on the test keyboard's clock when handled. */
export function timedKey(code: string, t: number, shiftKey = false) {
  keyClock = Math.max(keyClock, t);
  return fakeKey(code, t, shiftKey);
}

/**
 * A keyboard whose clock is the latest time given to timedKey() or KeyFrames.poll(). Its tilt is
 * not eased unless `eased` (the timing tests count rate × held time); `eased` uses the model's
 * default friction angle.
 */
export function testKeyboard(eased = false): KeyboardInput {
  keyClock = 0;
  const k = new KeyboardInput(() => keyClock);
  if (!eased) k.slideOnsetRad = Infinity;
  return k;
}

/**
 * The app's frame order for a rate device: poll at the frame's start, then the frame's
 * simulation steps (1/120 s each) integrate the rates. `simPerReal` < 1 is a slow machine.
 */
export class KeyFrames {
  private last: number | null = null;
  simulated = 0;
  constructor(
    readonly k: KeyboardInput,
    readonly c: PanControl,
    readonly simPerReal = 1,
  ) {}
  poll(now: number): void {
    keyClock = Math.max(keyClock, now);
    this.k.poll(this.c, now);
    if (this.last !== null) {
      let s = ((now - this.last) / 1000) * this.simPerReal;
      this.simulated += s;
      while (s > 1e-12) {
        const h = Math.min(1 / 120, s);
        this.c.advance(h);
        s -= h;
      }
    }
    this.last = now;
  }
}
