/** Records the poses actually fed to the model, one sample per simulation step. */
import type { ChahanModule, Pose } from './bridge.js';
import { newHeader, type Recording, type Sample } from './recording.js';

export class Recorder {
  private samples: Sample[] = [];
  private t0: number | null = null;
  private readonly sceneJson: string;
  private readonly sceneNow: (() => string) | null;

  /**
   * `scene` is the scene the model says the run is in (`ChahanSim.sceneJson`), so the file
   * replays in it; the model writes the file (`ChahanModule.writeRecording`). Given as a
   * function, it is read at the start (serving, lattice, model, parameters) and again when the
   * file is written, for the ingredients laid and poured (issue 18): their pours' times moved
   * onto the recording's clock (a pour before the first sample is poured at 0).
   */
  constructor(
    private readonly module: ChahanModule,
    scene: string | (() => string),
    private readonly description = `Recorded in the Chahan web app on ${new Date().toISOString()}: the pan poses fed to the model, one per simulation step.`,
  ) {
    this.sceneJson = typeof scene === 'function' ? scene() : scene;
    this.sceneNow = typeof scene === 'function' ? scene : null;
  }

  push(simTime: number, pose: Pose): void {
    if (this.t0 === null) this.t0 = simTime;
    this.samples.push({ t: round(simTime - this.t0), p: [...pose.p], q: [...pose.q] });
  }

  get length(): number {
    return this.samples.length;
  }

  get duration(): number {
    return this.samples.length ? this.samples[this.samples.length - 1]!.t : 0;
  }

  recording(): Recording {
    const scene = JSON.parse(this.sceneJson) as Record<string, unknown>;
    if (this.sceneNow) {
      const now = JSON.parse(this.sceneNow()) as { ingredients?: Record<string, unknown>[] };
      const t0 = this.t0 ?? 0;
      const list = (now.ingredients ?? []).map((g) => (typeof g.time_s === 'number' ? { ...g, time_s: Math.max(0, round(g.time_s - t0)) } : g));
      if (list.length > 0) scene.ingredients = list;
      else delete scene.ingredients;
    }
    return { header: newHeader({ description: this.description, scene }), samples: this.samples };
  }

  /** The file, as the CLI writes it; throws naming the sample if the model would not read it back. */
  text(): string {
    return this.module.writeRecording(this.recording());
  }
}

/** Times are step multiples; rounding to 1 µs removes float accumulation noise in the file. */
function round(t: number): number {
  return Math.round(t * 1e6) / 1e6;
}
