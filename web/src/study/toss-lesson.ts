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

/** Rice lost over the rim (share of the serving, the lesson's sum) above which losing less comes first. */
export const LOST_ADVICE_FRACTION = 0.01;

export interface TossAdvice {
  /** Which figure it is about. */
  key: 'less-lost' | 'faster' | 'slower' | 'more-rice' | 'higher' | 'lower' | 'keep';
  text: string;
}

/**
 * One concrete piece of advice from the learner's own figures beside the chef's: rice lost over
 * the rim first (more than LOST_ADVICE_FRACTION of the serving), else the figure furthest from
 * the chef's (by ratio: frequency, fraction tossed, flight height), within ±20 % it says keep.
 */
export function tossAdvice(s: LessonSummary): TossAdvice {
  const pct = (x: number) => `${(100 * x).toFixed(0)} %`;
  if (s.fractionLost > LOST_ADVICE_FRACTION) {
    return { key: 'less-lost', text: `Less lost: ${(100 * s.fractionLost).toFixed(1)} % of the rice left the pan (the chef loses none). Toss smaller: a shorter flick keeps the rice over the pan.` };
  }
  const ratio = (you: number, chef: number) => (you > 0 && chef > 0 ? Math.log(you / chef) : -Infinity);
  const figures = [
    { r: ratio(s.frequencyHz, CHEF.frequencyHz), low: 'faster', high: 'slower', you: `${s.frequencyHz.toFixed(2)} Hz`, chef: `${CHEF.frequencyHz.toFixed(2)} Hz`,
      lowText: 'toss again as soon as the rice lands (T, Y or a flick, about 3 a second)', highText: 'let the rice land before the next toss' },
    { r: ratio(s.fractionTossed, CHEF.fractionTossed), low: 'more-rice', high: 'more-rice', you: pct(s.fractionTossed), chef: pct(CHEF.fractionTossed),
      lowText: 'a sharper flick lifts more of the serving at once', highText: '' },
    { r: ratio(s.flightHeightM, CHEF.flightHeightM), low: 'higher', high: 'lower', you: `${(100 * s.flightHeightM).toFixed(1)} cm`, chef: `${(100 * CHEF.flightHeightM).toFixed(1)} cm`,
      lowText: 'flick faster and lift the front of the pan', highText: 'a gentler flick keeps the rice close to the pan' },
  ] as const;
  const names: Record<string, string> = { faster: 'Faster', slower: 'Slower', 'more-rice': 'More of the rice', higher: 'Higher', lower: 'Lower' };
  const what: Record<string, string> = { faster: 'you tossed at', slower: 'you tossed at', 'more-rice': 'you threw', higher: 'your rice flew', lower: 'your rice flew' };
  // The fraction tossed can only fall short of the chef's (86 % is most of it): only its shortfall counts.
  const worst = figures.filter((f) => f.r < 0 || f.low !== 'more-rice').sort((a, b) => Math.abs(b.r) - Math.abs(a.r))[0]!;
  if (Math.abs(worst.r) <= Math.log(1.2)) return { key: 'keep', text: `Keep it so: your frequency, share tossed and height are within 20 % of the chef's.` };
  const key = worst.r < 0 ? worst.low : worst.high;
  const how = worst.r < 0 ? worst.lowText : worst.highText;
  return { key, text: `${names[key]}: ${what[key]} ${worst.you}, the chef ${worst.chef}; ${how}.` };
}

/** The figures of the last try beside this one, for the "try again" comparison. */
export function compareTossTries(last: LessonSummary, now: LessonSummary): { name: string; last: string; now: string; better: boolean }[] {
  const near = (x: number, chef: number) => Math.abs(Math.log(Math.max(x, 1e-9) / chef));
  return [
    { name: 'toss frequency', last: `${last.frequencyHz.toFixed(2)} Hz`, now: `${now.frequencyHz.toFixed(2)} Hz`, better: near(now.frequencyHz, CHEF.frequencyHz) < near(last.frequencyHz, CHEF.frequencyHz) },
    { name: 'fraction tossed', last: `${(100 * last.fractionTossed).toFixed(0)} %`, now: `${(100 * now.fractionTossed).toFixed(0)} %`, better: now.fractionTossed > last.fractionTossed },
    { name: 'flight height', last: `${(100 * last.flightHeightM).toFixed(1)} cm`, now: `${(100 * now.flightHeightM).toFixed(1)} cm`, better: near(now.flightHeightM, CHEF.flightHeightM) < near(last.flightHeightM, CHEF.flightHeightM) },
    { name: 'rice lost', last: `${(100 * last.fractionLost).toFixed(1)} %`, now: `${(100 * now.fractionLost).toFixed(1)} %`, better: now.fractionLost < last.fractionLost },
  ];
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
  /** The summary of the try before this one (the "try again" comparison), or null. */
  private lastTry: LessonSummary | null = null;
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
    this.lastTry = null;
    this.start();
    panels().opened(this);
    this.root.focus({ preventScroll: true });
  }

  private start(): void {
    this.lesson = new TossLesson();
    this.shown = -1;
    this.root.hidden = false;
    this.render();
  }

  /** "Try again": a fresh lesson, compared at its end with the one just finished. */
  tryAgain(): void {
    if (!this.lesson?.done) return;
    this.lastTry = this.lesson.summary();
    this.start();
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
      const again = this.lastTry ? h('p', { class: 'hint' }, 'Try again: at the end, this try is shown beside the last one.') : null;
      const parts: (HTMLElement | null)[] = [h('h2', {}, 'Toss lesson'), h('p', {}, `Toss the rice ${LESSON_TOSSES} times (T, gamepad Y, or flick the controller/phone up).`), h('p', { 'data-testid': 'toss-count' }, `Tosses: ${l.tosses.length} / ${LESSON_TOSSES}`), again, close];
      this.root.replaceChildren(...parts.filter((c): c is HTMLElement => c !== null));
      return;
    }
    const s = l.summary();
    const csv = h('button', { type: 'button', 'data-testid': 'toss-csv' }, 'Download CSV');
    csv.addEventListener('click', () => download('toss-lesson.csv', l.toCSV(), 'text/csv;charset=utf-8'));
    const again = h('button', { type: 'button', 'data-testid': 'toss-again' }, 'Try again');
    again.addEventListener('click', () => this.tryAgain());
    const advice = tossAdvice(s);
    // With a last try: its figures beside these, ✓ where this try came closer to the chef.
    const last = this.lastTry;
    const cmp = last ? compareTossTries(last, s) : null;
    const row4 = (name: string, you: string, chef: string, before?: string) => h('tr', {}, h('td', {}, name), ...(last ? [h('td', {}, before ?? '')] : []), h('td', {}, you), h('td', {}, chef));
    this.root.replaceChildren(
      h('h2', {}, 'Toss lesson: you and the chef'),
      h(
        'table',
        { 'data-testid': 'toss-summary' },
        row4('', last ? 'this try' : 'you', 'chef', 'last try'),
        row4('toss frequency', `${s.frequencyHz.toFixed(2)} Hz${cmp?.[0]!.better ? ' ✓' : ''}`, `${CHEF.frequencyHz.toFixed(2)} Hz`, cmp?.[0]!.last),
        row4('fraction tossed', `${(100 * s.fractionTossed).toFixed(0)} %${cmp?.[1]!.better ? ' ✓' : ''}`, `${(100 * CHEF.fractionTossed).toFixed(0)} %`, cmp?.[1]!.last),
        row4('flight height', `${(100 * s.flightHeightM).toFixed(1)} cm${cmp?.[2]!.better ? ' ✓' : ''}`, `${(100 * CHEF.flightHeightM).toFixed(1)} cm`, cmp?.[2]!.last),
        row4('rice lost', `${(100 * s.fractionLost).toFixed(1)} %${cmp?.[3]!.better ? ' ✓' : ''}`, `${(100 * CHEF.fractionLost).toFixed(1)} %`, cmp?.[3]!.last),
      ),
      ...(cmp ? [h('p', { class: 'hint', 'data-testid': 'toss-compare' }, `Beside your last try: ✓ where this one is closer to the chef (${cmp.filter((c) => c.better).length} of 4).`)] : []),
      h('p', { class: 'advice', 'data-testid': 'toss-advice', 'data-key': advice.key }, advice.text),
      h('div', { class: 'actions' }, again, csv),
      close,
    );
  }
}
