/**
 * Pours into the pan, asked for by a key, the settings panel or the fried-rice lesson's buttons:
 * the ask is queued (`request`, `requestLesson`) and the frame pours them all before its steps
 * (`pourAll`), into every world. Not during a replay: the recording's scene has its own.
 */
import type { ChahanModule } from '../wasm/chahan';
import type { PourName } from '../input/keyboard';
import { LESSON_POURS, type LessonPour } from '../study/fried-rice';
import { toast } from '../ui/messages';
import type { World } from './world';

/** A pour from the keys or the panel: 40 mL over a 4 cm disc near the pan's middle (pan frame, m). */
export const POUR_VOLUME_M3 = 40e-6;
export const POUR_RADIUS_M = 0.04;
/** Each ingredient a little off the middle, so that two pours do not land on one spot. */
export const POUR_AT: Record<PourName, [number, number]> = { egg: [0.03, 0.02], scallion: [-0.02, 0.03], ham: [0.01, -0.03] };

export class Pours {
  private readonly requests: PourName[] = [];
  private readonly lessonRequests: LessonPour[] = [];

  constructor(private readonly module: ChahanModule) {}

  /** Asks for a pour of `name` (POUR_VOLUME_M3 at POUR_AT) into the pan. */
  request(name: PourName): void {
    this.requests.push(name);
  }

  /** Asks for one of the fried-rice lesson's pours (LESSON_POURS: its volume over the middle). */
  requestLesson(what: LessonPour): void {
    this.lessonRequests.push(what);
  }

  /** Pours what was asked for since the last frame into every world (the model drops it 5 cm above the rim). */
  pourAll(worlds: readonly World[], replaying: boolean): void {
    for (const name of this.requests.splice(0)) {
      if (replaying) {
        toast(`Not during a replay: ${name} would change the recording's run. Stop it first (Backspace).`, 4000);
        continue;
      }
      const [x, z] = POUR_AT[name];
      this.pour(worlds, this.module.ingredientKind(name), POUR_VOLUME_M3, x, z, POUR_RADIUS_M, name, 'into the pan', 6000);
    }
    for (const what of this.lessonRequests.splice(0)) {
      if (replaying) {
        toast('Not during a replay: the recording pours its own.', 3000);
        continue;
      }
      const p = LESSON_POURS[what];
      this.pour(worlds, what === 'rice' ? 0 : this.module.ingredientKind(what), p.volumeM3, 0, 0, p.radiusM, what, '', 5000);
    }
  }

  /** One pour into every world; a pour the model refuses (the pan is full) is said in a toast. */
  private pour(worlds: readonly World[], kind: number, volumeM3: number, x: number, z: number, radiusM: number, name: string, where: string, refusedMs: number): void {
    try {
      for (const w of worlds) w.sim.pourIngredient(kind, volumeM3, x, z, radiusM);
      toast(`Pouring ${Math.round(volumeM3 * 1e6)} mL of ${name}${where ? ` ${where}` : ''}.`, 2000);
    } catch (e) {
      toast(`Cannot pour ${name}: ${(e as Error).message}`, refusedMs);
    }
  }
}
