/**
 * Wii Remote + MotionPlus: report bytes generated from known motions (an encoder written from
 * WiiBrew's tables, independent of the parser), parsed, fused, and fed to the pan control.
 */
import { describe, expect, it } from 'vitest';
import { PanControl } from '../src/input/pan-control';
import { attitudeFromGravity, commands, parseMotionPlus, parseReport, WiimoteFusion, WiimoteInput } from '../src/input/wiimote';
import { quatAxisAngle, rotateVec } from '../src/math/pose';
import type { Quat, Vec3 } from 'chahan';

const DEG = Math.PI / 180;

/** Encodes a mode-0x35 report body: accel in g (body), rates in °/s (pitch about X, roll about Y, yaw about Z). */
function encode35(accelG: Vec3, rateDeg: Vec3 | null, buttons: { a?: boolean; b?: boolean } = {}): number[] {
  const raw = accelG.map((g) => Math.max(0, Math.min(1023, Math.round(512 + g * 104))));
  const b0 = ((raw[0]! & 0x03) << 5) & 0x60;
  let b1 = (((raw[1]! >> 1) & 0x01) << 5) | (((raw[2]! >> 1) & 0x01) << 6);
  if (buttons.a) b1 |= 0x08;
  if (buttons.b) b1 |= 0x04;
  const ext = new Array(16).fill(0);
  if (rateDeg) {
    // Slow mode when the rate fits (|rate| < 595 °/s at 8192 counts), else fast mode.
    const chan = (deg: number) => {
      const slow = Math.abs(deg) < 590;
      const counts = Math.round(8192 + (deg / 595) * 8192 / (slow ? 1 : 2000 / 440));
      return { counts: Math.max(0, Math.min(16383, counts)), slow };
    };
    const pitch = chan(rateDeg[0]);
    const roll = chan(rateDeg[1]);
    const yaw = chan(rateDeg[2]);
    ext[0] = yaw.counts & 0xff;
    ext[1] = roll.counts & 0xff;
    ext[2] = pitch.counts & 0xff;
    ext[3] = ((yaw.counts >> 8) << 2) | (yaw.slow ? 2 : 0) | (pitch.slow ? 1 : 0);
    ext[4] = ((roll.counts >> 8) << 2) | (roll.slow ? 2 : 0);
    ext[5] = ((pitch.counts >> 8) << 2) | 0x02;
  }
  return [b0, b1, raw[0]! >> 2, raw[1]! >> 2, raw[2]! >> 2, ...ext];
}

/** Gravity's reaction (+1 g up) seen in the body frame of a remote whose attitude is q (body → world). */
function upInBody(q: Quat): Vec3 {
  return rotateVec([-q[0], -q[1], -q[2], q[3]], [0, 0, 1]);
}

describe('Wii Remote reports', () => {
  it('parses the accelerometer (10-bit, low bits in the button bytes) and buttons', () => {
    const s = parseReport(0x35, encode35([0.25, -0.5, 1], null, { a: true }))!;
    expect(s.accel[0]).toBeCloseTo(0.25, 2);
    expect(s.accel[1]).toBeCloseTo(-0.5, 2);
    expect(s.accel[2]).toBeCloseTo(1, 2);
    expect(s.buttons.a).toBe(true);
    expect(s.buttons.b).toBe(false);
    expect(s.gyro).toBeNull(); // no MotionPlus data in the extension bytes
  });
  it('parses MotionPlus rates in slow and fast mode to within one count', () => {
    for (const rates of [[100, -40, 12.5], [-1000, 1500, 0]] as Vec3[]) {
      const s = parseReport(0x35, encode35([0, 0, 1], rates))!;
      expect(s.gyro).not.toBeNull();
      for (let i = 0; i < 3; i++) {
        const slow = Math.abs(rates[i]!) < 590;
        const countDeg = (595 / 8192) * (slow ? 1 : 2000 / 440);
        expect(Math.abs(s.gyro!.rate[i]! / DEG - rates[i]!)).toBeLessThanOrEqual(countDeg);
      }
    }
    expect(parseMotionPlus([0, 0, 0, 0, 0, 0]).valid).toBe(false);
  });
  it('builds the set-up commands: MotionPlus initialise/activate writes and the reporting mode', () => {
    const [id, body] = commands.writeRegister(0xa600fe, [0x04]);
    expect(id).toBe(0x16);
    expect([...body.slice(0, 6)]).toEqual([0x04, 0xa6, 0x00, 0xfe, 1, 0x04]);
    expect(body.length).toBe(21);
    const [mid, mode] = commands.reportMode();
    expect(mid).toBe(0x12);
    expect([...mode]).toEqual([0x04, 0x35]);
  });
});

describe('Wii Remote fusion', () => {
  it('integrates a known roll: 90 °/s about +Y for 0.5 s is 45° (gravity consistent)', () => {
    const f = new WiimoteFusion();
    const dt = 0.01;
    f.update(null, [0, 0, 1], dt); // starts from gravity: flat
    for (let t = 0; t < 0.5 - 1e-9; t += dt) {
      const truth = quatAxisAngle([0, 1, 0], 90 * DEG * (t + dt));
      f.update([0, 90 * DEG, 0], upInBody(truth), dt);
    }
    const up = rotateVec(f.q, [1, 0, 0]); // the remote's right side, in the world
    // Within 1°: one accelerometer count is 1/104 g, i.e. ≈ 0.55° of the gravity direction.
    expect(Math.abs(Math.asin(-up[2]) / DEG - 45)).toBeLessThan(1);
  });
  it('gravity removes gyro drift: a 5 °/s bias while lying still for 30 s stays within 3°', () => {
    const f = new WiimoteFusion();
    const g = new WiimoteFusion(0); // no correction: the bias integrates to 150°
    for (const x of [f, g]) x.update(null, [0, 0, 1], 0.01);
    for (let i = 0; i < 3000; i++) {
      f.update([5 * DEG, 0, 0], [0, 0, 1], 0.01);
      g.update([5 * DEG, 0, 0], [0, 0, 1], 0.01);
    }
    const tilt = (q: Quat) => Math.acos(Math.min(1, rotateVec(q, [0, 0, 1])[2])) / DEG;
    expect(tilt(f.q)).toBeLessThan(3);
    expect(tilt(g.q)).toBeGreaterThan(90);
  });
  it('does not trust the accelerometer while the remote is shaken (|a| far from 1 g)', () => {
    const f = new WiimoteFusion();
    f.update(null, [0, 0, 1], 0.01);
    for (let i = 0; i < 50; i++) f.update([0, 0, 0], [2.5, 0, 0.5], 0.01); // a toss: 2.5 g sideways
    expect(Math.acos(rotateVec(f.q, [0, 0, 1])[2]) / DEG).toBeLessThan(0.5);
  });
  it('attitudeFromGravity takes the measured up to world +z', () => {
    for (const u of [[0, 0, 1], [0.6, 0, 0.8], [0, -1, 0], [0.3, 0.4, -0.866]] as Vec3[]) {
      const z = rotateVec(attitudeFromGravity(u), u);
      expect(z[2]).toBeCloseTo(Math.hypot(...u), 6);
    }
  });
});

describe('Wii Remote → pan control', () => {
  it('held like the phone: rolling right pours to the right (tiltZ < 0), tipping the tip down lowers the far side; B shakes; A levels', () => {
    const c = new PanControl();
    const w = new WiimoteInput(c);
    let t = 0;
    const feed = (q: Quat, rate: Vec3, buttons = {}) => {
      t += 10;
      w.onReport(0x35, encode35(upInBody(q), rate, buttons), t);
    };
    feed([0, 0, 0, 1], [0, 0, 0]);
    // Roll right (right side down) = rotation about +Y (forward) by +40°, at 80 °/s.
    for (let i = 1; i <= 50; i++) feed(quatAxisAngle([0, 1, 0], 40 * DEG * (i / 50)), [0, 80, 0]);
    expect(c.lastDevice).toBe('wiimote');
    expect(Math.abs(c.tiltZ / DEG + 40)).toBeLessThan(1); // one accelerometer count ≈ 0.55°
    expect(Math.abs(c.tiltX)).toBeLessThan(2 * DEG);
    feed(quatAxisAngle([0, 1, 0], 40 * DEG), [0, 0, 0], { b: true });
    expect(c.shake).toBe(1);
    feed(quatAxisAngle([0, 1, 0], 40 * DEG), [0, 0, 0], { a: true }); // A: this attitude is level
    expect(Math.abs(c.tiltZ)).toBeLessThan(1e-6);
    // Tip the remote's tip down (about +X by −30°) from the new level: the far side goes down.
    const w2 = new WiimoteInput(new PanControl());
    const c2 = (w2 as unknown as { control: PanControl }).control;
    t = 0;
    const feed2 = (q: Quat, rate: Vec3) => {
      t += 10;
      w2.onReport(0x35, encode35(upInBody(q), rate), t);
    };
    feed2([0, 0, 0, 1], [0, 0, 0]);
    for (let i = 1; i <= 50; i++) feed2(quatAxisAngle([1, 0, 0], -30 * DEG * (i / 50)), [-60, 0, 0]);
    expect(Math.abs(c2.tiltX / DEG + 30)).toBeLessThan(1);
  });
});
