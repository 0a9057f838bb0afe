/**
 * Each device → PanControl → PanDriver → pose, checked against the world conventions: y up,
 * pan rests at (0, 0.15, 0); pouring toward the plate (+x) lowers the pan's +x side.
 */
import { describe, expect, it } from 'vitest';
import { LIMITS, PAN_REST_POSITION, PanControl } from '../src/input/pan-control';
import { PanDriver, POUR_SWING, pourSwing, slew } from '../src/input/pan-driver';
import { DEFAULT_SLIDE_ONSET_RAD, KEY_EASE_BAND_RAD, KEY_TILT_RATE, KEY_TILT_SLOW_RATE, keyTiltEase, slideOnsetRad } from '../src/input/keyboard';
import { PointerInput } from '../src/input/pointer';
import { GamepadInput, STICK_MAX_TILT_Z } from '../src/input/gamepad';
import { PhoneInput, phoneTilt, quatFromDeviceOrientation, shakeFromAcceleration } from '../src/input/phone';
import { gripToPanPose, HANDLE_OFFSET, pickGrip, XRInput } from '../src/input/xr';
import { poseMul, quatAngle, quatAxisAngle, quatFromTilt, rotateVec, tiltOf, vecLen, vecSub } from '../src/math/pose';
import type { Pose } from 'chahan';
import { drive, KeyFrames, plusXDrop, testKeyboard, timedKey } from './helpers';

describe('pose math', () => {
  it('tiltOf inverts quatFromTilt and ignores yaw', () => {
    for (const [a, c] of [[0.3, -0.7], [-0.5, 1.2], [0, 0], [0.1, 0]] as const) {
      const q = quatFromTilt(a, c);
      const t = tiltOf(q);
      expect(t.tiltX).toBeCloseTo(a, 9);
      expect(t.tiltZ).toBeCloseTo(c, 9);
      const yawed = poseMul({ p: [0, 0, 0], q }, { p: [0, 0, 0], q: quatAxisAngle([0, 1, 0], 0.8) }).q;
      expect(tiltOf(yawed).tiltX).toBeCloseTo(a, 9);
      expect(tiltOf(yawed).tiltZ).toBeCloseTo(c, 9);
    }
  });
  it('negative tiltZ is the recordings\' positive tilt: rotation about z by −tilt, +x side down', () => {
    const q = quatFromTilt(0, -0.4);
    expect(quatAngle(q, quatAxisAngle([0, 0, 1], -0.4))).toBeLessThan(1e-12);
    expect(plusXDrop(q)).toBeLessThan(-0.38);
  });
});

describe('PanDriver', () => {
  it('rests at the rest pose', () => {
    const p = drive(new PanControl(), 1);
    expect(p.p).toEqual(PAN_REST_POSITION);
    expect(quatAngle(p.q, [0, 0, 0, 1])).toBeLessThan(1e-12);
  });
  it('rate-limits a step change of the target tilt, then converges', () => {
    const c = new PanControl();
    c.setTilt(0, -1.5, 'keyboard');
    const d = new PanDriver();
    const dt = 1 / 120;
    let prev = d.current();
    let maxRate = 0;
    for (let i = 0; i < 240; i++) {
      const p = d.update(c, dt);
      maxRate = Math.max(maxRate, quatAngle(prev.q, p.q) / dt);
      prev = p;
    }
    expect(maxRate).toBeLessThanOrEqual(d.tuning.maxTiltRate * 1.0001);
    expect(tiltOf(prev.q).tiltZ).toBeCloseTo(-1.5, 2);
  });
  it('clamps targets to the limits', () => {
    const c = new PanControl();
    c.setTilt(9, -9, 'keyboard');
    c.setOffset([5, 5, -5], 'keyboard');
    expect(c.tiltX).toBe(LIMITS.maxTilt);
    expect(c.tiltZ).toBe(-LIMITS.maxTilt);
    expect(c.offset).toEqual([LIMITS.offsetMax[0], LIMITS.offsetMax[1], LIMITS.offsetMin[2]]);
  });
  it('shake moves the pan back and forth along x and stops smoothly', () => {
    const c = new PanControl();
    c.setShake(1, 'keyboard');
    const d = new PanDriver();
    let minX = 0;
    let maxX = 0;
    for (let i = 0; i < 240; i++) {
      const p = d.update(c, 1 / 120);
      minX = Math.min(minX, p.p[0]);
      maxX = Math.max(maxX, p.p[0]);
    }
    expect(maxX).toBeGreaterThan(0.015);
    expect(minX).toBeLessThan(-0.015);
    c.setShake(0, 'keyboard');
    const after = drive(c, 2, d);
    expect(Math.abs(after.p[0])).toBeLessThan(0.002);
  });
  it('follows an absolute target with a slew limit and hands back without a jump', () => {
    const c = new PanControl();
    const d = new PanDriver();
    const target: Pose = { p: [0.2, 0.4, 0.1], q: quatAxisAngle([0, 1, 0], 0.5) };
    c.setAbsolute(target, 'xr');
    const first = d.update(c, 1 / 120);
    expect(vecLen(vecSub(first.p, PAN_REST_POSITION))).toBeLessThanOrEqual((d.tuning.absMaxSpeed / 120) * 1.0001);
    const reached = drive(c, 1, d);
    expect(vecLen(vecSub(reached.p, target.p))).toBeLessThan(1e-9);
    c.setAbsolute(null, 'none');
    const next = d.update(c, 1 / 120);
    expect(vecLen(vecSub(next.p, reached.p))).toBeLessThan(0.03);
    expect(quatAngle(next.q, reached.q)).toBeLessThan(0.05);
  });
  it('a replay that ends tilted is held where it ended, until a device moves the pan', () => {
    const c = new PanControl();
    const d = new PanDriver();
    // tilt-to-spill's last pose: 60° towards the plate, at the rest position (no pour swing).
    const end: Pose = { p: [...PAN_REST_POSITION], q: quatFromTilt(0, -Math.PI / 3) };
    d.snapTo(end);
    d.holdHere(c);
    for (let k = 0; k < 240; k++) {
      const pose = d.update(c, 1 / 120);
      expect(vecLen(vecSub(pose.p, end.p))).toBeLessThan(1e-12);
      expect(quatAngle(pose.q, end.q)).toBeLessThan(1e-9);
    }
    // And a device takes over from there, at its own rate.
    c.addTilt(0, 0.1, 'keyboard');
    const moved = d.update(c, 1 / 120);
    expect(quatAngle(moved.q, end.q)).toBeGreaterThan(0);
    expect(quatAngle(moved.q, end.q)).toBeLessThanOrEqual(d.tuning.maxTiltRate / 120 + 1e-12);
    expect(c.lastDevice).toBe('keyboard');
  });
  it('a tracked sample is reached over the steps of its frame, not in one jerk', () => {
    const c = new PanControl();
    const d = new PanDriver();
    c.setAbsolute({ p: [...PAN_REST_POSITION], q: [0, 0, 0, 1] }, 'xr');
    drive(c, 0.1, d);
    // A slow frame: the hand turned the pan 0.18 rad since the last one; six steps follow.
    c.setAbsolute({ p: [...PAN_REST_POSITION], q: quatAxisAngle([0, 0, 1], -0.18) }, 'xr');
    d.beginFrame(6);
    const angles: number[] = [];
    for (let k = 0; k < 6; k++) angles.push(quatAngle(d.update(c, 1 / 120).q, [0, 0, 0, 1]));
    for (let k = 0; k < 6; k++) expect(angles[k]).toBeCloseTo((0.18 * (k + 1)) / 6, 3); // nlerp: within 0.1 mrad
  });
  it('easeIn slows the first moves toward a tracked target', () => {
    const c = new PanControl();
    const d = new PanDriver();
    d.easeIn(1);
    c.setAbsolute({ p: [0.5, 0.6, 0.3], q: [0, 0, 0, 1] }, 'xr');
    const first = d.update(c, 1 / 120);
    expect(vecLen(vecSub(first.p, PAN_REST_POSITION))).toBeLessThanOrEqual((0.01 * d.tuning.absMaxSpeed) / 120 + 1e-12);
    const later = drive(c, 2, d);
    expect(vecLen(vecSub(later.p, [0.5, 0.6, 0.3]))).toBeLessThan(1e-9);
  });
  it('swings the pan over the plate (+x) and up as it tilts towards it, and back when level', () => {
    const c = new PanControl();
    const d = new PanDriver();
    c.setTilt(0, -1.2, 'pointer');
    const poured = drive(c, 2, d);
    expect(poured.p[0]).toBeCloseTo(PAN_REST_POSITION[0] + POUR_SWING.x, 3);
    expect(poured.p[1]).toBeCloseTo(PAN_REST_POSITION[1] + POUR_SWING.y, 3);
    // Tilting away from the plate does not swing; small tilts barely move it.
    expect(pourSwing(0.8)).toEqual([0, 0]);
    expect(pourSwing(-0.1)).toEqual([0, 0]);
    c.level();
    const back = drive(c, 2, d);
    expect(vecLen(vecSub(back.p, PAN_REST_POSITION))).toBeLessThan(1e-6);
  });
  it('slew() moves at most the given distance and angle', () => {
    const s = slew({ p: [0, 0, 0], q: [0, 0, 0, 1] }, { p: [1, 0, 0], q: quatAxisAngle([1, 0, 0], 1) }, 0.1, 0.2);
    expect(vecLen(s.p)).toBeCloseTo(0.1, 12);
    expect(quatAngle(s.q, [0, 0, 0, 1])).toBeLessThanOrEqual(0.2 + 1e-3);
  });
});

describe('PanControl rates (simulated time)', () => {
  it('integrates each device\'s rate per simulation step; an idle device does not cancel another; level clears them', () => {
    const c = new PanControl();
    c.setRates('keyboard', 0, -1.1);
    c.setRates('gamepad', 0, 0, [0.3, 0, 0]);
    c.setRates('gamepad', 0, 0); // the pad goes idle: only its own rate ends
    for (let i = 0; i < 120; i++) c.advance(1 / 120);
    expect(c.tiltZ).toBeCloseTo(-1.1, 9);
    expect(c.offset[0]).toBe(0);
    expect(c.lastDevice).toBe('keyboard');
    c.setRates('keyboard', Number.NaN, 1); // ignored
    c.level();
    for (let i = 0; i < 120; i++) c.advance(1 / 120);
    expect(c.tiltZ).toBe(0);
  });
});

describe('keyboard', () => {
  it('ArrowRight / D tilt toward the plate (+x side down) at the key rate', () => {
    for (const code of ['ArrowRight', 'KeyD']) {
      const c = new PanControl();
      const k = testKeyboard();
      const f = new KeyFrames(k, c);
      f.poll(0);
      k.onKeyDown(timedKey(code, 0));
      f.poll(200);
      k.onKeyUp(timedKey(code, 500));
      f.poll(600);
      expect(c.tiltZ).toBeCloseTo(-KEY_TILT_RATE * 0.5, 12);
      f.poll(1000);
      expect(c.tiltZ).toBeCloseTo(-KEY_TILT_RATE * 0.5, 12); // the tilt is held after release
      const pose = drive(c, 2);
      expect(plusXDrop(pose.q)).toBeLessThan(-0.4);
      expect(c.lastDevice).toBe('keyboard');
    }
  });
  it('counts a tap shorter than a frame, and is independent of the frame rate', () => {
    const tilts = [16, 100, 333].map((frame) => {
      const c = new PanControl();
      const k = testKeyboard();
      const f = new KeyFrames(k, c);
      f.poll(0);
      k.onKeyDown(timedKey('ArrowLeft', 5));
      k.onKeyUp(timedKey('ArrowLeft', 45)); // 40 ms tap
      k.onKeyDown(timedKey('ArrowLeft', 1000));
      k.onKeyUp(timedKey('ArrowLeft', 1700));
      for (let t = frame; t < 2500; t += frame) f.poll(t);
      return c.tiltZ;
    });
    for (const t of tilts) expect(t).toBeCloseTo(KEY_TILT_RATE * 0.74, 9);
  });
  it('ArrowUp / W lower the far (−z) side', () => {
    const c = new PanControl();
    const k = testKeyboard();
      const f = new KeyFrames(k, c);
    f.poll(0);
    k.onKeyDown(timedKey('KeyW', 0));
    f.poll(250);
    f.poll(500);
    const pose = drive(c, 2);
    expect(rotateVec(pose.q, [0, 0, -1])[1]).toBeLessThan(-0.3);
  });
  it('IJKL move, Q/E lift/lower, Space shakes, R levels', () => {
    const c = new PanControl();
    const k = testKeyboard();
      const f = new KeyFrames(k, c);
    f.poll(0);
    k.onKeyDown(timedKey('KeyL', 0));
    k.onKeyDown(timedKey('KeyI', 0));
    k.onKeyDown(timedKey('KeyQ', 0));
    k.onKeyDown(timedKey('Space', 0));
    f.poll(200);
    f.poll(400);
    expect(c.tiltZ).toBe(0);
    expect(c.offset[0]).toBeCloseTo(0.1, 9);
    expect(c.offset[1]).toBeCloseTo(0.1, 9);
    expect(c.offset[2]).toBeCloseTo(-0.1, 9);
    expect(c.shake).toBe(1);
    for (const code of ['KeyL', 'KeyI', 'KeyQ', 'Space']) k.onKeyUp(timedKey(code, 400));
    f.poll(500);
    f.poll(600);
    expect(c.shake).toBe(0);
    k.onKeyDown(timedKey('KeyE', 600));
    k.onKeyUp(timedKey('KeyE', 800));
    f.poll(900);
    expect(c.offset[1]).toBeCloseTo(0.05, 9);
    k.onKeyDown(timedKey('KeyR', 900));
    f.poll(950);
    expect(c.offset).toEqual([0, 0, 0]);
    expect(c.tiltX).toBe(0);
  });
  it('tilts at the key rate per simulated second: a slow machine tilts slower, not in a swing', () => {
    // 10 s of real time held, on a machine simulating a tenth of real time: 1 s simulated.
    for (const frame of [16, 250, 1000]) {
      const c = new PanControl();
      const k = testKeyboard();
      const f = new KeyFrames(k, c, 0.1);
      f.poll(0);
      k.onKeyDown(timedKey('KeyD', 0));
      for (let t = frame; t <= 10_000; t += frame) f.poll(t);
      k.onKeyUp(timedKey('KeyD', 10_000));
      f.poll(10_000 + frame);
      f.poll(10_000 + 2 * frame);
      expect(c.tiltZ).toBeCloseTo(-KEY_TILT_RATE * 1, 9);
    }
  });
  it('a key-up handled after a long frame does not count the frame as held (stuck key)', () => {
    // Software WebGL: frames of 0.7 s. The key goes up at 0.5 s but its event is only handled
    // after the frame polled at 1.4 s: the press lasted 0.3 s, not 1.2.
    const c = new PanControl();
    const k = testKeyboard();
    const f = new KeyFrames(k, c);
    f.poll(0);
    k.onKeyDown(timedKey('ArrowLeft', 200));
    f.poll(700);
    f.poll(1400); // the key is still down as far as the page knows
    k.onKeyUp({ ...timedKey('ArrowLeft', 1450), timeStamp: 500 });
    f.poll(2100);
    f.poll(2800);
    expect(c.tiltZ).toBeCloseTo(KEY_TILT_RATE * 0.3, 9);
  });
  it('a key-down handled after the poll that followed it still counts from its timestamp', () => {
    const c = new PanControl();
    const k = testKeyboard();
    const f = new KeyFrames(k, c);
    f.poll(0);
    f.poll(1000);
    k.onKeyDown({ ...timedKey('ArrowLeft', 1200), timeStamp: 900 });
    k.onKeyUp(timedKey('ArrowLeft', 1300));
    f.poll(2000);
    f.poll(3000);
    expect(c.tiltZ).toBeCloseTo(KEY_TILT_RATE * 0.4, 9);
  });
  it('uses the time of handling when an event carries a timestamp from another clock', () => {
    const c = new PanControl();
    const k = testKeyboard();
    const f = new KeyFrames(k, c);
    f.poll(0);
    k.onKeyDown({ ...timedKey('ArrowLeft', 100), timeStamp: 1e9 });
    k.onKeyUp({ ...timedKey('ArrowLeft', 300), timeStamp: -5e8 });
    f.poll(1000);
    f.poll(2000);
    expect(c.tiltZ).toBeCloseTo(KEY_TILT_RATE * 0.2, 9);
  });
  it('eases the tilt near the slide onset: fast below it, slow past it, Shift fast throughout, back to level fast', () => {
    const hold = (shift: boolean, seconds: number) => {
      const c = new PanControl();
      const k = testKeyboard(true);
      const f = new KeyFrames(k, c);
      f.poll(0);
      k.onKeyDown(timedKey('ArrowRight', 0, shift));
      for (let t = 50; t < seconds * 1000; t += 50) f.poll(t);
      f.poll(seconds * 1000);
      return { c, k, f };
    };
    // Below the band: the fast rate.
    const below = (DEFAULT_SLIDE_ONSET_RAD - KEY_EASE_BAND_RAD) / KEY_TILT_RATE;
    expect(-hold(false, below * 0.9).c.tiltZ).toBeCloseTo(KEY_TILT_RATE * below * 0.9, 6);
    // 3 s held: past the onset at the slow rate, so much less than 3.3 rad; Shift: the limit.
    const eased = hold(false, 3);
    const tilt = -eased.c.tiltZ;
    expect(tilt).toBeGreaterThan(DEFAULT_SLIDE_ONSET_RAD + 2 * KEY_TILT_SLOW_RATE);
    expect(tilt).toBeLessThan(DEFAULT_SLIDE_ONSET_RAD + 3 * KEY_TILT_SLOW_RATE);
    expect(-hold(true, 3).c.tiltZ).toBe(LIMITS.maxTilt);
    // Past the onset one more simulated second adds the slow rate's worth.
    const { c, k, f } = eased;
    f.poll(4000);
    expect(-c.tiltZ - tilt).toBeCloseTo(KEY_TILT_SLOW_RATE, 6);
    // Back toward level is not eased: ← for 0.5 s takes back KEY_TILT_RATE × 0.5.
    k.onKeyUp(timedKey('ArrowRight', 4000));
    f.poll(4050);
    const before = c.tiltZ;
    k.onKeyDown(timedKey('ArrowLeft', 4050));
    f.poll(4300);
    f.poll(4550);
    k.onKeyUp(timedKey('ArrowLeft', 4550));
    f.poll(4600);
    f.poll(4650);
    expect(c.tiltZ - before).toBeCloseTo(KEY_TILT_RATE * 0.5, 6);
  });
  it("the ease's onset is the friction angle atan μs; its factor falls smoothly from 1 to slow/fast", () => {
    expect(slideOnsetRad(0.36)).toBeCloseTo(DEFAULT_SLIDE_ONSET_RAD, 12);
    expect(slideOnsetRad(1)).toBeCloseTo(Math.PI / 4, 12);
    expect(slideOnsetRad(Number.NaN)).toBe(DEFAULT_SLIDE_ONSET_RAD);
    const e = keyTiltEase(0.5);
    expect(e(0)).toBe(1);
    expect(e(0.5 - KEY_EASE_BAND_RAD)).toBe(1);
    expect(e(0.5)).toBeCloseTo(KEY_TILT_SLOW_RATE / KEY_TILT_RATE, 12);
    expect(e(1.5)).toBeCloseTo(KEY_TILT_SLOW_RATE / KEY_TILT_RATE, 12);
    let prev = 1;
    for (let t = 0; t <= 1; t += 0.01) {
      expect(e(t)).toBeLessThanOrEqual(prev + 1e-12);
      prev = e(t);
    }
  });
  it('Backspace refills (once per press, auto-repeat ignored) and levels; Shift+arrows tilt, they do not move', () => {
    const c = new PanControl();
    const k = testKeyboard();
    let refills = 0;
    k.onRefill = () => {
      refills++;
      c.level();
    };
    const f = new KeyFrames(k, c);
    f.poll(0);
    k.onKeyDown(timedKey('ArrowRight', 0, true));
    f.poll(200);
    k.onKeyUp(timedKey('ArrowRight', 200, true));
    f.poll(250);
    expect(c.tiltZ).toBeCloseTo(-KEY_TILT_RATE * 0.2, 9);
    expect(c.offset).toEqual([0, 0, 0]);
    k.onKeyDown(timedKey('Backspace', 300));
    k.onKeyDown({ ...timedKey('Backspace', 350), repeat: true });
    f.poll(400);
    expect(refills).toBe(1);
    expect(c.tiltZ).toBe(0);
    expect(c.lastDevice).toBe('keyboard');
  });
  it('ignores keys typed into text fields', () => {
    const c = new PanControl();
    const k = testKeyboard();
      const f = new KeyFrames(k, c);
    f.poll(0);
    k.onKeyDown({ ...timedKey('KeyD', 0), target: { tagName: 'INPUT' } as unknown as EventTarget });
    f.poll(1000);
    expect(c.tiltZ).toBe(0);
  });
});

describe('pointer', () => {
  const ev = (id: number, x: number, y: number, type = 'mouse', button = 0) => ({ pointerId: id, pointerType: type, button, clientX: x, clientY: y, timeStamp: 1000 * id });
  it('dragging right pours to the right (+x down), dragging up lowers the far side', () => {
    const c = new PanControl();
    const p = new PointerInput(c);
    expect(p.onDown(ev(1, 100, 100), 600)).toBe(true);
    p.onMove(ev(1, 300, 20), 600);
    expect(c.tiltZ).toBeLessThan(-0.5);
    expect(c.tiltX).toBeLessThan(-0.2);
    p.onUp(ev(1, 300, 20));
    const held = c.tiltZ;
    p.onMove(ev(1, 400, 50), 600); // not dragging any more
    expect(c.tiltZ).toBe(held);
    expect(plusXDrop(drive(c, 2).q)).toBeLessThan(-0.4);
    expect(c.lastDevice).toBe('pointer');
  });
  it('a 336 px drag tips the pan enough to pour (45–65°), not to its 115° limit', () => {
    const c = new PanControl();
    const p = new PointerInput(c);
    p.onDown(ev(1, 300, 300), 600);
    p.onMove(ev(1, 636, 300), 600);
    const deg = (-c.tiltZ * 180) / Math.PI;
    expect(deg).toBeGreaterThan(45);
    expect(deg).toBeLessThan(65);
  });
  it('ignores non-primary buttons and cancels the tilt on a second touch', () => {
    const c = new PanControl();
    const p = new PointerInput(c);
    expect(p.onDown(ev(1, 0, 0, 'mouse', 2), 600)).toBe(false);
    expect(p.onDown(ev(5, 0, 0, 'touch'), 600)).toBe(true);
    expect(p.onDown(ev(6, 50, 0, 'touch'), 600)).toBe(false);
    p.onMove(ev(5, 300, 0, 'touch'), 600);
    expect(c.tiltZ).toBe(0);
  });
});

describe('gamepad', () => {
  const pad = (axes: number[], buttons: number[] = []) => ({
    connected: true,
    mapping: 'standard' as GamepadMappingType,
    axes,
    buttons: Array.from({ length: 17 }, (_, i) => ({ pressed: (buttons[i] ?? 0) > 0.5, touched: false, value: buttons[i] ?? 0 })),
  });
  it('left stick right tilts toward the plate; releasing it levels the pan', () => {
    const c = new PanControl();
    const g = new GamepadInput();
    g.poll([pad([1, 0, 0, 0])], c, 1 / 60);
    expect(c.tiltZ).toBeCloseTo(-STICK_MAX_TILT_Z, 9);
    expect(plusXDrop(drive(c, 2).q)).toBeLessThan(-0.9);
    g.poll([pad([0.05, 0, 0, 0])], c, 1 / 60); // inside the deadzone
    expect(c.tiltZ).toBe(0);
  });
  it('an idle pad does not overwrite other devices', () => {
    const c = new PanControl();
    c.setTilt(0.2, -0.3, 'keyboard');
    new GamepadInput().poll([pad([0, 0, 0, 0])], c, 1 / 60);
    expect(c.tiltZ).toBe(-0.3);
    expect(c.lastDevice).toBe('keyboard');
  });
  it('right stick moves, bumpers lift/lower, right trigger shakes, A levels; NaN axes are ignored', () => {
    const c = new PanControl();
    const g = new GamepadInput();
    for (let i = 0; i < 30; i++) {
      g.poll([pad([Number.NaN, 0, 1, -1], [0, 0, 0, 0, 0, 1, 0, 0.8])], c, 1 / 60);
      c.advance(1 / 60); // the frame's simulation steps integrate the stick rate
    }
    expect(c.offset[0]).toBeGreaterThan(0.1);
    expect(c.offset[2]).toBeLessThan(-0.1);
    expect(c.offset[1]).toBeGreaterThan(0.1);
    expect(c.shake).toBeCloseTo(0.8, 9);
    expect(c.tiltZ).toBe(0);
    g.poll([pad([0, 0, 0, 0], [1])], c, 1 / 60);
    expect(c.offset).toEqual([0, 0, 0]);
  });
});

describe('phone (device orientation)', () => {
  it('W3C orientation quaternion: beta tips the top of the phone up about device x', () => {
    const q = quatFromDeviceOrientation(0, 90, 0);
    // Device y (top) → Earth up (z) when beta = 90°.
    const top = rotateVec(q, [0, 1, 0]);
    expect(top[2]).toBeCloseTo(1, 9);
  });
  it('rolling right (gamma > 0, right edge down) pours toward the plate; tipping the top down lowers the far side', () => {
    const cal = quatFromDeviceOrientation(30, 0, 0);
    const roll = phoneTilt(cal, quatFromDeviceOrientation(30, 0, 40));
    expect(roll.tiltZ).toBeCloseTo(-(40 * Math.PI) / 180, 6);
    expect(roll.tiltX).toBeCloseTo(0, 6);
    const pitch = phoneTilt(cal, quatFromDeviceOrientation(30, -25, 0));
    expect(pitch.tiltX).toBeCloseTo(-(25 * Math.PI) / 180, 6);
  });
  it('is independent of the compass heading at calibration', () => {
    const a = phoneTilt(quatFromDeviceOrientation(0, 0, 0), quatFromDeviceOrientation(0, 10, 30));
    const b = phoneTilt(quatFromDeviceOrientation(200, 0, 0), quatFromDeviceOrientation(200, 10, 30));
    expect(a.tiltX).toBeCloseTo(b.tiltX, 9);
    expect(a.tiltZ).toBeCloseTo(b.tiltZ, 9);
  });
  it('events → PanControl, with the first sample as level, and spikes / nulls held', () => {
    const c = new PanControl();
    const ph = new PhoneInput(c);
    ph.onOrientation({ alpha: 10, beta: 0, gamma: 0 });
    expect(c.tiltZ).toBeCloseTo(0, 9);
    ph.onOrientation({ alpha: 10, beta: 0, gamma: 30 });
    const good = c.tiltZ;
    expect(good).toBeCloseTo(-Math.PI / 6, 6);
    ph.onOrientation({ alpha: 10, beta: 0, gamma: Number.NaN });
    expect(c.tiltZ).toBe(good);
    ph.onOrientation({ alpha: 190, beta: 170, gamma: 30 }); // a 180° flip in one sample: a glitch
    expect(c.tiltZ).toBeCloseTo(good, 9);
    ph.onOrientation({ alpha: null, beta: null, gamma: null });
    expect(c.tiltZ).toBeCloseTo(good, 9);
    expect(c.lastDevice).toBe('phone');
  });
  it('motion: a flick shakes, quietness does not, NaN is ignored', () => {
    expect(shakeFromAcceleration(1)).toBe(0);
    expect(shakeFromAcceleration(30)).toBe(1);
    const c = new PanControl();
    const ph = new PhoneInput(c);
    ph.onMotion({ acceleration: { x: 20, y: 0, z: 0 } });
    expect(c.shake).toBeGreaterThan(0.9);
    ph.onMotion({ acceleration: { x: Number.NaN, y: 0, z: 0 } });
    expect(c.shake).toBeGreaterThan(0.8);
    for (let i = 0; i < 80; i++) ph.onMotion({ acceleration: { x: 0.1, y: 0, z: 0 } });
    expect(c.shake).toBe(0);
  });
});

describe('XR grip pose', () => {
  const root: Pose = { p: [0, 0.9, -0.4], q: [0, 0, 0, 1] };
  it('pan pose = simRoot⁻¹ × grip × handle offset', () => {
    const grip: Pose = { p: [0.1, 1.1, -0.2], q: [0, 0, 0, 1] };
    const pan = gripToPanPose(grip, root);
    // Grip forward (−z) 0.29 m, 4 cm down; into the sim frame (counter top at y = 0).
    expect(pan.p[0]).toBeCloseTo(0.1, 12);
    expect(pan.p[1]).toBeCloseTo(0.2 - 0.04, 12);
    expect(pan.p[2]).toBeCloseTo(0.2 - 0.29, 12);
    // The handle (pan −x) points back at the hand (+z).
    const handleDir = rotateVec(pan.q, [-1, 0, 0]);
    expect(handleDir[2]).toBeCloseTo(1, 12);
    expect(HANDLE_OFFSET.p[2]).toBeLessThan(0);
  });
  it('rotating the controller to pour to the right tilts the pan +x side down', () => {
    // Controller held pointing right (+x): yaw −90°; then roll about its forward axis.
    const yaw = quatAxisAngle([0, 1, 0], -Math.PI / 2);
    const level = gripToPanPose({ p: [0, 1.1, -0.3], q: yaw }, root);
    expect(plusXDrop(level.q)).toBeCloseTo(0, 9);
    // Tip the controller's nose down (rotation about its own x axis).
    const tipped = gripToPanPose({ p: [0, 1.1, -0.3], q: poseMul({ p: [0, 0, 0], q: yaw }, { p: [0, 0, 0], q: quatAxisAngle([1, 0, 0], -0.6) }).q }, root);
    expect(plusXDrop(tipped.q)).toBeLessThan(-0.5);
  });
  it('XRInput.feed → PanControl.absolute → driver; lost tracking and jumps are held', () => {
    const c = new PanControl();
    const x = new XRInput();
    const grip: Pose = { p: [0, 1.1, -0.2], q: [0, 0, 0, 1] };
    x.feed(grip, root, c);
    expect(c.absolute).not.toBeNull();
    expect(c.lastDevice).toBe('xr');
    const held = c.absolute!;
    x.feed(null, root, c);
    expect(c.absolute).toEqual(held);
    x.feed({ p: [Number.NaN, 1, 0], q: [0, 0, 0, 1] }, root, c);
    expect(c.absolute).toEqual(held);
    x.feed({ p: [2, 1.1, -0.2], q: [0, 0, 0, 1] }, root, c); // 2 m jump
    expect(c.absolute).toEqual(held);
    expect(x.rejected).toBe(2);
    const d = new PanDriver();
    const pose = drive(c, 1, d);
    expect(vecLen(vecSub(pose.p, held.p))).toBeLessThan(1e-9);
  });
  it('pickGrip prefers the chosen hand, else any tracked one', () => {
    const s = [
      { handedness: 'left' as const, pose: { p: [0, 0, 0], q: [0, 0, 0, 1] } as Pose, buttons: [] },
      { handedness: 'right' as const, pose: null, buttons: [] },
    ];
    expect(pickGrip(s, 'right')?.handedness).toBe('right');
    expect(pickGrip([s[0]!], 'right')?.handedness).toBe('left');
    expect(pickGrip([], 'right')).toBeNull();
  });
});
