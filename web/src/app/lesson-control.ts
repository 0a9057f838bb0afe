/**
 * The fried-rice lesson (issue 21) in the App: its panel's buttons only ask (the frame starts
 * the lesson's simulation, deferred), a live lesson is a fresh simulation with an empty pan and
 * the rice from the fridge, and "Replay the chef" replays a shipped recording through it. The
 * user's scene comes back at the next refill (Backspace), as after a replay.
 */
import type { ChahanModule } from '../wasm/chahan';
import { FriedRicePanel } from '../study/fried-rice-panel';
import type { FriedRiceSnapshot } from '../study/fried-rice';
import type { Hud } from '../ui/hud';
import type { Settings } from '../ui/gui';
import { toast } from '../ui/messages';
import type { HeatControl } from './heat-control';
import { friedRiceSnapshot, plateBrowning } from './lesson-reads';
import type { Pours } from './pours';
import type { World } from './world';
import type { WorldControl } from './world-control';

/** The lesson's rice comes from the fridge (as recordings/fried-rice.jsonl), °C. */
export const LESSON_FOOD_C = 5;

/** What the lesson needs of the App. */
export interface LessonHost {
  readonly module: ChahanModule;
  readonly settings: Settings;
  readonly primary: World;
  readonly heat: HeatControl;
  readonly pours: Pours;
  /** The worlds' lifecycle: the lesson's is a fresh world, the user's scene kept to come back to. */
  readonly world: WorldControl;
  /** Steps a frame while a replay runs (0: real time). */
  replaySpeed: number;
  stopReplay(): void;
  startReplay(text: string, name: string): void;
  /** Runs `run` at the start of the next frame. */
  defer(run: () => void): void;
  refreshPanel(): void;
}

/** What the URL asked of the lesson (?lesson=fried-rice, ?replay=NAME, ?speed=N). */
export interface LessonUrl {
  lesson?: string;
  replay?: string;
  replaySpeed?: number;
}

export class LessonControl {
  readonly panel: FriedRicePanel;
  /** A replay for the lesson is loading: the world is not the lesson's yet. */
  private pending = false;

  constructor(
    private readonly host: LessonHost,
    hud: Hud,
    url: LessonUrl,
  ) {
    this.panel = new FriedRicePanel(document.body, {
      startLive: () => host.defer(() => this.startLive()),
      replay: (name, speed) => {
        this.pending = true;
        host.defer(() => void this.replay(name, speed));
      },
      pour: (what) => host.pours.requestLesson(what),
      burner: (steps) => host.heat.stepBurner(steps),
      snapshot: () => this.snapshot(),
      plateBrowning: () => plateBrowning(host.primary.sim),
    });
    hud.addButton('Fried-rice lesson', 'fried-rice-button', () => this.panel.toggle());
    if (url.replaySpeed !== undefined) this.panel.speed = host.replaySpeed;
    if (url.lesson === 'fried-rice') {
      if (url.replay) this.panel.startReplay(url.replay.endsWith('.jsonl') ? url.replay : `${url.replay}.jsonl`, host.replaySpeed);
      else this.panel.startLive();
    }
  }

  /** A fresh simulation with an empty pan (a serving of 0), heat on with the burner off. */
  startLive(): void {
    const host = this.host;
    const world = host.world;
    const user = world.userScene ?? world.currentUserScene();
    host.stopReplay();
    host.settings.riceML = 0;
    host.heat.burnerOff();
    world.rebuildFresh(LESSON_FOOD_C);
    world.userScene = user;
    host.refreshPanel();
  }

  /** Replays recordings/<name> through the lesson at `speed` steps a frame (0: real time). */
  async replay(name: string, speed: number): Promise<void> {
    const host = this.host;
    host.replaySpeed = Math.max(0, Math.floor(speed));
    this.pending = true;
    try {
      const res = await fetch(new URL(`recordings/${name}`, document.baseURI));
      if (!res.ok) throw new Error(`HTTP ${res.status}`);
      host.startReplay(await res.text(), name);
      host.replaySpeed = Math.max(0, Math.floor(speed));
    } catch (e) {
      toast(`Cannot load ${name}: ${(e as Error).message}`, 6000);
    } finally {
      this.pending = false;
    }
  }

  /** What the lesson reads of the primary world, once a frame (null while its replay loads). */
  snapshot(): FriedRiceSnapshot | null {
    return this.pending ? null : friedRiceSnapshot(this.host.primary.sim, this.host.module);
  }
}
