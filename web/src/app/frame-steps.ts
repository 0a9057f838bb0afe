/**
 * A frame's simulation steps: the fixed stepper's (real time, capped per frame), ?speed=N's N
 * while a replay runs, or, for an offline lattice, the worker's batch (app/off-main.ts). Each
 * step goes through app/stepping.ts; the step time feeds the HUD and this machine's step cost.
 */
import type { ChahanModule } from '../wasm/chahan';
import { FixedStepper, MAX_SUBSTEPS, SIM_DT, STEP_BUDGET_MS } from '../sim/stepper';
import type { StepCost } from '../sim/realtime';
import type { PanDriver } from '../input/pan-driver';
import { PAN_REST_POSITION, type PanControl } from '../input/pan-control';
import { airTop, type TossLessonPanel } from '../study/toss-lesson';
import type { FrameStats } from './hud-control';
import { OffMainStepping, steppedPoints, type OffMainHost } from './off-main';
import type { Stepping } from './stepping';
import type { World } from './world';

/** What the steps need of the App. */
export interface FrameStepsHost {
  readonly worlds: readonly World[];
  readonly primary: World;
  readonly stepping: Stepping;
  readonly driver: PanDriver;
  readonly control: PanControl;
  readonly tossLesson: TossLessonPanel | undefined;
  showError(message: string): void;
  /** After every step made here, and each batch of the worker's: the guide notes what is in the air. */
  afterStep(): void;
}

export class FrameSteps {
  readonly stepper: FixedStepper;
  readonly offMain: OffMainStepping;
  /** Simulation steps per frame while a replay runs (0: real time, the fixed stepper); ?speed=N. */
  replaySpeed = 0;

  constructor(
    private readonly host: FrameStepsHost,
    module: ChahanModule,
    private readonly stepCost: StepCost,
    private readonly stats: FrameStats,
    limits: { maxSubsteps?: number; stepBudgetMs?: number },
  ) {
    this.stepper = new FixedStepper(SIM_DT, limits.maxSubsteps ?? MAX_SUBSTEPS, limits.stepBudgetMs ?? STEP_BUDGET_MS);
    this.offMain = new OffMainStepping(module, stepCost);
  }

  /**
   * Fresh rice: no replay, no error, the pan level at rest and held by no device, the stepper's
   * clock reset. A toss in progress or asked for belongs to the last simulation: a new lattice
   * starts at rest (issue 22: switching back from 100k points began with 486 mL in the air).
   */
  restart(): void {
    const { stepping, control, driver } = this.host;
    stepping.stopReplay();
    control.level();
    control.setAbsolute(null, 'none');
    driver.snapTo({ p: [...PAN_REST_POSITION], q: [0, 0, 0, 1] });
    driver.cancelToss();
    control.tossRequests = 0;
    this.stepper.reset();
    stepping.error = null;
  }

  /** The frame's steps for `dt` s of wall time at clock `time` (ms); returns how many ran (or were sent). */
  run(dt: number, time: number): number {
    if (this.offMain.active) return this.offMain.step(this.offMainHost(), dt, time);
    const host = this.host;
    const t0 = performance.now();
    let steps = 0;
    if (host.stepping.replay && this.replaySpeed > 0) {
      host.driver.beginFrame(this.replaySpeed);
      while (steps < this.replaySpeed && host.stepping.replay && !host.stepping.error) {
        host.stepping.step(SIM_DT);
        host.afterStep();
        steps++;
      }
      this.stepper.reset();
    } else {
      host.driver.beginFrame(this.stepper.stepsFor(dt));
      steps = this.stepper.advance(dt, (h) => {
        host.stepping.step(h);
        host.afterStep();
      }).steps;
    }
    if (steps > 0) {
      const ms = (performance.now() - t0) / steps;
      this.stats.msPerStep += (ms - this.stats.msPerStep) * 0.1;
      this.stepCost.observe(steppedPoints(host.worlds), ms, time);
    }
    return steps;
  }

  /** What the worker's stepping needs; a batch's arrival is looked at as steps here are. */
  private offMainHost(): OffMainHost {
    const host = this.host;
    return {
      worlds: host.worlds,
      stepping: host.stepping,
      driver: host.driver,
      stepCost: this.stepCost,
      maxSubsteps: this.stepper.maxSubsteps,
      showError: (m) => host.showError(m),
      batchArrived: (stepMs) => {
        if (stepMs !== null) this.stats.msPerStep += (stepMs - this.stats.msPerStep) * 0.5;
        host.afterStep();
        const lesson = host.tossLesson?.lesson;
        if (!lesson) return;
        const sim = host.primary.sim;
        const air = sim.airborne();
        lesson.feed(sim.time(), sim.volumes(), airTop(air.data, air.count, host.driver.current().p[1]));
      },
    };
  }
}
