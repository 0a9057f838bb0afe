/**
 * PanControl: the one piece of state every input device writes to.
 *
 * Devices (keyboard, pointer, gamepad, phone orientation, XR controller, recording replay) only
 * set targets here from their event handlers or per-frame polls. The frame function hands the
 * control to a PanDriver once per simulation step, which turns targets into a physically
 * plausible pose (rate-limited, smoothed) for the model. No device talks to the model.
 *
 * Angles are right-handed rotations about world axes, radians: tiltZ < 0 lowers the pan's +x
 * side (toward the plate, the shipped recordings' positive "tilt"); tiltX < 0 lowers the far
 * (−z) side.
 */
import type { Pose, Vec3 } from '../wasm/chahan';

/** Where the pan's floor centre rests, sim world m (counter top at y = 0). */
export const PAN_REST_POSITION: Vec3 = [0, 0.15, 0];

/** Hard limits: beyond them the user input is clamped, not rejected. */
export const LIMITS = {
  /** ~115°: past vertical, so that all rice can be poured out. */
  maxTilt: 2.0,
  offsetMin: [-0.3, -0.12, -0.25] as Vec3,
  offsetMax: [0.3, 0.35, 0.25] as Vec3,
};

/**
 * How a rate device's tilt rate changes with the tilt it has reached: the factor (0..1] by which
 * a rate that tilts the pan further from level is multiplied at tilt magnitude `tiltRad`
 * (hypot of tiltX and tiltZ). Rates back toward level are never eased.
 */
export type TiltEase = (tiltRad: number) => number;

export type DeviceName = 'keyboard' | 'pointer' | 'gamepad' | 'phone' | 'wiimote' | 'xr' | 'replay' | 'none';

export class PanControl {
  /** Target tilt about world x, rad. */
  tiltX = 0;
  /** Target tilt about world z, rad. */
  tiltZ = 0;
  /** Target offset of the floor centre from PAN_REST_POSITION, m. */
  offset: Vec3 = [0, 0, 0];
  /** Shake amount 0..1 (tossing: a fast back-and-forth flick). */
  shake = 0;
  /**
   * A full 6-DoF target pose (sim world), set by devices that track the hand itself (XR grip)
   * or by a replayed recording. While set it replaces tilt/offset/shake.
   */
  absolute: Pose | null = null;
  /** The device that wrote last, for the HUD. */
  lastDevice: DeviceName = 'none';
  /** Every device that moved the pan since takeMovers() (the study's input_device), in order. */
  private readonly movers = new Set<DeviceName>();

  /** The devices that moved the pan (tilt, offset, shake, pose, toss) since the last call. */
  takeMovers(): DeviceName[] {
    const list = [...this.movers];
    this.movers.clear();
    return list;
  }

  private moved(device: DeviceName): void {
    this.lastDevice = device;
    if (device !== 'none' && device !== 'replay') this.movers.add(device);
  }
  /**
   * Rates set by rate devices (held keys, a deflected stick), one entry per device so that an
   * idle device's zero cannot cancel another's. They are integrated by advance(h) once per
   * simulation step, i.e. in simulated time: on a machine that simulates a tenth of real time,
   * a held key tilts a tenth as far per real second, exactly as far per simulated second, and
   * the rice sees the same motion as on a fast machine instead of a catch-up swing.
   */
  private readonly rates = new Map<DeviceName, { tilt: [number, number]; move: Vec3; ease: TiltEase | null }>();

  /**
   * Tilt rates about world x and z (rad/s) and move rate (m/s) of `device`, until changed.
   * With `ease`, the tilt rate is eased per step by the tilt reached (the keyboard's slow pour).
   */
  setRates(device: DeviceName, tiltRateX: number, tiltRateZ: number, move: Vec3 = [0, 0, 0], ease: TiltEase | null = null): void {
    if (![tiltRateX, tiltRateZ, ...move].every(Number.isFinite)) return;
    if (tiltRateX === 0 && tiltRateZ === 0 && move.every((m) => m === 0)) {
      this.rates.delete(device);
      return;
    }
    this.rates.set(device, { tilt: [tiltRateX, tiltRateZ], move: [...move], ease });
  }

  /** Integrates the devices' rates over one simulation step of h seconds. */
  advance(h: number): void {
    if (!(h > 0)) return;
    for (const [device, r] of this.rates) {
      if (r.tilt[0] !== 0 || r.tilt[1] !== 0) {
        // Eased per step, from the tilt reached so far: a frame of many steps cannot overshoot.
        // Only a rate that tilts further from level (its component along the tilt > 0) is eased.
        const away = r.tilt[0] * this.tiltX + r.tilt[1] * this.tiltZ > 0;
        const f = r.ease && away ? r.ease(Math.hypot(this.tiltX, this.tiltZ)) : 1;
        this.addTilt(r.tilt[0] * f * h, r.tilt[1] * f * h, device);
      }
      if (r.move.some((m) => m !== 0)) this.addOffset([r.move[0] * h, r.move[1] * h, r.move[2] * h], device);
    }
  }

  /** Chef's tosses asked for and not yet started by the driver (T key, gamepad Y, a flick). */
  tossRequests = 0;

  /** Asks for one chef's toss (Ko & Hu 2020 kinematics, see pan-driver.ts). */
  requestToss(device: DeviceName): void {
    this.tossRequests = Math.min(this.tossRequests + 1, 3);
    this.moved(device);
  }

  setTilt(tiltX: number, tiltZ: number, device: DeviceName): void {
    if (!Number.isFinite(tiltX) || !Number.isFinite(tiltZ)) return;
    this.tiltX = clamp(tiltX, -LIMITS.maxTilt, LIMITS.maxTilt);
    this.tiltZ = clamp(tiltZ, -LIMITS.maxTilt, LIMITS.maxTilt);
    this.moved(device);
  }

  addTilt(dX: number, dZ: number, device: DeviceName): void {
    this.setTilt(this.tiltX + dX, this.tiltZ + dZ, device);
  }

  setOffset(o: Vec3, device: DeviceName): void {
    if (!o.every(Number.isFinite)) return;
    this.offset = [
      clamp(o[0], LIMITS.offsetMin[0], LIMITS.offsetMax[0]),
      clamp(o[1], LIMITS.offsetMin[1], LIMITS.offsetMax[1]),
      clamp(o[2], LIMITS.offsetMin[2], LIMITS.offsetMax[2]),
    ];
    this.moved(device);
  }

  addOffset(d: Vec3, device: DeviceName): void {
    this.setOffset([this.offset[0] + d[0], this.offset[1] + d[1], this.offset[2] + d[2]], device);
  }

  setShake(amount: number, device: DeviceName): void {
    if (!Number.isFinite(amount)) return;
    this.shake = clamp(amount, 0, 1);
    if (amount > 0) this.moved(device);
  }

  setAbsolute(pose: Pose | null, device: DeviceName): void {
    this.absolute = pose;
    if (pose) this.moved(device);
  }

  /**
   * Sets the tilt and offset targets to a pose the pan already has (within the limits), without
   * changing which device wrote last: the pan is to stay where it is (PanDriver.holdHere).
   */
  holdTargets(tiltX: number, tiltZ: number, offset: Vec3): void {
    const device = this.lastDevice;
    const movers = this.takeMovers(); // holding still is no one's move
    this.setTilt(tiltX, tiltZ, device);
    this.setOffset(offset, device);
    this.movers.clear();
    for (const m of movers) this.movers.add(m);
  }

  /** Back to the pan resting level on the counter. */
  level(): void {
    this.rates.clear();
    this.tiltX = 0;
    this.tiltZ = 0;
    this.offset = [0, 0, 0];
    this.shake = 0;
  }
}

export function clamp(v: number, lo: number, hi: number): number {
  return v < lo ? lo : v > hi ? hi : v;
}
