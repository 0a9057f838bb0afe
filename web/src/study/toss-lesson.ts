/**
 * The toss lesson (issue 9): the learner tosses ten times; each toss is measured from the model's
 * own volumes and airborne grains — toss frequency, fraction of the serving in the air, flight
 * height, rice lost — and reported beside the chef's figures, with a CSV download.
 *
 * Pure logic (TossLesson, fed once per simulation step) plus a small DOM panel. The chef's
 * figures are `chahan toss` with Ko & Hu's (2020) period of 0.3 s (PLAUSIBILITY.md).
 */
import type { Volumes } from '../wasm/chahan';
import { download, h } from '../ui/dom';
import { panels, releaseFocus } from '../ui/panels';
import { csvCell } from './session';

export const LESSON_TOSSES = 10;
/** A toss starts once this fraction of the serving is in the air, and ends below the lower one. */
export const TOSS_START_FRACTION = 0.02;
export const TOSS_END_FRACTION = 0.005;

/**
 * The chef's toss (recordings/chef-toss.jsonl: Ko & Hu's 0.3 s period; PLAUSIBILITY.md) measured
 * by this lesson's own definitions — most of the serving in the air at once, highest grain above
 * the floor centre — so the learner is compared like with like (test/toss-lesson.test.ts replays
 * the recording through the lesson). `chahan toss` counts differently (rice that landed after
 * flying ≥ 5 mm, its mean apex above take-off: 45 %, 1.9 cm).
 */
export const CHEF = { frequencyHz: 1 / 0.3, fractionTossed: 0.86, flightHeightM: 0.104, fractionLost: 0 };

export interface TossRecord {
  index: number;
  startS: number;
  /** Most of the serving in the air at once during the toss. */
  fractionTossed: number;
  /** Highest airborne grain above the pan's floor centre, m. */
  flightHeightM: number;
  /** Serving fraction that reached the plate or counter during the toss. */
  fractionLost: number;
}

export interface LessonSummary {
  tosses: number;
  frequencyHz: number;
  fractionTossed: number;
  flightHeightM: number;
  fractionLost: number;
}

export class TossLesson {
  readonly tosses: TossRecord[] = [];
  private current: TossRecord | null = null;
  private landedAtStart = 0;

  get done(): boolean {
    return this.tosses.length >= LESSON_TOSSES;
  }

  /** One simulation step: time s, volumes, highest airborne grain above the pan floor (m, or null). */
  feed(timeS: number, v: Volumes, airTopM: number | null): void {
    if (this.done || !(v.initial > 0)) return;
    const air = v.air / v.initial;
    const landed = v.plate + v.counter;
    if (!this.current) {
      if (air > TOSS_START_FRACTION) {
        this.current = { index: this.tosses.length + 1, startS: timeS, fractionTossed: air, flightHeightM: 0, fractionLost: 0 };
        this.landedAtStart = landed;
      } else return;
    }
    const c = this.current;
    c.fractionTossed = Math.max(c.fractionTossed, air);
    if (airTopM !== null) c.flightHeightM = Math.max(c.flightHeightM, airTopM);
    c.fractionLost = (landed - this.landedAtStart) / v.initial;
    if (air < TOSS_END_FRACTION) {
      this.tosses.push(c);
      this.current = null;
    }
  }

  summary(): LessonSummary {
    const n = this.tosses.length;
    const mean = (f: (t: TossRecord) => number) => (n > 0 ? this.tosses.reduce((s, t) => s + f(t), 0) / n : 0);
    const span = n > 1 ? this.tosses[n - 1]!.startS - this.tosses[0]!.startS : 0;
    return {
      tosses: n,
      frequencyHz: span > 0 ? (n - 1) / span : 0,
      fractionTossed: mean((t) => t.fractionTossed),
      flightHeightM: mean((t) => t.flightHeightM),
      fractionLost: this.tosses.reduce((s, t) => s + t.fractionLost, 0),
    };
  }

  toCSV(): string {
    const s = this.summary();
    const rows: string[][] = [['toss', 'start_s', 'fraction_tossed', 'flight_height_m', 'fraction_lost']];
    for (const t of this.tosses) rows.push([String(t.index), t.startS.toFixed(3), t.fractionTossed.toFixed(4), t.flightHeightM.toFixed(4), t.fractionLost.toFixed(5)]);
    rows.push(['learner', `frequency_hz=${s.frequencyHz.toFixed(3)}`, s.fractionTossed.toFixed(4), s.flightHeightM.toFixed(4), s.fractionLost.toFixed(5)]);
    rows.push(['chef', `frequency_hz=${CHEF.frequencyHz.toFixed(3)}`, CHEF.fractionTossed.toFixed(4), CHEF.flightHeightM.toFixed(4), CHEF.fractionLost.toFixed(5)]);
    return '\ufeff' + rows.map((r) => r.map(csvCell).join(',')).join('\r\n') + '\r\n';
  }
}

/** Highest airborne grain above the pan's floor centre (world y), m, or null when none flies. */
export function airTop(grains: Float32Array, count: number, panFloorY: number): number | null {
  if (count === 0) return null;
  let top = -Infinity;
  for (let i = 0; i < count; i++) top = Math.max(top, grains[4 * i + 1]!);
  return top - panFloorY;
}

/** The lesson's panel: progress while tossing, then the learner beside the chef, and the CSV. */
export class TossLessonPanel {
  readonly root: HTMLElement;
  lesson: TossLesson | null = null;
  private shown = -1;

  constructor(parent: HTMLElement) {
    // Not modal: the pan is played while it is open. tabindex −1: focus can be put on the panel
    // itself (not on a button, which Space, the shake key, would press).
    this.root = h('div', { id: 'toss-lesson', 'data-testid': 'toss-lesson', hidden: true, role: 'dialog', 'aria-label': 'Toss lesson', tabindex: '-1' });
    parent.append(this.root);
    panels().add(this); // Escape closes it
  }

  get open(): boolean {
    return this.lesson !== null;
  }

  toggle(): void {
    if (this.lesson) {
      this.close();
      return;
    }
    this.lesson = new TossLesson();
    this.shown = -1;
    this.root.hidden = false;
    this.render();
    panels().opened(this);
    this.root.focus({ preventScroll: true });
  }

  close(): void {
    releaseFocus(this.root);
    this.lesson = null;
    this.root.hidden = true;
  }

  /** Once per frame: redraws when a toss was counted. */
  update(): void {
    if (this.lesson && this.lesson.tosses.length !== this.shown) this.render();
  }

  private render(): void {
    const l = this.lesson;
    if (!l) return;
    this.shown = l.tosses.length;
    // Last in Tab order (style.css puts it top right).
    const close = h('button', { type: 'button', class: 'close', 'data-testid': 'toss-lesson-close', title: 'Close the lesson', 'aria-label': 'Close the lesson', onclick: () => this.close() }, '×');
    if (!l.done) {
      this.root.replaceChildren(h('h2', {}, 'Toss lesson'), h('p', {}, `Toss the rice ${LESSON_TOSSES} times (T, gamepad Y, or flick the controller/phone up).`), h('p', { 'data-testid': 'toss-count' }, `Tosses: ${l.tosses.length} / ${LESSON_TOSSES}`), close);
      return;
    }
    const s = l.summary();
    const row = (name: string, you: string, chef: string) => h('tr', {}, h('td', {}, name), h('td', {}, you), h('td', {}, chef));
    const csv = h('button', { type: 'button', 'data-testid': 'toss-csv' }, 'Download CSV');
    csv.addEventListener('click', () => download('toss-lesson.csv', l.toCSV(), 'text/csv;charset=utf-8'));
    this.root.replaceChildren(
      h('h2', {}, 'Toss lesson: you and the chef'),
      h(
        'table',
        { 'data-testid': 'toss-summary' },
        row('', 'you', 'chef'),
        row('toss frequency', `${s.frequencyHz.toFixed(2)} Hz`, `${CHEF.frequencyHz.toFixed(2)} Hz`),
        row('fraction tossed', `${(100 * s.fractionTossed).toFixed(0)} %`, `${(100 * CHEF.fractionTossed).toFixed(0)} %`),
        row('flight height', `${(100 * s.flightHeightM).toFixed(1)} cm`, `${(100 * CHEF.flightHeightM).toFixed(1)} cm`),
        row('rice lost', `${(100 * s.fractionLost).toFixed(1)} %`, `${(100 * CHEF.fractionLost).toFixed(1)} %`),
      ),
      csv,
      close,
    );
  }
}
