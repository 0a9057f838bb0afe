/**
 * The thesis's user study (section 4.3) as a state machine, free of DOM and rendering so it can
 * be unit-tested and driven from both the HTML panel and the in-VR panel.
 *
 * Per condition (model): free play → spill task ("spill rice onto the plate") → overall task →
 * 7-point naturalness questions. Conditions run in the order chosen at setup (counterbalance by
 * alternating orders across participants). Every answer becomes one CSV row carrying the
 * condition, timestamps, task durations and the volumes spilled, so the CSV alone is the data set.
 */
import type { Volumes } from '../wasm/chahan';
import type { PlatingReport } from './plating';

export const SCALE_ANCHORS = [
  { score: 1, en: 'not natural at all', ja: '全く自然に見えない' },
  { score: 4, en: 'natural enough to be usable as a VR system', ja: 'VRシステムとして実用に耐え得る自然さ' },
  { score: 7, en: 'as natural as reality', ja: '現実と同程度の自然さ' },
] as const;

export interface Question {
  id: string;
  en: string;
  ja: string;
}

export const QUESTIONS: Question[] = [
  { id: 'q1-pan-motion', en: 'How natural did the motion of the rice in the pan look?', ja: 'フライパン内の米の動きはどの程度自然に見えましたか？' },
  { id: 'q2-spilling', en: 'How natural did the rice look while spilling out of the pan?', ja: 'フライパンから米がこぼれる様子はどの程度自然に見えましたか？' },
  { id: 'q3-plate', en: 'How natural did the rice look when it landed and piled on the plate?', ja: '皿に落ちて積もる米はどの程度自然に見えましたか？' },
  { id: 'q4-overall', en: 'Overall, how natural did the fried rice look?', ja: '全体として、炒飯はどの程度自然に見えましたか？' },
];

export type TaskId = 'free-play' | 'spill' | 'overall';

export const TASKS: Record<TaskId, { en: string; ja: string; detail: string }> = {
  'free-play': {
    en: 'Free play',
    ja: '自由操作',
    detail: 'Move and tilt the pan freely to get used to the controls. Press "Next" when ready.',
  },
  spill: {
    en: 'Spill task: spill rice onto the plate',
    ja: '課題1：米を皿にこぼしてください',
    detail: 'Tilt the pan so that rice spills onto the plate. Press "Done" when you think enough is on the plate.',
  },
  overall: {
    en: 'Overall task: toss the rice, then serve it onto the plate',
    ja: '課題2：米を煽ってから皿に盛り付けてください',
    detail: 'Shake/toss the rice in the pan as when cooking, then serve as much as you can onto the plate. Press "Done" when finished.',
  },
};

export interface StudyCondition {
  /** Model name as in the GUI: "thesis", "lattice-only [14]", ... */
  model: string;
  /**
   * Whether this model can spill rice out of the pan (default true). Reference [14]'s
   * lattice-only model cannot: it runs no spill, toss or particle stage
   * (crates/chahan/src/base/params.rs, Model::stages), so the rice stays on the pan's lattice.
   */
  canSpill?: boolean;
}

/** How a task ended: tried and done, skipped by the experimenter, or not possible with this model. */
export type TaskStatus = 'done' | 'skipped' | 'model-cannot-spill';

/**
 * Rice that must have left the pan (m³, 1 mL) before "Done" ends the spill or overall task: a
 * task ends only when it was tried (or is skipped, and recorded so).
 */
export const ATTEMPT_MIN_M3 = 1e-6;

/** Whether `task` was tried, judged by the volumes: free play always; spill/overall once rice left the pan. */
export function taskAttempted(task: TaskId, v: Volumes): boolean {
  if (task === 'free-play') return true;
  return v.initial - v.pan >= ATTEMPT_MIN_M3;
}

/** Whether `task` asks for rice to leave the pan (what a model that cannot spill cannot do). */
export function taskNeedsSpill(task: TaskId): boolean {
  return task !== 'free-play';
}

export interface StudyContext {
  lattice: string;
  latticePoints: number;
  /** Unused by the CSV (input_device is the devices that moved the pan during the tasks). */
  device?: string;
}

interface TaskRecord {
  startedAt: number;
  endedAt: number;
  volumes: Volumes | null;
  /** The plating lesson's measure of the plate at the end of the task (issue 10), if taken. */
  plating?: PlatingReport | null;
  status?: TaskStatus;
  /** The devices that moved the pan during the task, in the order they first did. */
  devices?: string[];
  /** Tries of the task ("Try again" on the serving task starts another; the volumes are the last's). */
  tries?: number;
}

interface Answer {
  question: Question;
  score: number;
  shownAt: number;
  answeredAt: number;
}

interface ConditionRecord {
  condition: StudyCondition;
  context: StudyContext | null;
  tasks: Partial<Record<TaskId, TaskRecord>>;
  answers: Answer[];
}

export type StudyStep =
  | { kind: 'task'; condition: number; task: TaskId }
  | { kind: 'question'; condition: number; question: number }
  | { kind: 'done' };

const TASK_ORDER: TaskId[] = ['free-play', 'spill', 'overall'];

export class StudySession {
  readonly startedAt: number;
  private readonly records: ConditionRecord[];
  private index = 0;
  private readonly steps: StudyStep[] = [];
  private shownAt: number;

  constructor(
    readonly participantId: string,
    conditions: StudyCondition[],
    private readonly now: () => number = () => Date.now(),
  ) {
    if (conditions.length === 0) throw new Error('the study needs at least one condition');
    this.startedAt = now();
    this.shownAt = this.startedAt;
    this.records = conditions.map((condition) => ({ condition, context: null, tasks: {}, answers: [] }));
    conditions.forEach((_, c) => {
      for (const task of TASK_ORDER) this.steps.push({ kind: 'task', condition: c, task });
      QUESTIONS.forEach((_, q) => this.steps.push({ kind: 'question', condition: c, question: q }));
    });
    this.steps.push({ kind: 'done' });
  }

  get step(): StudyStep {
    return this.steps[this.index]!;
  }

  get progress(): { index: number; total: number } {
    return { index: this.index, total: this.steps.length - 1 };
  }

  condition(c: number): StudyCondition {
    return this.records[c]!.condition;
  }

  /** Call when the current task is shown (after the host reset the rice for it). */
  beginTask(context: StudyContext): void {
    const s = this.step;
    if (s.kind !== 'task') throw new Error('not at a task');
    const rec = this.records[s.condition]!;
    rec.context ??= context;
    rec.tasks[s.task] = { startedAt: this.now(), endedAt: Number.NaN, volumes: null };
  }

  /** "Try again" on the current task: one more try (the volumes recorded are the last try's). */
  noteRetry(): void {
    const s = this.step;
    if (s.kind !== 'task') throw new Error('not at a task');
    const t = this.records[s.condition]!.tasks[s.task];
    if (!t) throw new Error('noteRetry before beginTask');
    t.tries = (t.tries ?? 1) + 1;
  }

  /** Whether the current task's model can spill (what the spill and overall tasks ask for). */
  get canSpill(): boolean {
    const s = this.step;
    return s.kind === 'done' || this.records[s.condition]!.condition.canSpill !== false;
  }

  /**
   * Ends the current task with the volumes at that moment and moves on, as `status`: 'done'
   * only when the task was tried (taskAttempted; free play always), else it throws, and a model
   * that cannot spill records the spill and overall tasks as 'model-cannot-spill' instead.
   * `devices`: what moved the pan during the task.
   */
  endTask(volumes: Volumes, plating: PlatingReport | null = null, devices: readonly string[] = [], status: 'done' | 'skipped' = 'done'): void {
    const s = this.step;
    if (s.kind !== 'task') throw new Error('not at a task');
    const t = this.records[s.condition]!.tasks[s.task];
    if (!t) throw new Error('endTask before beginTask');
    let st: TaskStatus = status;
    if (status === 'done' && taskNeedsSpill(s.task) && !this.canSpill) st = 'model-cannot-spill';
    else if (status === 'done' && !taskAttempted(s.task, volumes)) throw new Error('the task was not tried: nothing left the pan (skip it instead)');
    t.endedAt = this.now();
    t.volumes = { ...volumes };
    t.plating = plating ? { ...plating } : null;
    t.status = st;
    t.devices = [...devices];
    this.advance();
  }

  answer(score: number): void {
    const s = this.step;
    if (s.kind !== 'question') throw new Error('not at a question');
    if (!Number.isInteger(score) || score < 1 || score > 7) throw new Error(`score must be 1..7, got ${score}`);
    this.records[s.condition]!.answers.push({ question: QUESTIONS[s.question]!, score, shownAt: this.shownAt, answeredAt: this.now() });
    this.advance();
  }

  private advance(): void {
    if (this.index < this.steps.length - 1) this.index++;
    this.shownAt = this.now();
  }

  toCSV(): string {
    const header = [
      'participant_id', 'session_started', 'condition_index', 'model', 'lattice', 'lattice_points', 'input_device',
      'question_id', 'question_en', 'question_ja', 'score', 'question_shown', 'answered', 'response_time_s',
      'free_play_s', 'spill_task_s', 'overall_task_s',
      'initial_ml', 'spill_plate_ml', 'spill_counter_ml', 'spill_air_ml', 'spill_pan_ml',
      'overall_plate_ml', 'overall_counter_ml', 'overall_air_ml', 'overall_pan_ml',
      // The plating lesson (serve onto the plate), measured when the overall task ends.
      'overall_served_share', 'overall_pile_height_mm', 'overall_pile_footprint_cm2', 'overall_pile_diameter_mm',
      // How each task ended (done / skipped / model-cannot-spill), and whether the model can spill.
      'free_play_status', 'spill_status', 'overall_status', 'model_can_spill',
      // Tries of the serving task (the plating lesson's "Try again"; its volumes are the last try's).
      'overall_tries',
    ];
    const rows = [header];
    const iso = (t: number) => (Number.isFinite(t) ? new Date(t).toISOString() : '');
    const dur = (t?: TaskRecord) => (t && Number.isFinite(t.endedAt) ? ((t.endedAt - t.startedAt) / 1000).toFixed(3) : '');
    const ml = (v: number | undefined) => (v === undefined ? '' : (v * 1e6).toFixed(3));
    this.records.forEach((rec, c) => {
      const sp = rec.tasks.spill;
      const ov = rec.tasks.overall;
      // The devices that moved the pan in this condition's tasks ('none' when none did).
      const devices = [...new Set(TASK_ORDER.flatMap((k) => rec.tasks[k]?.devices ?? []))];
      for (const a of rec.answers) {
        rows.push([
          this.participantId, iso(this.startedAt), String(c + 1), rec.condition.model, rec.context?.lattice ?? '',
          String(rec.context?.latticePoints ?? ''), devices.length > 0 ? devices.join('+') : 'none',
          a.question.id, a.question.en, a.question.ja, String(a.score), iso(a.shownAt), iso(a.answeredAt),
          ((a.answeredAt - a.shownAt) / 1000).toFixed(3),
          dur(rec.tasks['free-play']), dur(sp), dur(ov),
          ml(sp?.volumes?.initial ?? ov?.volumes?.initial),
          ml(sp?.volumes?.plate), ml(sp?.volumes?.counter), ml(sp?.volumes?.air), ml(sp?.volumes?.pan),
          ml(ov?.volumes?.plate), ml(ov?.volumes?.counter), ml(ov?.volumes?.air), ml(ov?.volumes?.pan),
          ov?.plating ? ov.plating.servedShare.toFixed(4) : '',
          ov?.plating ? (ov.plating.pileHeightM * 1e3).toFixed(2) : '',
          ov?.plating ? (ov.plating.footprintM2 * 1e4).toFixed(2) : '',
          ov?.plating ? (ov.plating.footprintDiameterM * 1e3).toFixed(1) : '',
          rec.tasks['free-play']?.status ?? '', sp?.status ?? '', ov?.status ?? '',
          rec.condition.canSpill === false ? 'no' : 'yes',
          ov ? String(ov.tries ?? 1) : '',
        ]);
      }
    });
    // UTF-8 BOM so spreadsheet programs show the Japanese text correctly.
    return '\ufeff' + rows.map((r) => r.map(csvCell).join(',')).join('\r\n') + '\r\n';
  }
}

export function csvCell(v: string): string {
  return /[",\r\n]/.test(v) ? `"${v.replace(/"/g, '""')}"` : v;
}
