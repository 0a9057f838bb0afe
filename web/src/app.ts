/**
 * The application: wires the model, the scene, the devices and the UI together.
 *
 * Frame structure (three.js WebXR example style, renderer.setAnimationLoop):
 *   1. devices that must be polled (keyboard holds, gamepad, XR controller) write PanControl;
 *   2. the fixed stepper runs 0..N simulation steps; each step asks the PanDriver for the pose
 *      (or the replayed recording), feeds it to the model, and records it when recording;
 *   3. the views copy the model's buffers into the GPU meshes; the HUD updates; render.
 * Event handlers (keys, pointer, phone sensors) only ever set state.
 */
import * as THREE from 'three';
import type GUI from 'lil-gui';
import { Body, type ChahanModule, type ChahanSim, type ModelRecording, type Pose, Param, type Volumes } from './wasm/chahan';
import { Container, findModel, Model } from './wasm/abi';
import { DEFAULT_LATTICE, LATTICE_PRESETS, latticePreset } from './sim/presets';
import { FixedStepper, MAX_SUBSTEPS, SIM_DT, STEP_BUDGET_MS } from './sim/stepper';
import { PanControl, PAN_REST_POSITION } from './input/pan-control';
import { PanDriver } from './input/pan-driver';
import { KeyboardInput } from './input/keyboard';
import { PointerInput } from './input/pointer';
import { GamepadInput } from './input/gamepad';
import { PhoneInput } from './input/phone';
import { HANDLE_OFFSET, XRInput } from './input/xr';
import { WiimoteInput } from './input/wiimote';
import { Recorder } from './recording/recorder';
import { settingsFromScene } from './recording/scene';
import { buildKitchen, makeEnvironment, makeKitchenTextures, type KitchenTextures } from './scene/kitchen';
import { SimView } from './scene/sim-view';
import { ToolView } from './scene/tool-mesh';
import { ToolControl, type ToolKindCode } from './input/tool-control';
import { aimOnFloor, ToolPointer } from './input/tool-pointer';
import { ToolGamepad } from './input/tool-gamepad';
import { makeRiceTextures, type RiceTextures } from './scene/textures';
import { SIM_ROOT_IN_ROOM, Stage, type Quality } from './scene/stage';
import { buildGui, type Settings } from './ui/gui';
import { AdaptiveQuality, describeLevel } from './scene/quality';
import { Hud } from './ui/hud';
import { attachRecordingSources } from './ui/recording-sources';
import { download, h } from './ui/dom';
import { showFatal, toast } from './ui/messages';
import { StudyPanel, type StudyMirror } from './study/panel';
import { VrPanel } from './study/vr-panel';
import { TossLessonPanel, airTop } from './study/toss-lesson';
import { platingReport, type PlatingReport } from './study/plating';

/** The serving starts as a mound this wide (m), as fried rice just tipped into the pan. */
const MOUND_RADIUS_M = 0.1;
/** Metalness of the pan's steel on quality rungs without the environment map: a full metal lit
 * only by the hemisphere and key lights draws black; 0.4 keeps it reading as grey steel. */
const NO_ENVIRONMENT_METALNESS = 0.4;

export interface AppOptions {
  quality: Quality;
  camera?: number[];
  /** Cap on simulation steps per rendered frame (default MAX_SUBSTEPS). */
  maxSubsteps?: number;
  /** Wall-clock budget for one frame's steps, ms (default STEP_BUDGET_MS). */
  stepBudgetMs?: number;
  /** Adaptive quality's first level (0 = best), and whether it stays there (?level=N pins). */
  qualityStart?: number;
  qualityPinned?: boolean;
  /** Initial settings from the URL (?lattice=ring-21&model=lattice-only&compare=1). */
  initial?: Partial<Settings>;
}

interface World {
  scene: THREE.Scene;
  simRoot: THREE.Group;
  sim: ChahanSim;
  view: SimView;
  label: string;
}

const BACKGROUND = new THREE.Color(0xcfc6b8);

export class App {
  readonly stage: Stage;
  private readonly riceTex: RiceTextures;
  private readonly kitchenTex: KitchenTextures;
  private readonly env: THREE.Texture;
  private worlds: World[] = [];
  readonly control = new PanControl();
  readonly driver = new PanDriver();
  private readonly stepper: FixedStepper;
  private readonly keyboard = new KeyboardInput();
  /** The second hand's tool (keys T, C/V, F/G, Z/X, B/N) and its mesh in the primary world. */
  private readonly toolControl = new ToolControl();
  private readonly toolView = new ToolView();
  /** Mouse tool mode (pointer over the rice moves the held tool) and the gamepad's tool buttons. */
  private readonly toolPointer = new ToolPointer(this.toolControl);
  private readonly toolGamepad = new ToolGamepad();
  private readonly pointer: PointerInput;
  private readonly gamepad = new GamepadInput();
  private readonly phone: PhoneInput;
  private readonly xr = new XRInput();
  private readonly hud: Hud;
  private readonly study: StudyPanel;
  /** The toss lesson (issue 9). */
  private tossLesson!: TossLessonPanel;
  private readonly vrPanel = new VrPanel();
  private readonly labels: HTMLElement;
  readonly settings: Settings;
  private recorder: Recorder | null = null;
  /**
   * The replay in progress: the recording the model holds, the steps taken (`k`: the pose after
   * step k is poseAt(k·dt), as in replay.rs) and to take, and its tool (0: none).
   */
  private player: { recording: ModelRecording; k: number; steps: number; name: string; tool: ToolKindCode } | null = null;
  private gui: GUI | null = null;
  /** The last replay that ran to its end: its name, steps and the volumes after its last step. */
  lastReplay: { name: string; steps: number; volumes: Volumes } | null = null;
  private lastTime = -1;
  private fps = 0;
  private msPerStep = 0;
  /** Simulated seconds per real second, smoothed over ~2 s (1 = the machine keeps up). */
  private simPerReal = 1;
  private stepError: string | null = null;
  private recordButton!: HTMLButtonElement;
  private vrButton!: HTMLButtonElement;
  private contextLost = false;
  private stickLatch = 0;
  private platingAt = -Infinity;
  /** Adaptive drawing quality (never the simulation's lattice). */
  readonly quality: AdaptiveQuality;

  constructor(
    readonly module: ChahanModule,
    readonly opts: AppOptions,
    parent: HTMLElement,
  ) {
    this.stepper = new FixedStepper(SIM_DT, opts.maxSubsteps ?? MAX_SUBSTEPS, opts.stepBudgetMs ?? STEP_BUDGET_MS);
    this.stage = new Stage({ quality: opts.quality, canvasParent: parent, camera: opts.camera });
    this.quality = new AdaptiveQuality(opts.qualityStart ?? (opts.quality === 'low' ? 3 : 0));
    if (opts.qualityPinned) this.quality.pin(this.quality.level);
    const low = opts.quality === 'low';
    this.riceTex = makeRiceTextures(low ? 512 : 1024);
    this.kitchenTex = makeKitchenTextures();
    this.env = makeEnvironment(this.stage.renderer);
    this.settings = {
      lattice: DEFAULT_LATTICE,
      model: 'thesis',
      container: Container.RoundPan,
      compare: false,
      reposeDeg: Number.NaN,
      muStatic: Number.NaN,
      muKinetic: Number.NaN,
      seed: 1,
      riceML: 800, // the model's default (SimConfig::default)
      shadows: true,
      qualityPin: opts.qualityPinned ? this.quality.level : -1,
      qualityChosen: '',
      ...opts.initial,
    };
    this.labels = h('div', { id: 'labels' });
    parent.append(this.labels);
    this.hud = new Hud(parent);
    this.study = new StudyPanel(parent, {
      startCondition: (model) => {
        this.settings.model = model;
        this.settings.compare = false;
        this.rebuild();
      },
      resetRice: () => this.resetRice(),
      volumes: () => this.primary.sim.volumes(),
      plating: () => this.platingNow(),
      context: () => ({
        lattice: latticePreset(this.settings.lattice).label,
        latticePoints: this.primary.sim.latticeLen(Body.Pan),
        device: this.control.lastDevice,
      }),
      mirror: (v: StudyMirror | null) => this.vrPanel.show(v),
    });
    this.pointer = new PointerInput(this.control);
    this.toolPointer.attach(this.stage.renderer.domElement); // before the pan's drag: it captures first
    this.pointer.attach(this.stage.renderer.domElement);
    this.keyboard.attach(window);
    this.toolControl.attach(window);
    this.xr.onToolCycle = () => this.toolControl.cycle();
    this.phone = new PhoneInput(this.control, () => screen.orientation?.angle ?? 0);
    this.xr.onSecondary = () => this.resetRice();
    this.xr.onPrimary = () => this.study.primary();
    this.rebuild();
    this.readDefaultParams();
    this.gui = buildGui(this.settings, {
      rebuild: () => this.rebuild(),
      params: () => this.applyParams(),
      reset: () => this.resetRice(),
      shadows: () => this.applyShadows(),
      quality: () => {
        const pin = this.settings.qualityPin ?? -1;
        this.quality.pin(pin >= 0 ? pin : null);
        this.applyQuality();
      },
    });
    this.buildButtons();
    this.setupContextLoss();
    this.stage.renderer.setAnimationLoop((t, frame) => this.frame(t, frame));
  }

  get primary(): World {
    return this.worlds[0]!;
  }

  // ---- simulation lifecycle -------------------------------------------------------------

  private createWorld(model: Model, label: string): World {
    const preset = latticePreset(this.settings.lattice);
    const sim = this.module.createSim({
      container: this.settings.container as Container,
      latticeKind: preset.kind,
      latticeParam: preset.param,
      model,
      seed: this.settings.seed,
      volumeM3: this.settings.riceML / 1e6, // mL → m³, correctly rounded (800 × 1e-6 is not 0.0008)
    });
    sim.heapMound(MOUND_RADIUS_M);
    const scene = new THREE.Scene();
    scene.background = BACKGROUND;
    scene.environment = this.env;
    scene.environmentIntensity = 0.55;
    const simRoot = new THREE.Group();
    simRoot.name = 'sim-root';
    simRoot.position.fromArray(SIM_ROOT_IN_ROOM.p);
    simRoot.quaternion.fromArray(SIM_ROOT_IN_ROOM.q);
    scene.add(simRoot);
    const kitchen = buildKitchen(this.kitchenTex, { shadowMapSize: this.stage.shadowMapSize, counterHeight: SIM_ROOT_IN_ROOM.p[1] });
    simRoot.add(kitchen.group);
    const high = this.opts.quality === 'high';
    const view = new SimView(sim, this.riceTex, { grainShadows: high, lowPoly: !high });
    simRoot.add(view.root);
    return { scene, simRoot, sim, view, label };
  }

  private signature = '';

  /** Re-creates the simulation(s) for the current settings (lattice, model, compare...). */
  rebuild(): void {
    const s = this.settings;
    const signature = JSON.stringify([s.lattice, s.model, s.container, s.compare, s.riceML, s.seed]);
    if (signature === this.signature && this.worlds.length > 0) {
      this.resetRice(); // nothing structural changed: fresh rice is enough (and much cheaper)
      return;
    }
    this.signature = signature;
    for (const w of this.worlds) this.disposeWorld(w);
    this.worlds = [];
    const model = findModel({ label: this.settings.model })?.code ?? Model.Thesis;
    const name = (code: Model) => findModel({ code })!.name;
    try {
      this.worlds.push(this.createWorld(model, name(model)));
      if (this.settings.compare) {
        const other = model === Model.LatticeOnly ? Model.Thesis : Model.LatticeOnly;
        this.worlds.push(this.createWorld(other, name(other)));
      }
    } catch (e) {
      this.hud.showError(`Could not create the simulation: ${(e as Error).message}`);
      if (this.worlds.length === 0) {
        // Fall back to the defaults so the page keeps working.
        this.settings.lattice = DEFAULT_LATTICE;
        this.worlds.push(this.createWorld(Model.Thesis, name(Model.Thesis)));
      }
    }
    this.worlds[0]!.scene.add(this.vrPanel.mesh);
    this.vrPanel.mesh.position.set(SIM_ROOT_IN_ROOM.p[0] + 0.1, SIM_ROOT_IN_ROOM.p[1] + 0.55, SIM_ROOT_IN_ROOM.p[2] - 0.4);
    this.worlds[0]!.simRoot.add(this.toolView.root);
    if (!Number.isNaN(this.settings.reposeDeg)) this.applyParams();
    this.applyQuality();
    this.afterReset();
    this.labels.replaceChildren(...(this.worlds.length > 1 ? this.worlds.map((w) => h('div', { class: 'label' }, w.label)) : []));
  }

  /** Frees a world's model and GPU resources (the shared textures and environment stay). */
  private disposeWorld(w: World): void {
    w.view.dispose();
    w.sim.free();
    const shared = new Set<THREE.Texture>([this.riceTex.map, this.riceTex.bump, this.kitchenTex.wood, this.kitchenTex.tile, this.env]);
    w.scene.traverse((o) => {
      const m = o as THREE.Mesh;
      if (!m.isMesh) return;
      m.geometry?.dispose();
      for (const mat of Array.isArray(m.material) ? m.material : [m.material]) {
        const map = (mat as THREE.MeshStandardMaterial).map;
        if (map && !shared.has(map)) map.dispose();
        mat.dispose();
      }
    });
    w.scene.traverse((o) => {
      const l = o as THREE.DirectionalLight;
      if (l.isDirectionalLight) l.shadow.dispose();
    });
  }

  private readDefaultParams(): void {
    const sim = this.primary.sim;
    this.settings.reposeDeg = sim.getParam(Param.ReposeAngleDeg);
    this.settings.muStatic = sim.getParam(Param.MuStatic);
    this.settings.muKinetic = sim.getParam(Param.MuKinetic);
  }

  private applyParams(): void {
    this.hud.showError('');
    for (const w of this.worlds) {
      try {
        w.sim.setParam(Param.ReposeAngleDeg, this.settings.reposeDeg);
        w.sim.setParam(Param.MuStatic, this.settings.muStatic);
        w.sim.setParam(Param.MuKinetic, this.settings.muKinetic);
      } catch (e) {
        this.hud.showError((e as Error).message);
      }
    }
    // The model may adjust one value to keep them consistent (μk ≤ μs): show what it uses.
    this.readDefaultParams();
  }

  /** Applies adaptive quality's current level to the renderer and every world's drawing. */
  private applyQuality(): void {
    const l = this.quality.current;
    const r = this.stage.renderer;
    if (!r.xr.isPresenting) r.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2) * l.pixelScale);
    for (const w of this.worlds) {
      w.view.setDetail(l.grainShare, l.grainShadows && this.opts.quality === 'high');
      w.scene.environment = l.environment ? this.env : null;
      w.scene.traverse((o) => {
        const m = (o as THREE.Mesh).material as THREE.MeshPhysicalMaterial | undefined;
        if (!m || Array.isArray(m) || !m.isMeshPhysicalMaterial) return;
        // The material's own values are kept in userData and come back on a higher rung.
        const own = (m.userData.chahanOwn ??= { clearcoat: m.clearcoat, anisotropy: m.anisotropy, metalness: m.metalness }) as { clearcoat: number; anisotropy: number; metalness: number };
        const clearcoat = l.simpleMaterials ? 0 : own.clearcoat;
        const anisotropy = l.simpleMaterials ? 0 : own.anisotropy;
        // A metal shows only what it reflects: without the room to reflect it would draw black,
        // so on a rung without the environment the steel is lit as a half-metal by the lights.
        const metalness = l.environment ? own.metalness : Math.min(own.metalness, NO_ENVIRONMENT_METALNESS);
        if (m.clearcoat !== clearcoat || m.anisotropy !== anisotropy || m.metalness !== metalness) {
          m.clearcoat = clearcoat;
          m.anisotropy = anisotropy;
          m.metalness = metalness;
          m.needsUpdate = true;
        }
      });
      w.scene.traverse((o) => {
        const light = o as THREE.DirectionalLight;
        if (!light.isDirectionalLight || l.shadowMapSize <= 0 || light.shadow.mapSize.x === l.shadowMapSize) return;
        light.shadow.mapSize.set(l.shadowMapSize, l.shadowMapSize);
        light.shadow.map?.dispose();
        light.shadow.map = null;
      });
    }
    this.settings.qualityChosen = describeLevel(l, window.devicePixelRatio);
    document.body.dataset.quality = l.name;
    this.applyShadows();
  }

  private applyShadows(): void {
    this.stage.renderer.shadowMap.enabled = this.settings.shadows && this.quality.current.shadowMapSize > 0;
    for (const w of this.worlds) {
      w.scene.traverse((o) => {
        const m = o as THREE.Mesh;
        if (m.isMesh && m.material) (Array.isArray(m.material) ? m.material : [m.material]).forEach((mat) => (mat.needsUpdate = true));
      });
    }
  }

  resetRice(): void {
    for (const w of this.worlds) {
      w.sim.reset(this.settings.seed);
      w.sim.heapMound(MOUND_RADIUS_M);
    }
    this.afterReset();
  }

  private afterReset(): void {
    this.stopReplay();
    this.control.level();
    this.control.setAbsolute(null, 'none');
    this.driver.snapTo({ p: [...PAN_REST_POSITION], q: [0, 0, 0, 1] });
    this.stepper.reset();
    this.stepError = null;
    for (const w of this.worlds) w.view.update();
  }

  // ---- frame ------------------------------------------------------------------------------

  private frame(time: number, xrFrame?: XRFrame): void {
    if (this.contextLost) return;
    const dt = this.lastTime < 0 ? 0 : (time - this.lastTime) / 1000;
    this.lastTime = time;
    if (dt > 0) this.fps += (1 / dt - this.fps) * Math.min(1, dt * 2);
    if (!this.stage.renderer.xr.isPresenting && this.quality.frame(dt)) this.applyQuality();
    const renderer = this.stage.renderer;

    // 1. polled devices (held keys/sticks integrate time: cap it so a stalled frame cannot
    //    swing the pan to its limit in one go)
    const inputDt = Math.min(dt, 0.1);
    this.keyboard.poll(this.control, performance.now());
    if (this.toolControl.kind !== 0 && !renderer.xr.isPresenting) {
      // Mouse tool mode: the pointer's ray onto the pan's floor plane is the tool's aim.
      const ndc = this.toolPointer.ndc;
      const aim = ndc ? aimOnFloor(ndc, this.stage.camera, this.primary.simRoot) : null;
      if (aim && this.toolPointer.takeMoved()) this.toolControl.aim = aim;
      this.toolControl.pressed = this.toolPointer.pressed;
    }
    const pads = typeof navigator.getGamepads === 'function' ? navigator.getGamepads() : [];
    const panPads = this.toolGamepad.poll(pads, this.toolControl, inputDt);
    this.toolControl.poll(inputDt);
    this.gamepad.poll(panPads, this.control, inputDt);
    if (xrFrame && renderer.xr.isPresenting) {
      const ref = renderer.xr.getReferenceSpace();
      if (ref) this.xr.poll(xrFrame, ref, SIM_ROOT_IN_ROOM, this.control);
      this.toolControl.absolute = this.xr.toolPose;
      this.pollStudyStick();
    }

    // 2. fixed simulation steps
    const t0 = performance.now();
    this.driver.beginFrame(this.stepper.stepsFor(dt));
    const { steps } = this.stepper.advance(dt, (h) => this.simStep(h));
    if (steps > 0) this.msPerStep += ((performance.now() - t0) / steps - this.msPerStep) * 0.1;
    if (dt > 0) this.simPerReal += ((steps * SIM_DT) / dt - this.simPerReal) * Math.min(1, dt / 2);

    // 3. views, HUD, render
    for (const w of this.worlds) w.view.update();
    const held = this.primary.sim.tool();
    const heap = held.kind !== 0 ? this.primary.sim.toolHeap() : null;
    this.toolView.update(held.kind, held.pose, heap?.xz, heap?.height);
    if (!renderer.xr.isPresenting) this.stage.controls.update();
    this.updateHud(time);
    this.stage.render(renderer.xr.isPresenting ? [this.primary.scene] : this.worlds.map((w) => w.scene));
  }

  private simStep(h: number): void {
    if (this.stepError) return;
    let pose: Pose;
    let replayedTool: Pose | null = null;
    const replaying = this.player !== null;
    let finished: { name: string; steps: number } | null = null;
    if (this.player) {
      // As crates/chahan/src/replay.rs: the tool's pose, then the step to the pan's pose at k·dt.
      const t = ++this.player.k * h;
      pose = this.player.recording.poseAt(t);
      if (this.player.tool !== 0) replayedTool = this.player.recording.toolPoseAt(t);
      this.driver.snapTo(pose);
      if (this.player.k >= this.player.steps) {
        toast(`Replay of ${this.player.name} finished.`);
        finished = { name: this.player.name, steps: this.player.k };
        this.stopReplay();
      }
    } else {
      this.control.advance(h); // rate devices move the targets in simulated time
      pose = this.driver.update(this.control, h);
    }
    try {
      const tool = this.toolControl.pose();
      for (const w of this.worlds) {
        // The second hand: take up, put down or move the tool before the step. A replay's tool
        // (or its having none) is the recording's, not the hand's.
        if (replayedTool) w.sim.setToolPose(replayedTool);
        else if (replaying) continue;
        else if (w.sim.tool().kind !== this.toolControl.kind) w.sim.setTool(this.toolControl.kind, tool);
        else if (this.toolControl.kind !== 0) w.sim.setToolPose(tool);
      }
      for (const w of this.worlds) w.sim.step(h, pose);
      if (finished) this.lastReplay = { ...finished, volumes: this.primary.sim.volumes() };
    } catch (e) {
      // Should not happen (inputs are filtered); stop stepping rather than spam errors.
      this.stepError = (e as Error).message;
      this.hud.showError(`Simulation stopped: ${this.stepError}`);
      return;
    }
    this.recorder?.push(this.primary.sim.time(), pose);
    if (this.tossLesson?.lesson) {
      const sim = this.primary.sim;
      const air = sim.airborne();
      this.tossLesson.lesson.feed(sim.time(), sim.volumes(), airTop(air.data, air.count, pose.p[1]));
    }
  }

  private pollStudyStick(): void {
    if (!this.study.open) return;
    const x = this.xr.stickX;
    // One nudge per deflection: the stick must come back to centre before the next.
    if (Math.abs(x) > 0.6 && this.stickLatch === 0) {
      this.stickLatch = Math.sign(x);
      this.study.nudgeScore(this.stickLatch);
    } else if (Math.abs(x) < 0.3) {
      this.stickLatch = 0;
    }
  }

  /** The plating lesson's measure (issue 10) from the plate heap's rice heights (also for e2e/15-plating-pile-height). */
  platingNow(): PlatingReport {
    const sim = this.primary.sim;
    const plate = sim.body(Body.Plate);
    return platingReport(sim.volumes(), plate.height, sim.shape(Body.Plate).cellAreaM2);
  }

  private updateHud(now: number): void {
    this.tossLesson?.update();
    if (this.study.open && now - this.platingAt > 250) {
      this.platingAt = now;
      this.study.update();
    }
    const w = this.primary;
    const v: Volumes = w.sim.volumes();
    const status = this.player
      ? `▶ replaying ${this.player.name} (${(this.player.k * SIM_DT).toFixed(1)} / ${this.player.recording.duration.toFixed(1)} s)`
      : this.recorder
        ? `● recording (${this.recorder.duration.toFixed(1)} s)`
        : '';
    this.hud.update(
      {
        volumes: v,
        fps: this.fps,
        msPerStep: this.msPerStep,
        simPerReal: this.simPerReal,
        latticePoints: w.sim.latticeLen(Body.Pan),
        model: this.worlds.map((x) => x.label).join(' | '),
        device: this.control.lastDevice,
        simTime: w.sim.time(),
        status,
      },
      now,
    );
  }

  // ---- buttons, recordings, XR ------------------------------------------------------------

  private buildButtons(): void {
    this.vrButton = this.hud.addButton('Enter VR', 'enter-vr', () => void this.toggleVR());
    this.vrButton.disabled = true;
    this.vrButton.title = 'Checking for a VR headset…';
    void this.checkVR();
    if (PhoneInput.available() && ('ontouchstart' in window || new URLSearchParams(location.search).has('phone'))) {
      const b = this.hud.addButton('Use phone as handle', 'phone', () => {
        if (this.phone.enabled) {
          this.phone.recalibrate();
          toast('Level re-calibrated: hold the phone flat, top away from you.');
          return;
        }
        void this.phone.enable().then((err) => {
          if (err) toast(err);
          else {
            b.textContent = 'Re-level phone';
            toast('Phone active: roll right to pour onto the plate.');
          }
        });
      });
    }
    if (WiimoteInput.available()) {
      // The thesis's controller: Wii Remote + MotionPlus over WebHID, fed like the phone.
      const wiimote = new WiimoteInput(this.control);
      const b = this.hud.addButton('Connect Wii Remote', 'wiimote', () => {
        void wiimote.connect().then((err) => {
          if (err) toast(err, 6000);
          else {
            b.textContent = 'Wii Remote connected';
            toast('Wii Remote: hold it flat, pointing away, and press A for level; roll right to pour, B to toss.');
          }
        });
      });
    }
    this.recordButton = this.hud.addButton('● Record', 'record', () => this.toggleRecording());
    // Recordings come from a file picker, drag-and-drop, or the shipped list; all replay live.
    attachRecordingSources(this.hud, (text, name) => this.startReplay(text, name));
    this.hud.addButton('User study', 'study', () => this.study.toggle());
    this.tossLesson = new TossLessonPanel(document.body);
    this.hud.addButton('Toss lesson', 'toss-lesson-button', () => this.tossLesson.toggle());
  }

  private async checkVR(): Promise<void> {
    const xr = navigator.xr;
    let ok = false;
    try {
      ok = !!xr && (await xr.isSessionSupported('immersive-vr'));
    } catch {
      ok = false;
    }
    this.vrButton.disabled = !ok;
    this.vrButton.title = ok ? 'Hold a controller as the pan handle' : window.isSecureContext ? 'No VR headset found' : 'WebXR needs HTTPS (try npm run serve -- --lan)';
    if (!ok) this.vrButton.textContent = 'VR not available';
  }

  private async toggleVR(): Promise<void> {
    const r = this.stage.renderer;
    const current = r.xr.getSession();
    if (current) {
      await current.end();
      return;
    }
    try {
      const session = await navigator.xr!.requestSession('immersive-vr', { optionalFeatures: ['local-floor', 'bounded-floor'] });
      session.addEventListener('end', () => this.onXREnd());
      await r.xr.setSession(session);
      this.xr.reset();
      this.driver.easeIn(1.5);
      this.vrButton.textContent = 'Exit VR';
      document.body.classList.add('in-xr');
    } catch (e) {
      toast(`Could not enter VR: ${(e as Error).message}`);
    }
  }

  /** The session ended (user, headset removed, or tracking/system loss): back to the desktop. */
  private onXREnd(): void {
    document.body.classList.remove('in-xr');
    this.vrButton.textContent = 'Enter VR';
    this.xr.reset();
    this.toolControl.absolute = null; // the tool goes back to the keys
    // Hand the pan back to the smoothed desktop control from where it is now (no jump).
    this.control.setAbsolute(null, 'none');
    this.driver.snapTo(this.driver.current());
    this.control.level();
    this.lastTime = -1;
    this.stage.resize();
  }

  private toggleRecording(): void {
    if (this.recorder) {
      const rec = this.recorder;
      this.recorder = null;
      this.recordButton.textContent = '● Record';
      if (rec.length === 0) return;
      const name = `chahan-${new Date().toISOString().replace(/[:.]/g, '-')}.jsonl`;
      let text: string;
      try {
        text = rec.text();
      } catch (e) {
        toast(`Could not save the recording: ${(e as Error).message}`, 6000);
        return;
      }
      download(name, text, 'application/x-ndjson');
      toast(`Saved ${rec.length} samples (${rec.duration.toFixed(1)} s) as ${name}.`);
    } else {
      this.stopReplay();
      // The scene as the model runs it (its model, lattice, parameters...), so the file replays in it.
      this.recorder = new Recorder(this.module, this.primary.sim.sceneJson(1 / SIM_DT));
      this.recordButton.textContent = '■ Stop & download';
    }
  }

  /** Replays a recording live: fresh rice, poses from the file at simulation time. */
  startReplay(text: string, name: string): void {
    let rec: ModelRecording;
    try {
      // The model's own parser (as `chahan replay`): it refuses jumps and non-unit quaternions.
      rec = this.module.openRecording(text);
    } catch (e) {
      toast(`Cannot replay ${name}: ${(e as Error).message}`, 6000);
      return;
    }
    // As `chahan replay`: in the recording's scene (serving, container, lattice, model,
    // parameters, seed), the serving spread evenly, the pan put at the first pose at rest and
    // the tool taken up at its first pose, stepped at the file's poses. So the app shows the run
    // the CLI computes, bit for bit (e2e/08-replay).
    const { settings, notes } = settingsFromScene(rec.scene, LATTICE_PRESETS, 1 / SIM_DT);
    Object.assign(this.settings, settings);
    this.rebuild();
    this.gui?.controllersRecursive().forEach((c) => c.updateDisplay());
    const first = rec.poseAt(0);
    const firstTool = rec.toolPoseAt(0);
    const tool: ToolKindCode = rec.toolKind;
    try {
      for (const w of this.worlds) w.sim.reset(this.settings.seed);
      // The scene's parameters: rebuild() skips them when nothing structural changed.
      if (!Number.isNaN(this.settings.reposeDeg)) this.applyParams();
      for (const w of this.worlds) {
        w.sim.teleport(first);
        if (tool !== 0) w.sim.setTool(tool, firstTool!);
        w.view.update();
      }
    } catch (e) {
      toast(`Cannot replay ${name}: ${(e as Error).message}`, 6000);
      rec.free();
      this.resetRice();
      return;
    }
    this.player = { recording: rec, k: 0, steps: rec.stepCount(1 / SIM_DT), name, tool };
    this.driver.snapTo(first);
    const also = notes.length > 0 ? ` (${notes.join('; ')})` : '';
    toast(`Replaying ${name} (${rec.duration.toFixed(1)} s)${also}.`, 4000);
  }

  stopReplay(): void {
    if (!this.player) return;
    this.player.recording.free();
    this.player = null;
    // The pan stays where the replay left it, until a device moves it (see holdHere).
    this.driver.snapTo(this.driver.current());
    this.driver.holdHere(this.control);
  }

  private setupContextLoss(): void {
    const canvas = this.stage.renderer.domElement;
    canvas.addEventListener('webglcontextlost', (e) => {
      e.preventDefault(); // allows the browser to restore the context
      this.contextLost = true;
      showFatal('The graphics context was lost', 'The GPU reset or the browser reclaimed it. Chahan will continue when it comes back; if it does not, reload the page.', [
        { label: 'Reload', run: () => location.reload() },
      ]);
    });
    canvas.addEventListener('webglcontextrestored', () => {
      // three.js re-uploads geometry/textures on restore; the page state is kept.
      this.contextLost = false;
      this.lastTime = -1;
      document.getElementById('fatal')?.remove();
      toast('Graphics restored.');
    });
  }

  /** Where the sim frame sits in the XR room and how the pan hangs off the grip (automation). */
  xrGeometry(): { simRoot: Pose; handle: Pose } {
    return { simRoot: SIM_ROOT_IN_ROOM, handle: HANDLE_OFFSET };
  }

  /** Test/automation hook (also handy in the console). */
  debugState(): { volumes: Volumes; pose: Pose; device: string; presenting: boolean; rejected: number; stepError: string | null; toolOffset: [number, number, number]; toolTilt: number } {
    return {
      toolOffset: [...this.toolControl.offset],
      toolTilt: this.toolControl.tilt,
      volumes: this.primary.sim.volumes(),
      pose: this.driver.current(),
      device: this.control.lastDevice,
      presenting: this.stage.renderer.xr.isPresenting,
      rejected: this.xr.rejected,
      stepError: this.stepError,
    };
  }
}
