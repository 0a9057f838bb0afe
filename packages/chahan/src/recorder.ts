/** Records the poses actually fed to the model, one sample per simulation step. */
import type { ChahanModule, Pose } from './bridge.js';
import { newHeader, type Recording, type Sample } from './recording.js';

export class Recorder {
  private samples: Sample[] = [];
  private t0: number | null = null;

  /**
   * `sceneJson` is the scene the model says the run is in (`ChahanSim.sceneJson`), so the file
   * replays in it; the model writes the file (`ChahanModule.writeRecording`).
   */
  constructor(
    private readonly module: ChahanModule,
    private readonly sceneJson: string,
    private readonly description = `Recorded in the Chahan web app on ${new Date().toISOString()}: the pan poses fed to the model, one per simulation step.`,
  ) {}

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
    return { header: newHeader({ description: this.description, scene: JSON.parse(this.sceneJson) as unknown }), samples: this.samples };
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
