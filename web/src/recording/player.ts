/**
 * Plays a recording back as a stream of poses: sample(t) interpolates between the samples
 * around t (linear position, normalised-lerp orientation, like the model's PanPose::interpolate).
 * The raw samples pass the same glitch filter as live devices first (a recording made from a
 * noisy tracker must not feed spikes to the model either). Filtering before interpolating
 * matters: interpolating towards a spike would turn it into a ramp of plausible-looking steps.
 */
import type { Pose } from '../wasm/chahan';
import { quatNlerp, vecLerp } from '../math/pose';
import { PoseGlitchFilter } from '../input/glitch-filter';
import type { Recording, Sample } from './format';
import { PAN_REST_POSITION } from '../input/pan-control';

export class RecordingPlayer {
  private cursor = 0;
  private readonly samples: Sample[];
  /** Raw samples replaced by the glitch filter. */
  readonly filtered: number;

  constructor(readonly recording: Recording) {
    if (recording.samples.length === 0) throw new Error('the recording has no samples');
    const filter = new PoseGlitchFilter();
    this.samples = recording.samples.map((s) => {
      const good = filter.push(s) ?? { p: [...PAN_REST_POSITION], q: [0, 0, 0, 1] };
      return { t: s.t, p: good.p, q: good.q } as Sample;
    });
    this.filtered = filter.rejected;
  }

  get startTime(): number {
    return this.samples[0]!.t;
  }

  get duration(): number {
    const s = this.samples;
    return s[s.length - 1]!.t - s[0]!.t;
  }

  /** Pose at time t (seconds from the recording's first sample). */
  sample(t: number): Pose | null {
    const s = this.samples;
    const tt = t + this.startTime;
    if (this.cursor > 0 && s[this.cursor]!.t > tt) this.cursor = 0; // rewound
    while (this.cursor + 1 < s.length && s[this.cursor + 1]!.t <= tt) this.cursor++;
    const a = s[this.cursor]!;
    const b = s[Math.min(this.cursor + 1, s.length - 1)]!;
    const span = b.t - a.t;
    const u = span > 0 ? Math.min(1, Math.max(0, (tt - a.t) / span)) : 0;
    return { p: vecLerp(a.p, b.p, u), q: quatNlerp(a.q, b.q, u) };
  }

  done(t: number): boolean {
    return t >= this.duration;
  }
}
