/**
 * The application: the composition root. It makes the parts (the worlds, the devices, the
 * stepping, the panels), wires their events to asks, and runs the frame (app/frame-loop.ts:
 * polled devices and the asks, the frame's steps, the views and the HUD) from
 * renderer.setAnimationLoop. Event handlers (keys, pointer, phone sensors, buttons) only ever
 * set state. The jobs live in app/ (ARCHITECTURE.md lists them): the worlds' lifecycle
 * (world-control.ts, world.ts), the steps (frame-steps.ts, stepping.ts, off-main.ts), recording
 * and replay (recording-control.ts), the XR session (xr-session.ts), the HUD and the panels'
 * wiring (hud-control.ts), heat (heat-control.ts), pours (pours.ts), the guide and the panel
 * inside VR (guide-control.ts), the fried-rice lesson (lesson-control.ts).
 */
import type GUI from 'lil-gui';
import { Body, type ChahanModule } from './wasm/chahan';
import { StepCost } from './sim/realtime';
import { PanControl } from './input/pan-control';
import { PanDriver } from './input/pan-driver';
import { slideOnsetRad, type PourName } from './input/keyboard';
import type { ToolControl } from './input/tool-control';
import { defaultSettings, type Settings } from './ui/gui';
import { Hud } from './ui/hud';
import { ToolView } from './scene/tool-mesh';
import { Stage } from './scene/stage';
import { AdaptiveQuality } from './scene/quality';
import type { StudyPanel } from './study/panel';
import type { TossLessonPanel } from './study/toss-lesson';
import { platingReport, type PlatingReport } from './study/plating';
import { readParams, type World } from './app/world';
import { WorldControl } from './app/world-control';
import { watchContextLoss } from './app/context-loss';
import { debugState, xrGeometry, type DebugState } from './app/debug-hooks';
import { Devices } from './app/devices';
import { Stepping } from './app/stepping';
import { FrameSteps } from './app/frame-steps';
import { startReplay, toggleRecording } from './app/recording-control';
import { XrSession } from './app/xr-session';
import { buildButtons, buildSettingsPanel, buildStudyPanel } from './app/hud-control';
import { FrameState, runFrame } from './app/frame-loop';
import type { AppOptions } from './app/options';
import { HeatControl } from './app/heat-control';
import { Pours } from './app/pours';
import { GuideControl } from './app/guide-control';
import { LessonControl } from './app/lesson-control';
import { LatticeLabels } from './app/lattice-labels';
import { Layout } from './app/layout';
import { ToolAim } from './app/tool-aim';
import { StepCalibration } from './app/step-calibration';

export class App {
  readonly stage: Stage;
  readonly control = new PanControl();
  readonly driver = new PanDriver();
  readonly settings: Settings;
  /** Adaptive drawing quality (never the simulation's lattice). */
  readonly quality: AdaptiveQuality;
  readonly hud: Hud;
  readonly study: StudyPanel;
  /** The toss lesson (issue 9). */
  tossLesson: TossLessonPanel | undefined;
  gui: GUI | null = null;
  readonly stepping: Stepping;
  /** Heat (issue 19): the burner, the heat view, the sound and the steam. */
  readonly heat: HeatControl;
  /** Pours asked for by a key, the panel or the lesson (the frame pours them). */
  readonly pours: Pours;
  /** The fried-rice lesson (issue 21). */
  readonly lesson: LessonControl;
  /** The food framed clear of the panels (issue 22): each view's fit, re-measured a few times a second. */
  readonly layout = new Layout();
  /** The held tool's bounds, surface probe and contact marker (issue 22, item 7). */
  readonly toolAim = new ToolAim();
  /** The tool's mesh in the primary world. */
  readonly toolView = new ToolView();
  /** This machine's step cost (issue 22, item 6): which lattices step in real time here. */
  readonly stepCost = new StepCost();
  readonly calibration: StepCalibration;
  readonly latticeLabels: LatticeLabels;
  /** The worlds' lifecycle. */
  readonly world: WorldControl;
  readonly steps: FrameSteps;
  readonly devices: Devices;
  readonly guideControl: GuideControl;
  private readonly xrSession: XrSession;
  private readonly recordButton: HTMLButtonElement;
  private readonly frameState = new FrameState();
  /** ?speed=N, for replays the user starts (the lesson's sets its own). */
  private readonly urlSpeed: number;

  constructor(
    readonly module: ChahanModule,
    readonly opts: AppOptions,
    parent: HTMLElement,
  ) {
    this.stage = new Stage({ quality: opts.quality, canvasParent: parent, camera: opts.camera });
    this.quality = new AdaptiveQuality(opts.qualityStart ?? (opts.quality === 'low' ? 3 : 0));
    if (opts.qualityPinned) this.quality.pin(this.quality.level);
    this.settings = { ...defaultSettings(opts.qualityPinned ? this.quality.level : -1), ...opts.initial };
    this.world = new WorldControl(this.worldHost(), parent);
    this.hud = new Hud(parent);
    this.guideControl = new GuideControl(parent, module, this.stage.renderer);
    // In the body, beside lil-gui's root: #app (position: fixed) is a stacking context below it.
    this.study = buildStudyPanel(this, document.body, (v) => this.guideControl.mirrorStudy(v));
    this.devices = new Devices(this.control, this.stage.renderer.domElement);
    this.pours = new Pours(module);
    this.devices.xr.onSecondary = () => this.world.resetRice();
    this.devices.keyboard.onRefill = () => this.world.resetRice();
    this.devices.keyboard.onPour = (name) => this.requestPour(name);
    this.devices.xr.onPrimary = () => this.study.primary();
    this.stepping = new Stepping(this);
    this.steps = new FrameSteps(this, module, this.stepCost, this.frameState.stats, opts);
    this.calibration = new StepCalibration(module, this.stepCost);
    this.latticeLabels = new LatticeLabels(this.stepCost);
    this.heat = new HeatControl(window);
    // In the HUD, under its figures: never over the controls help or the buttons (issue 22).
    this.hud.root.append(this.heat.legend);
    this.urlSpeed = this.replaySpeed = Math.max(0, Math.floor(opts.replaySpeed ?? 0));
    this.rebuild();
    readParams(this.primary.sim, this.settings);
    this.followFriction();
    this.gui = buildSettingsPanel(this);
    const buttons = buildButtons({ hud: this.hud, control: this.control, phone: this.devices.phone, study: this.study, toggleVR: () => void this.xrSession.toggle(), toggleRecording: () => (this.recordButton.textContent = toggleRecording(this)), startReplay: (text, name) => this.startReplay(text, name) });
    this.recordButton = buttons.record;
    this.tossLesson = buttons.tossLesson;
    this.lesson = new LessonControl(this, this.hud, opts);
    this.hud.guideButton.addEventListener('click', () => this.guideControl.guide.toggle());
    const fs = this.frameState;
    const backToDesktop = () => ((fs.lastTime = -1), this.stage.resize());
    this.xrSession = new XrSession(this.stage.renderer, buttons.vr, { xr: this.devices.xr, control: this.control, driver: this.driver, toolControl: this.toolControl, backToDesktop });
    watchContextLoss(this.stage.renderer.domElement, { lost: () => (fs.contextLost = true), restored: () => ((fs.contextLost = false), (fs.lastTime = -1)) });
    this.stage.renderer.setAnimationLoop((t, frame) => runFrame(this, fs, t, frame));
  }

  /** What the worlds' lifecycle asks of the rest of the App. */
  private worldHost(): ConstructorParameters<typeof WorldControl>[0] {
    return {
      settings: this.settings,
      stage: this.stage,
      quality: this.quality,
      burnerW: () => this.heat.burnerW,
      offMainWanted: (s) => this.steps.offMain.wanted(s),
      beginWorlds: (offMain) => this.steps.offMain.begin(offMain, this.module),
      worldsBuilt: (worlds) => {
        this.heat.worldsBuilt(worlds);
        this.guideControl.worldsBuilt(worlds[0]!);
        worlds[0]!.simRoot.add(this.toolView.root, this.toolView.contact.root);
      },
      applyParams: () => this.applyParams(),
      afterReset: () => this.afterReset(),
      showError: (m) => this.hud.showError(m),
      refreshPanel: () => this.refreshPanel(),
    };
  }

  get worlds(): World[] {
    return this.world.worlds;
  }
  get primary(): World {
    return this.worlds[0]!;
  }

  /** The last replay that ran to its end (e2e tests compare it with the model's own replay). */
  get lastReplay(): Stepping['lastReplay'] {
    return this.stepping.lastReplay;
  }

  /** Simulation steps per frame while a replay runs (0: real time); ?speed=N, the lesson's replays, scripts/lesson-shots.mjs. */
  get replaySpeed(): number {
    return this.steps.replaySpeed;
  }
  set replaySpeed(n: number) {
    this.steps.replaySpeed = n;
  }

  /** Re-creates the simulation(s) for the current settings (lattice, model, compare...). */
  rebuild(): void {
    this.world.rebuild();
  }
  /** Fresh rice, the pan levelled; in the user's scene again when a recording's was running. */
  resetRice(): void {
    this.world.resetRice();
  }
  /** A replay ended: the settings are the user's again (app/stepping.ts). */
  replayFinished(): void {
    this.world.replayFinished();
  }

  applyParams(): void {
    this.hud.showError(this.world.applyParams());
    this.followFriction();
  }
  /** Adaptive quality's level to the renderer and every world (also e2e/27-pour-sheet). */
  applyQuality(): void {
    this.world.applyQuality();
  }
  applyShadows(): void {
    this.world.applyShadows();
  }
  /** The "colour rice by egg share" view: every world tints by the egg (or not). */
  retint(): void {
    for (const w of this.worlds) w.view.tintKind = this.tintKind();
  }

  /** The keyboard's tilt slows at the model's own friction angle (atan μs, read from the model). */
  private followFriction(): void {
    this.devices.keyboard.slideOnsetRad = slideOnsetRad(this.settings.muStatic);
  }

  /** For app/stepping.ts: the second hand's tool, and where a refused step is reported. */
  get toolControl(): ToolControl {
    return this.devices.toolControl;
  }
  showError(message: string): void {
    this.hud.showError(message);
  }
  /** After every step (app/frame-steps.ts): the guide notes what a toss put in the air. */
  afterStep(): void {
    this.guideControl.noteTossed(this.primary);
  }
  /** Runs `run` at the start of the next frame (the lesson's buttons). */
  defer(run: () => void): void {
    this.frameState.deferred.push(run);
  }

  /** Redraws the settings panel's values (after the app changed them). */
  refreshPanel(): void {
    this.gui?.controllersRecursive().forEach((c) => c.updateDisplay());
  }

  /** Fresh rice: the steps start again from rest, the views drawn anew. */
  private afterReset(): void {
    this.steps.restart();
    for (const w of this.worlds) {
      w.view.tintKind = this.tintKind();
      w.view.update();
    }
  }

  /** Asks for a pour of `name` into the pan (an event handler's part: the frame pours it). */
  requestPour(name: PourName): void {
    this.pours.request(name);
  }

  /** The kind the "colour rice by egg share" view tints by, or null. */
  private tintKind(): number | null {
    return this.settings.tintByEgg ? this.module.ingredientKind('egg') : null;
  }

  startReplay(text: string, name: string): void {
    this.replaySpeed = this.urlSpeed; // the lesson's replay sets its own after this
    startReplay(this, text, name);
  }
  stopReplay(): void {
    this.stepping.stopReplay();
  }

  // Test and automation hooks (window.__chahan; also handy in the console).

  /** The plating lesson's measure (issue 10) from the plate heap's rice heights (also for e2e/15-plating-pile-height). */
  platingNow(): PlatingReport {
    const sim = this.primary.sim;
    return platingReport(sim.volumes(), sim.body(Body.Plate).height, sim.shape(Body.Plate).cellAreaM2);
  }
  /** Whether the worlds are stepped by the worker (e2e/27-big-lattice). */
  get steppedOffMainThread(): boolean {
    return this.steps.offMain.active;
  }
  /** Where the held tool's marker is (e2e/26-tool-aim). */
  toolContact(): { visible: boolean; gapM: number; touching: boolean; offset: number[]; kind: number } {
    const c = this.toolView.contact;
    return { visible: c.root.visible, gapM: c.gapM, touching: c.touching, offset: [...this.toolControl.offset], kind: this.toolControl.kind };
  }
  /** The text the panel inside VR shows ('' when hidden). */
  vrPanelText(): string {
    return this.guideControl.panelText();
  }
  /** Where each view draws its pan and plate now, and whether the framing has settled (e2e/24-layout). */
  foodBounds(): { settled: boolean; views: ReturnType<Layout['screenBounds']> } {
    return { settled: this.layout.settled, views: this.layout.screenBounds(this.worlds, this.stage) };
  }
  debugState(): DebugState {
    return debugState({ primary: this.primary, driver: this.driver, control: this.control, devices: this.devices, stepping: this.stepping, presenting: this.stage.renderer.xr.isPresenting });
  }
  xrGeometry(): ReturnType<typeof xrGeometry> {
    return xrGeometry();
  }
}
