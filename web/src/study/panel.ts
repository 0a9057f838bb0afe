/**
 * The study's HTML panel: setup (participant id, condition order), task instructions with
 * Next/Done, the 7-point questions, and the CSV download. Everything the experimenter needs is
 * on this panel; the same text is mirrored on a panel inside VR (see vr-panel.ts).
 */
import { findModel, Model } from '../wasm/abi';
import type { Volumes } from '../wasm/chahan';
import { download, h } from '../ui/dom';
import { panels, releaseFocus, trapTab } from '../ui/panels';
import { comparePlating, describePlating, platingAdvice, type PlatingReport } from './plating';
import { QUESTIONS, SCALE_ANCHORS, StudySession, TASKS, taskAttempted, taskNeedsSpill, type StudyContext } from './session';

export interface StudyHost {
  /** Switch the simulation to a condition's model (fresh rice). */
  startCondition(model: string): void;
  /** Fresh rice in the pan (before each task). */
  resetRice(): void;
  volumes(): Volumes;
  /** The plating lesson's measure of the plate now (share served, counter, pile); optional. */
  plating?(): PlatingReport | null;
  context(): StudyContext;
  /** The devices that moved the pan since the last call (PanControl.takeMovers). */
  movers?(): string[];
  /** The text shown, mirrored into VR; null when the study panel is closed. */
  mirror(view: StudyMirror | null): void;
}

export interface StudyMirror {
  title: string;
  body: string;
  /** For questions: anchors to show and whether the stick chooses a score. */
  question: boolean;
}

/** The study's two models, by their settings labels (wasm/abi.ts's MODELS). */
const THESIS = findModel({ code: Model.Thesis })!.label;
const LATTICE_ONLY = findModel({ code: Model.LatticeOnly })!.label;

/**
 * Models that cannot spill: reference [14]'s lattice-only model keeps the rice on the pan's
 * lattice (no spill, toss or particle stage: crates/chahan/src/base/params.rs, Model::stages).
 * Its spill and overall tasks say so and are recorded as 'model-cannot-spill'.
 */
export const MODELS_THAT_CANNOT_SPILL: readonly string[] = [LATTICE_ONLY];

export const CONDITION_ORDERS: Record<string, string[]> = {
  'thesis → lattice-only': [THESIS, LATTICE_ONLY],
  'lattice-only → thesis': [LATTICE_ONLY, THESIS],
  'thesis only': [THESIS],
  'lattice-only only': [LATTICE_ONLY],
};

export class StudyPanel {
  readonly root: HTMLElement;
  private session: StudySession | null = null;
  private currentCondition = -1;
  /** The live plating readout on the serving task's screen (null on other screens). */
  private platingLine: HTMLElement | null = null;
  /** Score highlighted by the VR thumbstick; 0: none yet (a question opens with nothing chosen). */
  vrScore = 0;
  /** The refusal line of a task screen ("Done" before anything was tried), or null. */
  private refusedLine: HTMLElement | null = null;
  /** The plating lesson's advice and last-try lines (serving task), and the last try's plate. */
  private adviceLine: HTMLElement | null = null;
  private compareLine: HTMLElement | null = null;
  private lastPlating: PlatingReport | null = null;
  /** The screen shown is a modal dialog (setup, question, the end): Tab stays inside it. */
  private modal = false;

  constructor(
    parent: HTMLElement,
    private readonly host: StudyHost,
  ) {
    this.root = h('div', { id: 'study', 'data-testid': 'study-panel', hidden: true, role: 'dialog', 'aria-label': 'User study' });
    parent.append(this.root);
    panels().add(this); // Escape closes it
    trapTab(this.root, () => this.open && this.modal);
    // Keyboard alone: the digit keys 1–7 answer a question (the score buttons are also Tab-able).
    window.addEventListener('keydown', (e) => {
      if (this.session?.step.kind !== 'question' || e.altKey || e.ctrlKey || e.metaKey) return;
      const m = /^(?:Digit|Numpad)([1-7])$/.exec(e.code);
      if (!m) return;
      e.preventDefault();
      this.answer(Number(m[1]));
    });
  }

  /** After each step the next control has the focus, so Enter/Tab carry a keyboard user on. */
  private focusFirst(selector: string): void {
    (this.root.querySelector(selector) as HTMLElement | null)?.focus();
  }

  get open(): boolean {
    return !this.root.hidden;
  }

  toggle(): void {
    if (this.open) this.close();
    else this.showSetup();
  }

  close(): void {
    releaseFocus(this.root);
    this.root.hidden = true;
    this.session = null;
    this.host.mirror(null);
  }

  /**
   * Shows a screen. The × comes last in Tab order (the screen's own controls first; style.css
   * puts it top right); `modal` screens (setup, questions, the end) are dialogs over the scene,
   * the task screens sit at the top, clear of the HUD and the settings, so the pan stays in view.
   */
  private render(modal: boolean, ...children: (Node | string | null)[]): void {
    this.platingLine = null;
    this.adviceLine = null;
    this.compareLine = null;
    this.refusedLine = null;
    this.modal = modal;
    this.root.classList.toggle('task', !modal);
    if (modal) this.root.setAttribute('aria-modal', 'true');
    else this.root.removeAttribute('aria-modal');
    this.root.replaceChildren(
      ...children.filter((c): c is Node | string => c !== null),
      h('button', { type: 'button', class: 'close', 'data-testid': 'study-close', title: 'Close the study', 'aria-label': 'Close the study', onclick: () => this.close() }, '×'),
    );
    if (this.root.hidden) panels().opened(this);
    this.root.hidden = false;
  }

  showSetup(): void {
    const id = h('input', { type: 'text', 'data-testid': 'study-participant', placeholder: 'e.g. P01', required: true });
    const order = h('select', { 'data-testid': 'study-order' }, ...Object.keys(CONDITION_ORDERS).map((k) => h('option', { value: k }, k)));
    const start = h('button', { type: 'button', 'data-testid': 'study-start' }, 'Start study');
    start.addEventListener('click', () => {
      const pid = id.value.trim();
      if (!pid) {
        id.focus();
        return;
      }
      const models = CONDITION_ORDERS[order.value] ?? ['thesis'];
      this.session = new StudySession(pid, models.map((model) => ({ model, canSpill: !MODELS_THAT_CANNOT_SPILL.includes(model) })));
      this.currentCondition = -1;
      this.show();
    });
    // Enter in the ID field submits it (as in a form).
    id.addEventListener('keydown', (e) => {
      if (e.key !== 'Enter' || e.isComposing) return;
      e.preventDefault();
      start.click();
    });
    this.render(
      true,
      h('h2', {}, 'User study (thesis §4.3)'),
      h('p', {}, 'Per condition: free play, the spill task, the overall task, then 7-point naturalness questions. Answers download as CSV at the end (and stay in this browser’s storage).'),
      h('label', {}, 'Participant ID ', id),
      h('label', {}, 'Condition order ', order),
      h('p', { class: 'hint' }, 'Counterbalance: alternate the order between participants.'),
      start,
    );
    this.focusFirst('[data-testid=study-participant]');
    this.host.mirror({ title: 'User study', body: 'The experimenter is setting up the study.', question: false });
  }

  private show(): void {
    const s = this.session;
    if (!s) return;
    const step = s.step;
    const { index, total } = s.progress;
    const progress = h('div', { class: 'progress' }, `Step ${Math.min(index + 1, total)} of ${total}`);
    if (step.kind === 'task') {
      if (step.condition !== this.currentCondition) {
        this.currentCondition = step.condition;
        this.host.startCondition(s.condition(step.condition).model);
      } else {
        this.host.resetRice();
      }
      s.beginTask(this.host.context());
      this.host.movers?.(); // from now on: what moves the pan in this task
      const t = TASKS[step.task];
      const label = step.task === 'free-play' ? 'Next' : 'Done';
      const btn = h('button', { type: 'button', 'data-testid': 'study-next' }, label);
      btn.addEventListener('click', () => this.primary());
      const cannot = taskNeedsSpill(step.task) && !s.canSpill;
      const model = s.condition(step.condition).model;
      // Tasks that ask for a spill: a model that cannot spill says so; others can be skipped (and are recorded so).
      const note = cannot
        ? h('p', { class: 'note', 'data-testid': 'study-cannot-spill' }, `This model (${model}: the model of reference [14]) keeps the rice in the pan: it cannot spill, toss or serve. Move the pan to see how the rice moves, then press Done; the task is recorded as not possible with this model.`)
        : null;
      const skip = taskNeedsSpill(step.task) && !cannot ? h('button', { type: 'button', 'data-testid': 'study-skip', class: 'secondary' }, 'Skip task') : null;
      skip?.addEventListener('click', () => this.endTask('skipped'));
      const refused = h('p', { class: 'note', 'data-testid': 'study-refused', role: 'status' });
      this.render(false, progress, h('h2', {}, t.en), h('p', { class: 'ja' }, t.ja), h('p', {}, t.detail), note, h('p', { class: 'hint' }, `Condition ${step.condition + 1}`), refused, h('div', { class: 'actions' }, btn, skip));
      this.refusedLine = refused;
      if (step.task === 'overall' && this.host.plating && !cannot) {
        // The plating lesson: the serving task shows how much is served and how the pile stands,
        // one piece of advice once the rice has landed, and "Try again" (fresh rice; the next
        // try is shown beside this one; the CSV counts the tries and keeps the last).
        const line = h('p', { class: 'hint', 'data-testid': 'plating-report', 'aria-live': 'off' }, '–');
        const advice = h('p', { class: 'advice', 'data-testid': 'plating-advice' });
        const compare = h('p', { class: 'hint', 'data-testid': 'plating-compare' });
        refused.before(line, advice, compare);
        const retry = h('button', { type: 'button', 'data-testid': 'study-retry', class: 'secondary' }, 'Try again');
        retry.addEventListener('click', () => this.retry());
        btn.after(retry);
        this.platingLine = line;
        this.adviceLine = advice;
        this.compareLine = compare;
        this.lastPlating = null;
        this.update();
      }
      this.focusFirst('[data-testid=study-next]');
      this.host.mirror({ title: `${t.en}\n${t.ja}`, body: `${t.detail}${note ? `\n\n${note.textContent}` : ''}\n\nPress A/X when done.`, question: false });
    } else if (step.kind === 'question') {
      const q = QUESTIONS[step.question]!;
      const scale = h('div', { class: 'scale' });
      for (let score = 1; score <= 7; score++) {
        const anchor = SCALE_ANCHORS.find((a) => a.score === score);
        const b = h('button', { type: 'button', 'data-testid': `score-${score}`, class: 'score' }, h('b', {}, String(score)), anchor ? h('small', {}, anchor.en, h('br'), anchor.ja) : '');
        b.addEventListener('click', () => this.answer(score));
        scale.append(b);
      }
      this.vrScore = 0;
      // Nothing chosen and no score button focused (Enter would answer it): the focus is on the
      // question itself; Tab reaches the scores, keys 1–7 answer.
      const heading = h('h2', { id: 'study-question', tabindex: '-1' }, q.en);
      scale.setAttribute('role', 'group');
      scale.setAttribute('aria-labelledby', 'study-question');
      this.render(true, progress, heading, h('p', { class: 'ja' }, q.ja), h('p', { class: 'hint' }, 'Keys 1–7 answer (or Tab to a score). Nothing is chosen until you answer.'), scale);
      heading.focus();
      this.mirrorQuestion();
    } else {
      const csv = s.toCSV();
      const name = `chahan-study-${safe(s.participantId)}-${new Date(s.startedAt).toISOString().replace(/[:.]/g, '-')}.csv`;
      try {
        localStorage.setItem(`chahan-study:${name}`, csv);
      } catch {
        // Storage full or disabled: the download below still has the data.
      }
      download(name, csv, 'text/csv;charset=utf-8');
      const again = h('button', { type: 'button', 'data-testid': 'study-download' }, 'Download CSV again');
      again.addEventListener('click', () => download(name, csv, 'text/csv;charset=utf-8'));
      const next = h('button', { type: 'button', 'data-testid': 'study-new' }, 'Next participant');
      next.addEventListener('click', () => this.showSetup());
      this.render(true, h('h2', {}, 'Thank you! / ありがとうございました'), h('p', {}, `The answers were saved as ${name}.`), again, next);
      this.focusFirst('[data-testid=study-download]');
      this.host.mirror({ title: 'Thank you! / ありがとうございました', body: 'You can take off the headset.', question: false });
    }
  }

  private mirrorQuestion(): void {
    const s = this.session;
    if (!s || s.step.kind !== 'question') return;
    const q = QUESTIONS[s.step.question]!;
    const anchors = SCALE_ANCHORS.map((a) => `${a.score} = ${a.en} / ${a.ja}`).join('\n');
    const dots = this.vrScore > 0 ? `${'○'.repeat(this.vrScore - 1)}●${'○'.repeat(7 - this.vrScore)}  ${this.vrScore}` : `${'○'.repeat(7)}  (none chosen)`;
    this.host.mirror({ title: `${q.en}\n${q.ja}`, body: `${anchors}\n\nScore: ${dots}\nStick ←/→ to choose, A/X to answer.`, question: true });
  }

  /** Refreshes the live plating readout (the app calls this with the HUD, a few times a second). */
  update(): void {
    const el = this.platingLine;
    const r = el ? this.host.plating?.() : null;
    if (!el || !r) return;
    el.dataset.share = String(r.servedShare);
    el.dataset.heightM = String(r.pileHeightM);
    el.dataset.footprintM2 = String(r.footprintM2);
    const text = `Plating: ${describePlating(r)}`;
    if (el.textContent !== text) el.textContent = text;
    // Advice once the rice has landed (nothing in the air), from this try's own figures.
    const v = this.host.volumes();
    const a = v.air === 0 ? platingAdvice(r, v.initial) : null;
    const adv = this.adviceLine;
    if (adv && a) {
      const t = `Advice: ${a.text}`;
      if (adv.textContent !== t) adv.textContent = t;
      adv.dataset.key = a.key;
    }
    const cmp = this.compareLine;
    if (cmp && this.lastPlating) {
      const t = comparePlating(this.lastPlating, r);
      if (cmp.textContent !== t) cmp.textContent = t;
    }
  }

  /** The serving task's "Try again": keeps this try's plate for the comparison, fresh rice. */
  private retry(): void {
    const s = this.session;
    if (s?.step.kind !== 'task' || s.step.task !== 'overall') return;
    const r = this.host.plating?.() ?? null;
    if (!r || r.servedM3 + r.counterM3 < 1e-6) {
      if (this.refusedLine) this.refusedLine.textContent = 'Serve first: Try again compares the next try with this one.';
      return;
    }
    this.lastPlating = r;
    s.noteRetry();
    this.host.resetRice();
    if (this.refusedLine) this.refusedLine.textContent = '';
    if (this.adviceLine) this.adviceLine.textContent = '';
    this.update();
  }

  /** Next/Done for tasks, or confirm the highlighted score (VR A/X button). */
  primary(): void {
    const s = this.session;
    if (!s) return;
    const step = s.step;
    if (step.kind === 'task') {
      this.endTask('done');
    } else if (step.kind === 'question') {
      if (this.vrScore > 0) this.answer(this.vrScore); // nothing chosen yet: A/X answers nothing
    }
  }

  /**
   * Ends the task as done (only when it was tried, or the model cannot spill) or skipped; a
   * "Done" with nothing tried is refused with a line saying why.
   */
  private endTask(status: 'done' | 'skipped'): void {
    const s = this.session;
    const step = s?.step;
    if (!s || step?.kind !== 'task') return;
    const v = this.host.volumes();
    if (status === 'done' && s.canSpill && !taskAttempted(step.task, v)) {
      const why = 'Nothing has left the pan yet: tilt it over the plate to try the task, or press Skip task to record it as skipped.';
      if (this.refusedLine) this.refusedLine.textContent = why;
      const t = TASKS[step.task];
      this.host.mirror({ title: `${t.en}\n${t.ja}`, body: `${t.detail}\n\n${why}`, question: false });
      return;
    }
    s.endTask(v, step.task === 'overall' ? (this.host.plating?.() ?? null) : null, this.host.movers?.() ?? [], status);
    this.show();
  }

  /** VR thumbstick: move the highlighted score (the first nudge from none picks the middle, 4). */
  nudgeScore(delta: number): void {
    if (this.session?.step.kind !== 'question') return;
    this.vrScore = this.vrScore === 0 ? 4 : Math.max(1, Math.min(7, this.vrScore + delta));
    this.mirrorQuestion();
  }

  private answer(score: number): void {
    this.session?.answer(score);
    this.show();
  }
}

function safe(s: string): string {
  return s.replace(/[^A-Za-z0-9_-]+/g, '_').slice(0, 40) || 'participant';
}
