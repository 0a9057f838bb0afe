/**
 * Keyboard: key events only record when each key went down and up; poll() (called by the frame
 * function once per frame) turns the time each key was held since the last poll into PanControl
 * changes. Holding a tilt key keeps tilting; the tilt stays when the key is released (so a pour
 * can be held), R levels the pan (the rice stays), Backspace refills the pan and levels it, Y / O / P
 * pour egg, scallion or ham into the pan (handed to the App from poll(), like a refill).
 *
 * Eased tilt (controls a beginner can hold): a held tilt key turns the pan at KEY_TILT_RATE
 * until the tilt nears the angle where the rice starts to slide on the floor (the friction
 * angle atan μs of the model's own parameters, `slideOnsetRad`, set by the App from the model),
 * then at KEY_TILT_SLOW_RATE. So a beginner who holds → until rice leaves the pan and lets go a
 * reaction time later has tilted a few degrees too far, not half a radian, and serves onto the
 * plate (e2e/16-beginner-pour: 100 % of what leaves; at the fast rate half lands on the
 * counter). Shift with a tilt key tilts at the fast rate throughout. Tilting back toward level
 * is never eased.
 *
 * Held time comes from the events' timestamps, not from counting frames: a tap shorter than a
 * frame still counts, and the result does not depend on the frame rate. What a poll hands on is
 * a rate (the share of the last frame each key was down × the key's rate), which PanControl
 * integrates per simulation step (easing per step by the tilt reached): the pan moves
 * KEY_TILT_RATE per simulated second, so a machine that simulates slower than real time tilts
 * slower rather than catching up in a swing.
 *
 * A stuck-key bug came from delivery, not from the key: on a page whose frames take a second
 * (software WebGL), the key-up event is stamped when the browser receives it but handled only
 * after the frame in progress; the polls in between counted the key as still down. The key-up
 * now takes back what was counted after its own timestamp, and a key-down handled late adds what
 * it missed, so a press counts exactly up − down.
 */
import type { PanControl, TiltEase } from './pan-control';

export const KEY_TILT_RATE = 1.1; // rad/s while a tilt key is held (with Shift: throughout)
/** rad/s past the slide onset (≈ 20°/s): the rice leaves a 0.8 L serving at about 60–65°. */
export const KEY_TILT_SLOW_RATE = 0.35;
export const KEY_MOVE_RATE = 0.25; // m/s while a move key is held
/**
 * The angle where rice starts to slide on the pan's floor with the model's default floor
 * friction μs = 0.36 (crates/chahan/src/base/params.rs): atan 0.36 ≈ 19.8°. Used until the App
 * hands the keyboard the running model's own μs (KeyboardInput.slideOnsetRad).
 */
export const DEFAULT_SLIDE_ONSET_RAD = Math.atan(0.36);
/** The tilt rate eases from fast to slow over this much tilt below the onset, rad (≈ 8.6°). */
export const KEY_EASE_BAND_RAD = 0.15;

/** The slide onset (friction angle) for a floor friction μs, rad. */
export function slideOnsetRad(muStatic: number): number {
  return Number.isFinite(muStatic) && muStatic >= 0 ? Math.atan(muStatic) : DEFAULT_SLIDE_ONSET_RAD;
}

/**
 * The keyboard's tilt ease for a slide onset: 1 (KEY_TILT_RATE) up to KEY_EASE_BAND_RAD below
 * the onset, then smoothly down to KEY_TILT_SLOW_RATE / KEY_TILT_RATE at and past it.
 */
export function keyTiltEase(onsetRad: number): TiltEase {
  const slow = KEY_TILT_SLOW_RATE / KEY_TILT_RATE;
  const from = onsetRad - KEY_EASE_BAND_RAD;
  return (tilt) => {
    const u = Math.min(1, Math.max(0, (tilt - from) / KEY_EASE_BAND_RAD));
    return 1 + (slow - 1) * u * u * (3 - 2 * u);
  };
}

/** On-screen help; also the single source for what the keys do. */
export const KEY_HELP: [string, string][] = [
  ['←/→ or A/D', 'tilt left/right (→ pours onto the plate); slows where the rice starts to slide'],
  ['↑/↓ or W/S', 'tilt away/toward you'],
  ['Shift + tilt key', 'tilt fast (no slowing)'],
  ['J/L, I/K', 'move the pan'],
  ['Q / E', 'lift / lower the pan'],
  ['Space (hold)', 'shake (toss)'],
  ['T', "one chef's toss (Ko & Hu 2020)"],
  ['Y / O / P', 'pour 40 mL of egg / scallion (onion) / ham into the pan'],
  ['R', 'level the pan (keeps the rice)'],
  ['Backspace', 'refill: fresh rice, pan levelled'],
  ['Mouse/touch drag', 'tilt; right-drag/two fingers orbit the view'],
];

/** The ingredients the pour keys drop into the pan (the model's preset names). */
export type PourName = 'egg' | 'scallion' | 'ham';
const POUR_KEYS: Record<string, PourName> = { KeyY: 'egg', KeyO: 'scallion', KeyP: 'ham' };

type KeyEventLike = Pick<KeyboardEvent, 'code' | 'shiftKey' | 'target' | 'preventDefault' | 'repeat' | 'timeStamp'>;

/**
 * An event timestamp further than this behind the clock, or ahead of it, is on another clock
 * (synthesised events, fake timers in tests): the time of handling is used instead, ms.
 */
const MAX_EVENT_AGE_MS = 2000;

export class KeyboardInput {
  /** Action → time (ms) it went down; present while held. */
  private readonly held = new Map<string, number>();
  /** Action → seconds held since the last poll by presses that already ended. */
  private readonly pending = new Map<string, number>();
  private lastPoll = -Infinity;
  private levelRequested = false;
  private refillRequested = false;
  private tossRequested = false;
  /** Shift is down: tilt keys tilt at the fast rate throughout. */
  private shift = false;
  /** The tilt where the rice starts to slide (the model's friction angle), rad: the ease's onset. */
  private onset = DEFAULT_SLIDE_ONSET_RAD;
  private ease: TiltEase = keyTiltEase(DEFAULT_SLIDE_ONSET_RAD);
  /** Backspace: fresh rice in a level pan (the App's resetRice). Called from poll(). */
  onRefill: (() => void) | null = null;
  /** Y / O / P pressed: pour that ingredient into the pan (the App's requestPour). Called from poll(). */
  onPour: ((name: PourName) => void) | null = null;
  private readonly pourRequests: PourName[] = [];
  private detach: (() => void) | null = null;

  /** `clock` is the poll's clock (performance.now() in the app), ms. */
  constructor(private readonly clock: () => number = () => performance.now()) {}

  get slideOnsetRad(): number {
    return this.onset;
  }
  /** Sets where the tilt slows (the running model's friction angle, slideOnsetRad(μs)); Infinity: never. */
  set slideOnsetRad(rad: number) {
    if (!(rad >= 0) || rad === this.onset) return;
    this.onset = rad;
    this.ease = keyTiltEase(rad);
  }

  /** The event's time on the poll clock, ms. */
  private stamp(e: Pick<KeyboardEvent, 'timeStamp'>): number {
    const now = this.clock();
    const t = e.timeStamp;
    return Number.isFinite(t) && t <= now && t >= now - MAX_EVENT_AGE_MS ? t : now;
  }

  /** Starts listening on `target` (window in the app). */
  attach(target: Pick<Window, 'addEventListener' | 'removeEventListener'>): void {
    const down = (e: Event) => this.onKeyDown(e as KeyboardEvent);
    const up = (e: Event) => this.onKeyUp(e as KeyboardEvent);
    const blur = () => {
      this.shift = false;
      this.releaseAll(this.clock());
    };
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
    this.detach = null;
  }

  onKeyDown(e: KeyEventLike): void {
    this.shift = e.shiftKey === true;
    if (isTextField(e.target)) return;
    const pour = POUR_KEYS[e.code];
    if (pour) {
      e.preventDefault();
      if (!e.repeat) this.pourRequests.push(pour); // one pour per press, not per auto-repeat
      return;
    }
    const code = this.normalise(e.code);
    if (code === null) return;
    e.preventDefault(); // arrows/space would scroll the page, Backspace might navigate
    if (code === 'level') this.levelRequested = true;
    else if (code === 'refill') {
      if (!e.repeat) this.refillRequested = true;
    } else if (code === 'toss') {
      if (!e.repeat) this.tossRequested = true;
    } else if (!this.held.has(code)) {
      // Auto-repeat keeps the first. Pressed before the last poll but handled after it: the
      // time between is owed.
      const t = this.stamp(e);
      this.held.set(code, t);
      if (t < this.lastPoll) this.pending.set(code, (this.pending.get(code) ?? 0) + (this.lastPoll - t) / 1000);
    }
  }

  onKeyUp(e: Pick<KeyboardEvent, 'code' | 'shiftKey' | 'timeStamp'>): void {
    this.shift = e.shiftKey === true;
    const code = this.normalise(e.code);
    if (code) this.release(code, this.stamp(e));
  }

  private release(code: string, t: number): void {
    const down = this.held.get(code);
    if (down === undefined) return;
    this.held.delete(code);
    // Negative when the key went up before the last poll (handled late): that poll counted
    // time the key was already up, which is taken back.
    const s = (t - Math.max(down, this.lastPoll)) / 1000;
    this.pending.set(code, (this.pending.get(code) ?? 0) + s);
  }

  private releaseAll(t: number): void {
    for (const code of [...this.held.keys()]) this.release(code, t);
  }

  get active(): boolean {
    return this.held.size > 0;
  }

  /**
   * Sets the control's keyboard rates from what was held since the last poll; `now` is the
   * frame's time in ms on the keyboard's clock. The rates hold until the next poll and are
   * integrated per simulation step (PanControl.advance).
   */
  poll(control: PanControl, now: number): void {
    if (this.refillRequested) {
      this.refillRequested = false;
      this.levelRequested = false; // a refill levels too
      this.onRefill?.();
      control.lastDevice = 'keyboard';
    }
    if (this.levelRequested) {
      this.levelRequested = false;
      control.level();
      control.lastDevice = 'keyboard';
    }
    if (this.tossRequested) {
      this.tossRequested = false;
      control.requestToss('keyboard');
    }
    for (const name of this.pourRequests.splice(0)) {
      this.onPour?.(name);
      control.lastDevice = 'keyboard';
    }
    const since = this.lastPoll;
    this.lastPoll = now;
    const frame = (now - since) / 1000;
    // Share of the frame (since, now] each action was down: 1 while held throughout.
    const duty = (k: string) => {
      const down = this.held.get(k);
      if (!(frame > 0) || !Number.isFinite(frame)) return down === undefined ? 0 : 1;
      const t = (this.pending.get(k) ?? 0) + (down === undefined ? 0 : Math.max(0, now - Math.max(down, since)) / 1000);
      return t / frame;
    };
    const anyPressed = this.held.size > 0 || this.pending.size > 0;
    if (!anyPressed) {
      control.setRates('keyboard', 0, 0);
      if (control.lastDevice === 'keyboard' && control.shake > 0) control.setShake(0, 'keyboard');
      return;
    }
    const rz = (duty('tilt-left') - duty('tilt-right')) * KEY_TILT_RATE;
    const rx = (duty('tilt-near') - duty('tilt-far')) * KEY_TILT_RATE;
    const mx = (duty('move-right') - duty('move-left')) * KEY_MOVE_RATE;
    const my = (duty('lift') - duty('lower')) * KEY_MOVE_RATE;
    const mz = (duty('move-near') - duty('move-far')) * KEY_MOVE_RATE;
    control.setRates('keyboard', rx, rz, [mx, my, mz], this.shift ? null : this.ease);
    if (rx !== 0 || rz !== 0 || mx !== 0 || my !== 0 || mz !== 0) control.lastDevice = 'keyboard';
    control.setShake(this.held.has('shake') || (this.pending.get('shake') ?? 0) > 0 ? 1 : 0, 'keyboard');
    this.pending.clear();
  }

  private normalise(code: string): string | null {
    switch (code) {
      case 'ArrowLeft':
      case 'KeyA':
        return 'tilt-left';
      case 'ArrowRight':
      case 'KeyD':
        return 'tilt-right';
      case 'ArrowUp':
      case 'KeyW':
        return 'tilt-far';
      case 'ArrowDown':
      case 'KeyS':
        return 'tilt-near';
      case 'KeyJ':
        return 'move-left';
      case 'KeyL':
        return 'move-right';
      case 'KeyI':
        return 'move-far';
      case 'KeyK':
        return 'move-near';
      case 'KeyQ':
        return 'lift';
      case 'KeyE':
        return 'lower';
      case 'Space':
        return 'shake';
      case 'KeyR':
        return 'level';
      case 'Backspace':
        return 'refill';
      case 'KeyT':
        return 'toss';
      default:
        return null;
    }
  }
}

/** Whether a key event's target is a text field (its keys are typing, not controls). */
export function isTextField(t: EventTarget | null): boolean {
  const el = t as { tagName?: string; isContentEditable?: boolean } | null;
  if (!el || typeof el.tagName !== 'string') return false;
  return el.tagName === 'INPUT' || el.tagName === 'TEXTAREA' || el.tagName === 'SELECT' || el.isContentEditable === true;
}
