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
      const kept: Sample = { t: s.t, p: good.p, q: good.q };
      if (s.tool) kept.tool = s.tool;
      return kept;
    });
    this.filtered = filter.rejected;
  }

  /** As the CLI's Recording::duration_s: the last sample's time (times start at 0). */
  get duration(): number {
    return this.samples[this.samples.length - 1]!.t;
  }

  /**
   * Pose at recording time t, s, as the CLI's Recording::pose_at: clamped to the first/last
   * sample outside their span. The live replay steps with sample(k·dt) after step k, exactly like
   * crates/chahan/src/replay.rs, so a live replay feeds the model the same poses as the CLI.
   */
  sample(t: number): Pose {
    return this.at(t, (x) => x);
  }

  /**
   * The tool's pose at recording time t (version 2 recordings), interpolated as `sample` does
   * the pan's (Recording::tool_pose_at), or null when the recording has no tool track.
   */
  sampleTool(t: number): Pose | null {
    return this.samples[0]!.tool ? this.at(t, (x) => x.tool!) : null;
  }

  /** One pose of the samples (`pick`: the pan's or the tool's) at time t, as Recording::pose_at. */
  private at(t: number, pick: (s: Sample) => Pose): Pose {
    const s = this.samples;
    if (this.cursor > 0 && s[this.cursor]!.t > t) this.cursor = 0; // rewound
    while (this.cursor + 1 < s.length && s[this.cursor + 1]!.t <= t) this.cursor++;
    const a = pick(s[this.cursor]!);
    // Exact samples (and the clamped ends) verbatim, like Recording::pose_at.
    if (t <= s[this.cursor]!.t || this.cursor === s.length - 1) return { p: [...a.p], q: [...a.q] };
    const next = s[this.cursor + 1]!;
    const b = pick(next);
    const u = (t - s[this.cursor]!.t) / (next.t - s[this.cursor]!.t);
    return { p: vecLerp(a.p, b.p, u), q: quatNlerp(a.q, b.q, u) };
  }

  /** Steps of 1/hz that cover the recording, as crates/chahan/src/replay.rs's `step_count`. */
  stepCount(hz: number): number {
    return Math.max(0, Math.ceil(this.duration * hz - 1e-9));
  }

  done(t: number): boolean {
    return t >= this.duration;
  }
}
