/**
 * ToolControl: the second hand's tool (issue 10) as keyboard targets, like PanControl for the
 * pan. T cycles none → spatula → ladle; with a tool held, C/V move it along x (V towards the
 * plate), F/G along z, Z/X lower (dip) / lift it, B/N tilt it (the spatula from flat to upright
 * to tip-down, the ladle about its handle until turned over). Held keys move the targets at a
 * bounded speed, so the tool's pose is continuous (the model is never given a jump).
 * The frame hands the pose to the simulation (`Sim.setToolPose`) once per step.
 */
import type { Pose, Quat, Vec3 } from '../wasm/chahan';
import { isTextField } from './keyboard';
import { PAN_REST_POSITION } from './pan-control';
import { toolBlocked, type ToolWorld } from './tool-bounds';

export type ToolKindCode = 0 | 1 | 2;
export const TOOL_NAMES = ['none', 'spatula', 'ladle'] as const;

/** Target speeds of held keys: m/s and rad/s. */
export const TOOL_SPEED = { move: 0.12, dip: 0.1, tilt: 1.6 };
/** Limits of the tool's offset from the pan's rest position, m, and of its tilt, rad. */
export const TOOL_LIMITS = { min: [-0.2, -0.15, -0.2] as Vec3, max: [0.4, 0.3, 0.2] as Vec3, tilt: [-0.3, Math.PI] as const };

/** How far a tilt may move the tool out of a wall's way (inwards or up), m, and in what steps. */
export const TILT_GIVE_WAY_M = 0.08;
const TILT_GIVE_WAY_STEP_M = 0.004;

/**
 * The mouse tool mode: the tool follows the pointer over the rice at up to `move` m/s (fast
 * enough to keep up with a hand, bounded so a jump of the pointer is no jump of the tool), and
 * sinks to `dipY` while the button is held / rises to `hoverY` (offsets from the pan's rest
 * position, m) at `dip` m/s. dipY is below the pan's floor on purpose (the upright spatula's origin is its blade's centre, ~5 cm up): the model clamps the tool
 * at the floor, so a press always reaches the bottom of the rice.
 */
export const TOOL_MOUSE = { move: 0.35, dip: 0.25, dipY: -0.03, hoverY: 0.12 };

/** A tool taken up starts this far above the rice (its lowest point), m. */
export const START_GAP_M = 0.015;

export const TOOL_KEY_HELP: [string, string][] = [
  ['H', 'take up (hold) the spatula / the ladle / put it down'],
  ['C / V, F / G', 'move the tool (V towards the plate)'],
  ['Z / X', 'dip / lift the tool'],
  ['B / N', 'tilt the tool (spatula: flat → upright to push; ladle: turn over to serve)'],
  ['Mouse (tool held)', 'move over the rice: the tool follows; press to dip, drag to push, release or hold X to lift; B / N tilt'],
];

const KEYS: Record<string, [number, number]> = {
  KeyC: [0, -1],
  KeyV: [0, 1],
  KeyF: [2, -1],
  KeyG: [2, 1],
  KeyZ: [1, -1],
  KeyX: [1, 1],
  KeyB: [3, -1],
  KeyN: [3, 1],
};

export class ToolControl {
  kind: ToolKindCode = 0;
  /** Offset of the tool frame's origin from the pan's rest position (world), m. */
  offset: Vec3 = [0, 0.12, 0];
  /** Tilt, rad (see the module docs). */
  tilt = 0;
  /** A tracked pose (the second VR controller), sim world; while set it replaces the keys. */
  absolute: Pose | null = null;
  /** Mouse tool mode: where the pointer meets the pan's floor plane (offset x/z like `offset`), or null. */
  aim: [number, number] | null = null;
  /** Mouse tool mode: the button is down (dip and push). */
  pressed = false;
  private readonly held = new Set<string>();
  private detach: (() => void) | null = null;
  /** The pan and the plate as the frame last saw them: a move that would pass through either is refused (tool-bounds.ts). */
  world: ToolWorld | null = null;
  /** The rice's surface height under offset (x, z), as an offset y (the App raycasts the rice), or null. */
  surfaceAt: ((x: number, z: number) => number | null) | null = null;
  /** What last moved the tool (the HUD names it): keys, mouse, gamepad, VR. */
  input = 'keys';

  attach(target: Pick<Window, 'addEventListener' | 'removeEventListener'>): void {
    const down = (e: Event) => this.onKey(e as KeyboardEvent, true);
    const up = (e: Event) => this.onKey(e as KeyboardEvent, false);
    const blur = () => this.held.clear();
    target.addEventListener('keydown', down);
    target.addEventListener('keyup', up);
    target.addEventListener('blur', blur);
    this.detach = () => {
      target.removeEventListener('keydown', down);
      target.removeEventListener('keyup', up);
      target.removeEventListener('blur', blur);
    };
  }

  dispose(): void {
    this.detach?.();
  }

  onKey(e: Pick<KeyboardEvent, 'code' | 'repeat' | 'target'>, down: boolean): void {
    if (isTextField(e.target)) return;
    if (e.code === 'KeyH') {
      if (down && !e.repeat) this.cycle();
      return;
    }
    if (!(e.code in KEYS)) return;
    // A move key takes the tool back from the mouse until the pointer moves again.
    if (down && KEYS[e.code]![0] !== 1 && KEYS[e.code]![0] !== 3) this.aim = null;
    if (down) this.input = 'keys';
    if (down) this.held.add(e.code);
    else this.held.delete(e.code);
  }

  /**
   * none → spatula (upright, to push) → ladle (upright) → none. The tool starts just above the
   * rice (START_GAP_M over its surface where the App can say where that is, else 12 cm up), so
   * a short dip reaches it.
   */
  cycle(): void {
    this.kind = ((this.kind + 1) % 3) as ToolKindCode;
    const [x, z] = [0, 0];
    const surface = this.kind !== 0 ? this.surfaceAt?.(x, z) : null;
    // The spatula stands on its tip, 4.5 cm below its origin; the ladle's origin is its bowl's bottom.
    const y = surface !== null && surface !== undefined && Number.isFinite(surface) ? surface + START_GAP_M + (this.kind === 1 ? 0.045 : 0) : 0.12;
    this.offset = [x, Math.min(TOOL_LIMITS.max[1], y), z];
    this.tilt = this.kind === 1 ? Math.PI / 2 : 0;
    this.liftClear();
  }

  /** Whether the tool may be at `offset` with `tilt` (not through the pan's wall, the plate or the counter). */
  allowed(offset: Vec3, tilt = this.tilt): boolean {
    if (!this.world || this.kind === 0) return true;
    return toolBlocked(this.kind, this.poseAt(offset, tilt), this.world) === null;
  }

  /** Moves to `offset`/`tilt` axis by axis, each step kept only where allowed (the tool slides along a wall). */
  private moveTo(offset: Vec3, tilt: number): void {
    const o = [...this.offset] as Vec3;
    for (const i of [0, 2, 1]) {
      if (o[i] === offset[i]) continue;
      const t = [...o] as Vec3;
      t[i] = offset[i]!;
      if (this.allowed(t)) o[i] = t[i]!;
    }
    this.offset = o;
    if (tilt === this.tilt) return;
    const room = this.allowed(o, tilt) ? o : this.roomToTilt(o, tilt);
    if (room) {
      this.offset = room;
      this.tilt = tilt;
    }
  }

  /**
   * Where the tool may take tilt `tilt` near `o`: a blade laid flat next to the wall would pass
   * through it, so the tool gives way — towards the pan's centre or up, whichever frees it
   * first, by at most TILT_GIVE_WAY_M — rather than refusing the key (a tilt that never comes
   * reads as a broken key). Null where nothing nearby is free.
   */
  private roomToTilt(o: Vec3, tilt: number): Vec3 | null {
    const pan = this.world?.pan.pose.p;
    const cx = pan ? pan[0] - PAN_REST_POSITION[0] : 0;
    const cz = pan ? pan[2] - PAN_REST_POSITION[2] : 0;
    const r = Math.hypot(o[0] - cx, o[2] - cz);
    for (let s = TILT_GIVE_WAY_STEP_M; s <= TILT_GIVE_WAY_M + 1e-9; s += TILT_GIVE_WAY_STEP_M) {
      if (r > 1e-9) {
        const k = Math.max(0, 1 - s / r);
        const inwards: Vec3 = [cx + (o[0] - cx) * k, o[1], cz + (o[2] - cz) * k];
        if (this.allowed(inwards, tilt)) return inwards;
      }
      const up: Vec3 = [o[0], Math.min(TOOL_LIMITS.max[1], o[1] + s), o[2]];
      if (this.allowed(up, tilt)) return up;
    }
    return null;
  }

  /** A pan that moved into the tool lifts it clear (up to 12 cm, in 4 mm steps). */
  private liftClear(): void {
    if (this.allowed(this.offset)) return;
    const o = [...this.offset] as Vec3;
    for (let k = 0; k < 30 && !this.allowed(o); k++) o[1] = Math.min(TOOL_LIMITS.max[1], o[1] + 0.004);
    this.offset = o;
  }

  /** Integrates held keys over dt seconds (the frame calls this once per frame). */
  poll(dt: number): void {
    if (this.kind === 0 || !(dt > 0)) return;
    this.liftClear();
    if (this.aim) this.followAim(dt);
    for (const code of this.held) {
      const [axis, sign] = KEYS[code]!;
      if (axis === 1 && this.aim) continue; // the mouse's press sets the depth (X still lifts)
      if (axis < 3) {
        const speed = axis === 1 ? TOOL_SPEED.dip : TOOL_SPEED.move;
        const o = [...this.offset] as Vec3;
        o[axis] = Math.min(TOOL_LIMITS.max[axis]!, Math.max(TOOL_LIMITS.min[axis]!, o[axis]! + sign * speed * dt));
        this.moveTo(o, this.tilt);
      } else {
        this.moveTo(this.offset, Math.min(TOOL_LIMITS.tilt[1], Math.max(TOOL_LIMITS.tilt[0], this.tilt + sign * TOOL_SPEED.tilt * dt)));
      }
    }
  }

  /** Moves the tool by d (m) and tilts it by dTilt (rad) within the limits (gamepad sticks). */
  nudge(d: Vec3, dTilt: number): void {
    if (this.kind === 0) return;
    const o = this.offset.map((v, i) => Math.min(TOOL_LIMITS.max[i]!, Math.max(TOOL_LIMITS.min[i]!, v + d[i]!))) as Vec3;
    this.moveTo(o, Math.min(TOOL_LIMITS.tilt[1], Math.max(TOOL_LIMITS.tilt[0], this.tilt + dTilt)));
    if (d[0] !== 0 || d[1] !== 0 || d[2] !== 0 || dTilt !== 0) this.input = 'gamepad';
    if (d[0] !== 0 || d[2] !== 0) this.aim = null;
  }

  /** Slews the tool towards the pointer's aim and the press's depth, at bounded speed. */
  private followAim(dt: number): void {
    const [ax, az] = this.aim!;
    const o = [...this.offset] as Vec3;
    const dx = ax - o[0];
    const dz = az - o[2];
    const d = Math.hypot(dx, dz);
    const step = Math.min(1, (TOOL_MOUSE.move * dt) / Math.max(d, 1e-9));
    o[0] += dx * step;
    o[2] += dz * step;
    // X held lifts even while pressed (the brief's "a key to lift"); Z/X otherwise act as keys.
    const y = this.pressed && !this.held.has('KeyX') ? TOOL_MOUSE.dipY : TOOL_MOUSE.hoverY;
    const dy = y - o[1];
    o[1] += Math.sign(dy) * Math.min(Math.abs(dy), TOOL_MOUSE.dip * dt);
    for (let i = 0; i < 3; i++) o[i] = Math.min(TOOL_LIMITS.max[i]!, Math.max(TOOL_LIMITS.min[i]!, o[i]!));
    this.moveTo(o, this.tilt);
    this.input = 'mouse';
  }

  /** The tool's world pose (sim frame): spatula tilted about z (tip towards +x goes down), ladle about its handle (x). */
  pose(): Pose {
    if (this.absolute) return { p: [...this.absolute.p] as Vec3, q: [...this.absolute.q] as Quat };
    return this.poseAt(this.offset, this.tilt);
  }

  /** The pose the keys' targets `offset`, `tilt` give. */
  private poseAt(offset: Vec3, tilt: number): Pose {
    const p: Vec3 = [PAN_REST_POSITION[0] + offset[0], PAN_REST_POSITION[1] + offset[1], PAN_REST_POSITION[2] + offset[2]];
    const h = 0.5 * tilt;
    const q: Quat = this.kind === 2 ? [Math.sin(h), 0, 0, Math.cos(h)] : [0, 0, -Math.sin(h), Math.cos(h)];
    return { p, q };
  }
}
