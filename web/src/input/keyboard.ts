/**
 * Keyboard: key events only update the set of held keys; poll() (called by the frame function
 * once per frame) turns held keys into PanControl changes. Holding a tilt key keeps tilting at
 * a fixed rate; the tilt stays when the key is released (so a pour can be held), R levels.
 */
import type { PanControl } from './pan-control';

export const KEY_TILT_RATE = 1.1; // rad/s while a tilt key is held
export const KEY_MOVE_RATE = 0.25; // m/s while a move key is held

/** On-screen help; also the single source for what the keys do. */
export const KEY_HELP: [string, string][] = [
  ['←/→ or A/D', 'tilt left/right (→ pours onto the plate)'],
  ['↑/↓ or W/S', 'tilt away/toward you'],
  ['J/L, I/K or Shift+arrows', 'move the pan'],
  ['Q / E', 'lift / lower the pan'],
  ['Space (hold)', 'shake (toss)'],
  ['R', 'level the pan'],
  ['Mouse/touch drag', 'tilt; right-drag/two fingers orbit the view'],
];

export class KeyboardInput {
  private readonly held = new Set<string>();
  private levelRequested = false;
  private detach: (() => void) | null = null;

  /** Starts listening on `target` (window in the app). */
  attach(target: Pick<Window, 'addEventListener' | 'removeEventListener'>): void {
    const down = (e: Event) => this.onKeyDown(e as KeyboardEvent);
    const up = (e: Event) => this.onKeyUp(e as KeyboardEvent);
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
    this.detach = null;
  }

  onKeyDown(e: Pick<KeyboardEvent, 'code' | 'shiftKey' | 'target' | 'preventDefault' | 'repeat'>): void {
    if (isTextField(e.target)) return;
    const code = this.normalise(e.code, e.shiftKey);
    if (code === null) return;
    e.preventDefault(); // arrows/space would scroll the page
    if (code === 'level') this.levelRequested = true;
    else this.held.add(code);
  }

  onKeyUp(e: Pick<KeyboardEvent, 'code' | 'shiftKey'>): void {
    // Release both meanings: Shift may have changed between down and up.
    const plain = this.normalise(e.code, false);
    const shifted = this.normalise(e.code, true);
    if (plain) this.held.delete(plain);
    if (shifted) this.held.delete(shifted);
  }

  get active(): boolean {
    return this.held.size > 0;
  }

  /** Applies held keys for a frame of dt seconds. */
  poll(control: PanControl, dt: number): void {
    if (this.levelRequested) {
      this.levelRequested = false;
      control.level();
      control.lastDevice = 'keyboard';
    }
    if (this.held.size === 0) {
      if (control.lastDevice === 'keyboard' && control.shake > 0) control.setShake(0, 'keyboard');
      return;
    }
    const h = (k: string) => (this.held.has(k) ? 1 : 0);
    const dTz = (h('tilt-left') - h('tilt-right')) * KEY_TILT_RATE * dt;
    const dTx = (h('tilt-near') - h('tilt-far')) * KEY_TILT_RATE * dt;
    if (dTz !== 0 || dTx !== 0) control.addTilt(dTx, dTz, 'keyboard');
    const mx = (h('move-right') - h('move-left')) * KEY_MOVE_RATE * dt;
    const my = (h('lift') - h('lower')) * KEY_MOVE_RATE * dt;
    const mz = (h('move-near') - h('move-far')) * KEY_MOVE_RATE * dt;
    if (mx !== 0 || my !== 0 || mz !== 0) control.addOffset([mx, my, mz], 'keyboard');
    control.setShake(h('shake'), 'keyboard');
  }

  private normalise(code: string, shift: boolean): string | null {
    if (shift) {
      switch (code) {
        case 'ArrowLeft':
          return 'move-left';
        case 'ArrowRight':
          return 'move-right';
        case 'ArrowUp':
          return 'move-far';
        case 'ArrowDown':
          return 'move-near';
      }
    }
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
      default:
        return null;
    }
  }
}

function isTextField(t: EventTarget | null): boolean {
  const el = t as { tagName?: string; isContentEditable?: boolean } | null;
  if (!el || typeof el.tagName !== 'string') return false;
  return el.tagName === 'INPUT' || el.tagName === 'TEXTAREA' || el.tagName === 'SELECT' || el.isContentEditable === true;
}
