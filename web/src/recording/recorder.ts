/** Records the poses actually fed to the model, one sample per simulation step. */
import type { Pose } from '../wasm/chahan';
import { newHeader, serialiseRecording, type Recording, type Sample } from './format';

export class Recorder {
  private samples: Sample[] = [];
  private t0: number | null = null;

  constructor(
    private readonly meta: Record<string, unknown> = {},
    private readonly description = 'Recorded in the Chahan web app: the pan poses fed to the model, one per simulation step.',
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
    return {
      header: newHeader({ description: this.description, ...this.meta, source: 'chahan-web', created: new Date().toISOString() }),
      samples: this.samples,
    };
  }

  text(): string {
    return serialiseRecording(this.recording());
  }
}

/** Times are step multiples; rounding to 1 µs removes float accumulation noise in the file. */
function round(t: number): number {
  return Math.round(t * 1e6) / 1e6;
}
