/**
 * Lattices stepped off the main thread (issue 22, item 6): a lattice this machine cannot step in
 * real time is stepped by a Web Worker with its own `chahan.wasm` (sim/remote.ts). The page makes
 * the same calls through the stepping as always; they are queued to the worker, which runs a
 * batch and sends back a snapshot of the model's buffers that the views draw. The simulation
 * then runs in slow motion at the worker's pace, the page at its own.
 */
import { Body, type ChahanModule } from '../wasm/chahan';
import { MAX_FRAME_DT, SIM_DT } from '../sim/stepper';
import { RemoteHost } from '../sim/remote';
import type { StepCost } from '../sim/realtime';
import { workerLink } from '../sim/worker-link';
import { latticePreset } from '../sim/presets';
import type { PanDriver } from '../input/pan-driver';
import type { Settings } from '../ui/gui';
import { toast } from '../ui/messages';
import type { Stepping } from './stepping';
import type { World } from './world';

/**
 * Lattices stepped off the main thread: those the settings mark offline, never one under
 * OFF_MAIN_MIN_POINTS (the rings keep their path), and before any step was measured those of
 * OFF_MAIN_UNMEASURED_POINTS and more (?lattice=square-100k at start).
 */
export const OFF_MAIN_MIN_POINTS = 5000;
export const OFF_MAIN_UNMEASURED_POINTS = 20000;
/** A batch for the worker: about this much of its time (ms, from its last step time), 1 step at least. */
const OFF_MAIN_BATCH_MS = 100;
/**
 * On a machine of two cores or fewer, the worker rests twice as long as its last batch took
 * before the next one: stepping without a pause it took one core of two, and software rendering
 * (which draws on the CPU) drew a frame in 1.5–2 s instead of 0.4 s.
 */
const OFF_MAIN_REST_SHARE = typeof navigator !== 'undefined' && (navigator.hardwareConcurrency || 1) <= 2 ? 2 : 0;

/** What a refused call on the worker's simulation is called in its toast. */
const CALL_NAMES: Record<string, string> = { pourIngredient: 'the pour', layIngredient: 'the ingredient', setParam: 'the setting', setBurner: 'the burner', setTool: 'the tool', setToolPose: 'the tool', enableHeat: 'the heat', reset: 'the refill', heapMound: 'the refill' };

/** What the worker's stepping reads and drives (the App). */
export interface OffMainHost {
  readonly worlds: readonly World[];
  readonly stepping: Stepping;
  readonly driver: PanDriver;
  readonly stepCost: StepCost;
  readonly maxSubsteps: number;
  showError(message: string): void;
  /** A snapshot came back: its step time (ms a step) for the HUD, and the frame's looks at it (the guide, the toss lesson). */
  batchArrived(stepMs: number | null): void;
}

/** Lattice points stepped per step (both worlds side by side). */
export function steppedPoints(worlds: readonly World[]): number {
  return worlds.reduce((n, w) => n + w.sim.latticeLen(Body.Pan), 0);
}

export class OffMainStepping {
  /** The worker (null without Worker support). */
  private readonly remote: RemoteHost | null;
  /** Whether the worlds are the worker's. */
  private on = false;
  /** Simulated time owed to the worker's worlds, s (at most one batch). */
  private owedS = 0;
  /** No batch is sent before this clock time (ms): the worker's rest (OFF_MAIN_REST_SHARE). */
  private restUntil = -Infinity;
  private viewsKey = '';

  constructor(module: ChahanModule, private readonly stepCost: StepCost) {
    this.remote = typeof Worker === 'function' ? new RemoteHost(module, workerLink(new URL('chahan.wasm', document.baseURI))) : null;
  }

  /** Whether the worlds are stepped by the worker. */
  get active(): boolean {
    return this.on;
  }

  /** Whether the settings' lattice would be stepped by the worker (see OFF_MAIN_MIN_POINTS). */
  wanted(s: Settings): boolean {
    if (!this.remote) return false;
    const preset = latticePreset(s.lattice);
    if (preset.points < OFF_MAIN_MIN_POINTS) return false;
    const points = preset.points * (s.compare ? 2 : 1);
    return this.stepCost.measured ? !this.stepCost.realTime(points) : points >= OFF_MAIN_UNMEASURED_POINTS;
  }

  /**
   * New worlds: the worker's last ones are dropped, mid-step or not (a new lattice never waits
   * for the last one's step). Returns what to create the worlds with: the worker, or `module`.
   */
  begin(offMain: boolean, module: ChahanModule): Pick<ChahanModule, 'createSim'> {
    this.remote?.begin();
    this.on = offMain && this.remote !== null;
    this.owedS = 0;
    this.restUntil = -Infinity;
    this.viewsKey = '';
    return this.on ? this.remote! : module;
  }

  /**
   * The frame's steps: the snapshot of the worker's last batch installed (what the views draw),
   * then, if it is idle, the steps owed since (at most a batch of about OFF_MAIN_BATCH_MS of its
   * time) made through the stepping as always and sent. While a batch is in flight the frame only
   * draws and reads input. Returns the steps sent.
   */
  step(host: OffMainHost, dt: number, time: number): number {
    const remote = this.remote!;
    const got = remote.take();
    if (got) {
      for (const e of got.errors) {
        if (e.m === 'step' || e.m === 'worker') {
          host.stepping.error = e.message;
          host.showError(`Simulation stopped: ${e.message}`);
        } else toast(`The model refused ${CALL_NAMES[e.m] ?? e.m}: ${e.message}`, 5000);
      }
      if (got.steps > 0) {
        this.restUntil = time + OFF_MAIN_REST_SHARE * got.steps * got.stepMs;
        this.stepCost.observe(steppedPoints(host.worlds), got.stepMs, time);
      }
      host.batchArrived(got.steps > 0 ? got.stepMs : null);
    }
    // Before the worker's first batch, the step cost measured here (one step if none was).
    const stepMs = Number.isFinite(remote.stepMs) ? remote.stepMs : this.stepCost.estimateMs(steppedPoints(host.worlds));
    const batch = Number.isFinite(stepMs) ? Math.max(1, Math.min(host.maxSubsteps, Math.floor(OFF_MAIN_BATCH_MS / Math.max(stepMs, 1e-3)))) : 1;
    this.owedS = Math.min(this.owedS + Math.min(dt, MAX_FRAME_DT), batch * SIM_DT);
    if (remote.busy || host.stepping.error || time < this.restUntil) return 0;
    const n = Math.min(batch, Math.floor((this.owedS + 1e-9) / SIM_DT));
    if (n <= 0) return 0;
    host.driver.beginFrame(n);
    for (let k = 0; k < n && !host.stepping.error; k++) host.stepping.step(SIM_DT);
    this.owedS -= n * SIM_DT;
    remote.flush();
    return n;
  }

  /**
   * Whether the views must copy the model's buffers again: always for worlds stepped here; for
   * the worker's, only after a new snapshot or a change in how they are drawn (`drawing`: a frame
   * without one draws the same state; 10⁵ points copied and uploaded for nothing cost the page's
   * frames).
   */
  viewsChanged(drawing: string): boolean {
    if (!this.on) return true;
    const key = `${this.remote!.installed}|${drawing}`;
    if (key === this.viewsKey) return false;
    this.viewsKey = key;
    return true;
  }
}
