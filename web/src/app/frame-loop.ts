/**
 * One frame of the app (three.js WebXR example style: renderer.setAnimationLoop calls it):
 *   1. devices that must be polled (keyboard holds, gamepad, XR controller) write PanControl;
 *      what buttons and keys asked for since the last frame is applied (rebuilds, pours, heat);
 *   2. the frame's simulation steps (app/frame-steps.ts);
 *   3. the views copy the model's buffers into the GPU meshes; the HUD updates; render.
 * Event handlers only ever set state; this is where it is consumed.
 */
import type GUI from 'lil-gui';
import type * as THREE from 'three';
import type { PanControl } from '../input/pan-control';
import type { PanDriver } from '../input/pan-driver';
import { TOOL_NAMES, type ToolControl } from '../input/tool-control';
import type { AdaptiveQuality } from '../scene/quality';
import type { Stage } from '../scene/stage';
import type { ToolView } from '../scene/tool-mesh';
import { SIM_DT } from '../sim/stepper';
import type { StudyPanel } from '../study/panel';
import type { TossLessonPanel } from '../study/toss-lesson';
import type { Hud } from '../ui/hud';
import type { Settings } from '../ui/gui';
import type { Devices } from './devices';
import type { FrameSteps } from './frame-steps';
import type { GuideControl } from './guide-control';
import type { HeatControl } from './heat-control';
import { updateHud, type FrameStats } from './hud-control';
import type { LatticeLabels } from './lattice-labels';
import type { Layout } from './layout';
import type { LessonControl } from './lesson-control';
import { steppedPoints } from './off-main';
import type { Pours } from './pours';
import type { StepCalibration } from './step-calibration';
import type { Stepping } from './stepping';
import type { ToolAim } from './tool-aim';
import { updateViews, type World } from './world';
import type { WorldControl } from './world-control';

/** Held keys and sticks integrate time: a stalled frame integrates at most this much (s), so it cannot swing the pan to its limit in one go. */
const MAX_POLL_DT_S = 0.1;
/** The step-cost calibration waits this long after the page's start, ms (the page's loading would be measured). */
const CALIBRATION_AFTER_MS = 1500;
/** The study's plating line is read this often, ms. */
const PLATING_EVERY_MS = 250;
/** Rice in the held tool above this (m³) shows its marker as carrying. */
const CARRYING_M3 = 1e-7;

/** The app's parts a frame reads and drives. */
export interface FrameParts {
  readonly stage: Stage;
  readonly quality: AdaptiveQuality;
  readonly settings: Settings;
  readonly gui: GUI | null;
  readonly hud: Hud;
  readonly study: StudyPanel;
  readonly tossLesson: TossLessonPanel | undefined;
  readonly control: PanControl;
  readonly driver: PanDriver;
  readonly devices: Devices;
  readonly toolControl: ToolControl;
  readonly toolAim: ToolAim;
  readonly toolView: ToolView;
  readonly world: WorldControl;
  readonly worlds: readonly World[];
  readonly primary: World;
  readonly stepping: Stepping;
  readonly steps: FrameSteps;
  readonly pours: Pours;
  readonly heat: HeatControl;
  readonly guideControl: GuideControl;
  readonly lesson: LessonControl;
  readonly layout: Layout;
  readonly calibration: StepCalibration;
  readonly latticeLabels: LatticeLabels;
  applyQuality(): void;
  refreshPanel(): void;
}

/** What the frame keeps between frames. */
export class FrameState {
  /** The last frame's clock time, ms (-1: the next frame starts the clock again, dt = 0). */
  lastTime = -1;
  /** The WebGL context is lost: frames draw nothing until it is restored. */
  contextLost = false;
  readonly stats: FrameStats = { fps: 0, msPerStep: 0, simPerReal: 1 };
  /** What a button asked for that rebuilds the world, run at the start of the next frame. */
  readonly deferred: (() => void)[] = [];
  platingAt = -Infinity;
}

/** The frame at clock `time` (ms). */
export function runFrame(app: FrameParts, state: FrameState, time: number, xrFrame?: XRFrame): void {
  if (state.contextLost) return;
  const dt = state.lastTime < 0 ? 0 : (time - state.lastTime) / 1000;
  state.lastTime = time;
  const st = state.stats;
  if (dt > 0) st.fps += (1 / dt - st.fps) * Math.min(1, dt * 2);
  const presenting = app.stage.renderer.xr.isPresenting;
  if (!presenting && app.quality.frame(dt)) app.applyQuality();
  inputs(app, state, dt, presenting, xrFrame);
  const steps = app.steps.run(dt, time);
  if (!presenting && !app.calibration.done && time > CALIBRATION_AFTER_MS) app.calibration.frame(time);
  app.latticeLabels.update(app.gui, app.settings, app.worlds.length, time);
  if (dt > 0) st.simPerReal += ((steps * SIM_DT) / dt - st.simPerReal) * Math.min(1, dt / 2);
  draw(app, state, dt, time, presenting);
}

/** 1. The polled devices, then what buttons and keys asked for since the last frame. */
function inputs(app: FrameParts, state: FrameState, dt: number, presenting: boolean, xrFrame?: XRFrame): void {
  const renderer = app.stage.renderer;
  const xr = xrFrame && presenting ? { frame: xrFrame, ref: renderer.xr.getReferenceSpace() } : null;
  app.toolAim.update(app.primary, app.toolControl);
  app.devices.poll(Math.min(dt, MAX_POLL_DT_S), presenting ? null : { camera: app.stage.camera, simRoot: app.primary.simRoot as THREE.Object3D }, xr);
  if (xr && app.study.open) {
    const nudge = app.devices.studyNudge();
    if (nudge !== 0) app.study.nudgeScore(nudge);
  }
  for (const run of state.deferred.splice(0)) run();
  const replaying = app.stepping.replay !== null;
  app.pours.pourAll(app.worlds, replaying);
  app.heat.applyInputs(app.worlds, replaying, () => app.refreshPanel());
}

/** 3. The views (only when the model's buffers changed), the panels, the HUD, render. */
function draw(app: FrameParts, state: FrameState, dt: number, time: number, presenting: boolean): void {
  const { primary, worlds } = app;
  const v = primary.view;
  if (app.steps.offMain.viewsChanged(`${v.tintKind}|${v.heatView}|${app.quality.current.name}|${worlds.length}`)) updateViews(worlds, app.toolView);
  const held = primary.sim.tool();
  app.toolAim.place(app.toolView.contact, held.kind, held.pose, held.kind !== 0 && (primary.sim.volumes().tool ?? 0) > CARRYING_M3);
  app.heat.update(dt, worlds);
  if (!presenting) app.stage.controls.update();
  app.tossLesson?.update();
  const othersOpen = () => app.study.open || !!app.tossLesson?.open || app.lesson.panel.open;
  app.guideControl.update(time, { primary, driver: app.driver, control: app.control, toolControl: app.toolControl, othersOpen });
  app.lesson.panel.update(time);
  if (app.study.open && time - state.platingAt > PLATING_EVERY_MS) {
    state.platingAt = time;
    app.study.update();
  }
  const slowed = app.latticeLabels.slowedLine(steppedPoints(worlds), worlds.length, state.stats.simPerReal);
  updateHud(app.hud, worlds, app.stepping, app.control, state.stats, time, app.world.inRecordingScene, toolLine(app.toolControl, app.toolView), slowed);
  if (!presenting) app.layout.update(time, dt, worlds, app.stage);
  app.stage.render(presenting ? [primary.scene] : worlds.map((w) => w.scene));
}

/** The HUD's "holding" line: the tool in hand and what moves it ('' when none). */
function toolLine(t: ToolControl, view: ToolView): string {
  if (t.kind === 0) return '';
  const how = t.absolute ? 'VR' : t.input;
  const c = view.contact;
  const where = Number.isFinite(c.gapM) ? (c.touching ? ' · in the rice' : ` · ${(c.gapM * 100).toFixed(0)} cm above`) : '';
  return `${TOOL_NAMES[t.kind]} (${how})${where}`;
}
