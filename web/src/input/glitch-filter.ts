/**
 * Sensor glitch filter for absolute pose streams (XR grip, phone orientation, replayed files).
 *
 * Trackers drop out (NaN, zero quaternions) and jump (a lost controller re-appearing at the
 * origin, a magnetometer flip). Such samples must never reach the model: a 1 m jump in one
 * 8 ms step is a 120 m/s pan that would throw the rice across the kitchen. A bad sample is
 * replaced by the last good one. If the "jump" persists (the hand really is elsewhere now, e.g.
 * tracking recovered), after `reacquireSamples` mutually consistent samples the new place is
 * accepted; the PanDriver's slew limit then moves the pan there continuously.
 */
import type { Pose } from '../wasm/chahan';
import { clonePose, isFinitePose, quatAngle, quatNormalize, vecLen, vecSub } from '../math/pose';

export interface GlitchFilterOptions {
  /** Largest believable position change between samples, m. */
  maxJumpM: number;
  /** Largest believable rotation between samples, rad. */
  maxTurnRad: number;
  /** Consecutive consistent samples after which a persistent jump is accepted. */
  reacquireSamples: number;
}

export const DEFAULT_GLITCH: GlitchFilterOptions = {
  maxJumpM: 0.5,
  maxTurnRad: Math.PI / 2,
  reacquireSamples: 12,
};

export class PoseGlitchFilter {
  private last: Pose | null = null;
  private candidate: Pose | null = null;
  private candidateRun = 0;
  /** Samples rejected so far (shown in the HUD's debug line, asserted in tests). */
  rejected = 0;

  constructor(readonly options: GlitchFilterOptions = DEFAULT_GLITCH) {}

  reset(): void {
    this.last = null;
    this.candidate = null;
    this.candidateRun = 0;
  }

  /** Returns the pose to use: the sample if plausible, else the last good one (or null). */
  push(sample: Pose): Pose | null {
    if (!isFinitePose(sample) || Math.hypot(...sample.q) < 1e-6) {
      this.rejected++;
      return this.last ? clonePose(this.last) : null;
    }
    // Like the model's recording parser: quaternions within 1e-12 of unit are kept verbatim (so
    // a replay feeds the model the file's exact bits), others are normalised.
    const n = Math.sqrt(sample.q[0] ** 2 + sample.q[1] ** 2 + sample.q[2] ** 2 + sample.q[3] ** 2);
    const s: Pose = { p: [...sample.p], q: Math.abs(n - 1) <= 1e-12 ? [...sample.q] : quatNormalize(sample.q) };
    if (!this.last) {
      this.last = s;
      return clonePose(s);
    }
    if (this.plausible(this.last, s)) {
      this.last = s;
      this.candidate = null;
      this.candidateRun = 0;
      return clonePose(s);
    }
    this.rejected++;
    // A jump: hold, but track whether the stream settled somewhere new.
    if (this.candidate && this.plausible(this.candidate, s)) {
      this.candidateRun++;
    } else {
      this.candidateRun = 1;
    }
    this.candidate = s;
    if (this.candidateRun >= this.options.reacquireSamples) {
      this.last = s;
      this.candidate = null;
      this.candidateRun = 0;
      return clonePose(s);
    }
    return clonePose(this.last);
  }

  private plausible(a: Pose, b: Pose): boolean {
    return vecLen(vecSub(a.p, b.p)) <= this.options.maxJumpM && quatAngle(a.q, b.q) <= this.options.maxTurnRad;
  }
}

/** The same rule for a scalar stream (e.g. a phone's shake magnitude): NaN/∞ → last good. */
export class ScalarGlitchFilter {
  private last = 0;
  constructor(private readonly maxJump = Infinity) {}
  push(v: number): number {
    if (!Number.isFinite(v) || Math.abs(v - this.last) > this.maxJump) return this.last;
    this.last = v;
    return v;
  }
}
