import { describe, expect, it } from 'vitest';
import { csvCell, QUESTIONS, SCALE_ANCHORS, StudySession, taskAttempted } from '../src/study/session';

/** RFC 4180 reader (quoted cells may hold commas and quotes). */
function parseCSV(text: string): string[][] {
  const rows: string[][] = [];
  let row: string[] = [];
  let cell = '';
  let quoted = false;
  for (let i = 0; i < text.length; i++) {
    const ch = text[i]!;
    if (quoted) {
      if (ch === '"' && text[i + 1] === '"') {
        cell += '"';
        i++;
      } else if (ch === '"') quoted = false;
      else cell += ch;
    } else if (ch === '"') quoted = true;
    else if (ch === ',') {
      row.push(cell);
      cell = '';
    } else if (ch === '\r' && text[i + 1] === '\n') {
      row.push(cell);
      rows.push(row);
      row = [];
      cell = '';
      i++;
    } else cell += ch;
  }
  return rows;
}

const vol = (plate: number) => ({ initial: 6e-4, pan: 6e-4 - plate - 1e-5, air: 0, plate, counter: 1e-5 });

describe('StudySession', () => {
  it('walks free play → spill → overall → questions per condition and exports every answer', () => {
    let now = Date.UTC(2025, 0, 1, 9, 0, 0);
    const clock = () => now;
    const s = new StudySession('P07', [{ model: 'thesis' }, { model: 'lattice-only [14]' }], clock);
    const ctx = { lattice: 'ring n=16 (817 points)', latticePoints: 817, device: 'xr' };
    for (let c = 0; c < 2; c++) {
      for (const task of ['free-play', 'spill', 'overall']) {
        expect(s.step).toEqual({ kind: 'task', condition: c, task });
        s.beginTask(ctx);
        now += 10_000 + c * 1000;
        s.endTask(vol(task === 'spill' ? 2e-4 : 4e-4));
      }
      for (let q = 0; q < QUESTIONS.length; q++) {
        expect(s.step).toEqual({ kind: 'question', condition: c, question: q });
        now += 2500;
        s.answer(1 + ((q + c * 3) % 7));
      }
    }
    expect(s.step.kind).toBe('done');
    const csv = s.toCSV();
    expect(csv.startsWith('\ufeff')).toBe(true);
    const rows = parseCSV(csv.slice(1));
    expect(rows).toHaveLength(1 + 2 * QUESTIONS.length);
    const header = rows[0]!;
    const first = rows[1]!;
    expect(rows.every((r) => r.length === header.length)).toBe(true);
    const col = (name: string, r = first) => r[header.indexOf(name)];
    expect(col('participant_id')).toBe('P07');
    expect(col('model')).toBe('thesis');
    expect(col('score')).toBe('1');
    expect(col('spill_task_s')).toBe('10.000');
    expect(col('spill_plate_ml')).toBe('200.000');
    expect(col('overall_plate_ml')).toBe('400.000');
    expect(col('response_time_s')).toBe('2.500');
    expect(col('question_ja')).toBe(QUESTIONS[0]!.ja);
    const last = rows[rows.length - 1]!;
    expect(col('question_en', last)).toBe(QUESTIONS[3]!.en);
    expect(col('model', last)).toBe('lattice-only [14]');
    expect(col('spill_task_s', last)).toBe('11.000');
  });
  it('a task ends only when tried or skipped; a model that cannot spill records its tasks so; input_device is what moved the pan', () => {
    const s = new StudySession('P08', [{ model: 'thesis' }, { model: 'lattice-only [14]', canSpill: false }]);
    const ctx = { lattice: 'ring n=16 (817 points)', latticePoints: 817 };
    const untouched = { initial: 8e-4, pan: 8e-4, air: 0, plate: 0, counter: 0 };
    expect(taskAttempted('free-play', untouched)).toBe(true);
    expect(taskAttempted('spill', untouched)).toBe(false);
    s.beginTask(ctx);
    s.endTask(untouched, null, ['keyboard']); // free play: Next needs nothing
    s.beginTask(ctx);
    expect(() => s.endTask(untouched, null, [])).toThrow(/not tried/);
    s.endTask({ ...untouched, pan: 7e-4, plate: 1e-4 }, null, ['keyboard', 'pointer']);
    s.beginTask(ctx);
    s.endTask(untouched, null, [], 'skipped');
    for (let q = 0; q < QUESTIONS.length; q++) s.answer(4);
    for (let k = 0; k < 3; k++) {
      s.beginTask(ctx);
      s.endTask(untouched, null, []); // lattice-only: Done is accepted, recorded as not possible
    }
    for (let q = 0; q < QUESTIONS.length; q++) s.answer(3);
    const rows = parseCSV(s.toCSV().slice(1));
    const header = rows[0]!;
    const col = (name: string, r: string[]) => r[header.indexOf(name)];
    const [thesis, lattice] = [rows[1]!, rows[rows.length - 1]!];
    expect(col('input_device', thesis)).toBe('keyboard+pointer');
    expect([col('free_play_status', thesis), col('spill_status', thesis), col('overall_status', thesis), col('model_can_spill', thesis)]).toEqual(['done', 'done', 'skipped', 'yes']);
    expect(col('input_device', lattice)).toBe('none');
    expect([col('free_play_status', lattice), col('spill_status', lattice), col('overall_status', lattice), col('model_can_spill', lattice)]).toEqual(['done', 'model-cannot-spill', 'model-cannot-spill', 'no']);
  });
  it('rejects out-of-range scores and out-of-order calls', () => {
    const s = new StudySession('x', [{ model: 'thesis' }]);
    expect(() => s.answer(4)).toThrow();
    expect(() => s.endTask(vol(0))).toThrow(/beginTask/);
    s.beginTask({ lattice: '', latticePoints: 0, device: '' });
    s.endTask(vol(0));
    s.beginTask({ lattice: '', latticePoints: 0, device: '' });
    s.endTask(vol(0));
    s.beginTask({ lattice: '', latticePoints: 0, device: '' });
    s.endTask(vol(0));
    expect(() => s.answer(0)).toThrow();
    expect(() => s.answer(8)).toThrow();
    expect(() => s.answer(3.5)).toThrow();
  });
  it('uses the thesis\'s scale anchors', () => {
    expect(SCALE_ANCHORS.map((a) => [a.score, a.ja])).toEqual([
      [1, '全く自然に見えない'],
      [4, 'VRシステムとして実用に耐え得る自然さ'],
      [7, '現実と同程度の自然さ'],
    ]);
    expect(SCALE_ANCHORS[1]!.en).toBe('natural enough to be usable as a VR system');
  });
  it('quotes CSV cells that need it', () => {
    expect(csvCell('a,b')).toBe('"a,b"');
    expect(csvCell('say "hi"')).toBe('"say ""hi"""');
    expect(csvCell('plain')).toBe('plain');
  });
});
