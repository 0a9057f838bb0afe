/**
 * The worlds' lifecycle: built from the settings (one simulation, or two side by side), rebuilt
 * when the lattice, model, container or serving changes (fresh rice when nothing structural
 * did), refilled, and which scene they run — the user's, or a recording's while it replays and
 * after it ends until the next refill. Also the drawing's quality, applied to every world.
 */
import { makeEnvironment, makeKitchenTextures } from '../scene/kitchen';
import { makeRiceTextures } from '../scene/textures';
import { describeLevel, type AdaptiveQuality } from '../scene/quality';
import type { Stage } from '../scene/stage';
import { sceneSettingsOf, type SceneSettings } from '../recording/scene';
import type { Settings } from '../ui/gui';
import { h } from '../ui/dom';
import { applyParams, applyQualityToWorld, createWorlds, DEFAULT_HEAT, disposeWorld, enableHeat, MOUND_RADIUS_M, recompileMaterials, ROOM_C, type HeatStart, type SimFactory, type World, type WorldResources } from './world';

/** What the lifecycle needs of the App. */
export interface WorldHost {
  readonly settings: Settings;
  readonly stage: Stage;
  readonly quality: AdaptiveQuality;
  /** The learner's burner now, W (a fresh simulation starts with it). */
  burnerW(): number;
  /** Whether the settings' lattice is stepped off the main thread, and what makes its simulations (a new lattice drops the last one's worker). */
  offMainWanted(s: Settings): boolean;
  beginWorlds(offMain: boolean): SimFactory;
  /** New worlds were built (the heat's steam, the VR panel, the tool's mesh go into them). */
  worldsBuilt(worlds: readonly World[]): void;
  /** The settings' model parameters into every world (what the model refuses is shown). */
  applyParams(): void;
  /** Fresh rice in every world: the pan levelled, no replay, nothing in the air. */
  afterReset(): void;
  showError(message: string): void;
  refreshPanel(): void;
}

export class WorldControl {
  worlds: World[] = [];
  /**
   * The user's scene settings while a replay runs in its recording's scene (app/recording-control
   * sets it); put back into the settings when the replay ends. null: the settings are the user's.
   */
  userScene: SceneSettings | null = null;
  /**
   * The world still runs a finished replay's scene (its rice where the recording left it) while
   * the settings are the user's again: the next refill rebuilds the user's scene.
   */
  inRecordingScene = false;
  /** The food's temperature for the next fresh simulation, °C (the lesson's rice is from the fridge). */
  private foodC = ROOM_C;
  /** What the worlds were built for: the same settings again only refill them. */
  private signature = '';
  private readonly res: WorldResources;
  /** The worlds' names over each view, when there are two. */
  private readonly labels: HTMLElement;

  constructor(
    private readonly host: WorldHost,
    parent: HTMLElement,
  ) {
    const opts = host.stage.opts;
    const low = opts.quality === 'low';
    const kitchenTex = makeKitchenTextures(); // before the rice's, as they always were made
    this.res = { riceTex: makeRiceTextures(low ? 512 : 1024), kitchenTex, env: makeEnvironment(host.stage.renderer), shadowMapSize: host.stage.shadowMapSize, high: opts.quality === 'high' };
    this.labels = h('div', { id: 'labels' });
    parent.append(this.labels);
  }

  /** Re-creates the simulation(s) for the current settings (lattice, model, compare...); forReplay: on this thread. */
  rebuild(opts: { forReplay?: boolean } = {}): void {
    // A scene built from the settings is the user's (a change in the panel during a replay too).
    this.userScene = null;
    this.inRecordingScene = false;
    const s = this.host.settings;
    const offMain = !opts.forReplay && this.host.offMainWanted(s);
    const signature = JSON.stringify([s.lattice, s.model, s.container, s.compare, s.riceML, s.seed, offMain]);
    if (signature === this.signature && this.worlds.length > 0) {
      this.resetRice(); // nothing structural changed: fresh rice is enough (and much cheaper)
      return;
    }
    this.signature = signature;
    for (const w of this.worlds) disposeWorld(w, this.res);
    const { worlds, error } = createWorlds(this.host.beginWorlds(offMain), s, this.res, this.heatStart());
    this.worlds = worlds;
    if (error) this.host.showError(error);
    this.host.worldsBuilt(worlds);
    if (!Number.isNaN(s.reposeDeg)) this.host.applyParams();
    this.applyQuality();
    this.host.afterReset();
    this.labels.replaceChildren(...(worlds.length > 1 ? worlds.map((w) => h('div', { class: 'label' }, w.label)) : []));
  }

  /** A new world for the settings whatever they are, its food at `foodC` (°C). */
  rebuildFresh(foodC: number): void {
    this.foodC = foodC;
    this.signature = '';
    this.rebuild();
  }

  /** Fresh rice, the pan levelled; in the user's scene again when a recording's was running. */
  resetRice(): void {
    if (this.userScene || this.inRecordingScene) {
      if (this.userScene) Object.assign(this.host.settings, this.userScene);
      this.rebuildFresh(ROOM_C); // the recording's scene: a new world for the user's settings
      this.host.refreshPanel();
      return;
    }
    for (const w of this.worlds) {
      w.sim.reset(this.host.settings.seed);
      w.sim.heapMound(MOUND_RADIUS_M);
      enableHeat(w.sim, this.heatStart());
    }
    this.host.afterReset();
  }

  /**
   * A replay ended: the settings (and the panel) are the user's again, as they were before it;
   * the world keeps the replay's last state in the recording's scene until the next refill.
   */
  replayFinished(): void {
    if (!this.userScene) return;
    Object.assign(this.host.settings, this.userScene);
    this.userScene = null;
    this.inRecordingScene = true;
    this.host.refreshPanel();
  }

  /** The user's scene settings now (a copy; see recording-control's startReplay). */
  currentUserScene(): SceneSettings {
    return sceneSettingsOf(this.host.settings);
  }

  /** Heat for a fresh simulation: the learner's burner, the room's temperature (the lesson's rice from the fridge). */
  heatStart(): HeatStart {
    return { ...DEFAULT_HEAT, burnerW: this.host.burnerW(), foodC: this.foodC };
  }

  /** The settings' model parameters into every world: '' or what the model refused. */
  applyParams(): string {
    return applyParams(this.worlds, this.host.settings);
  }

  /** Applies adaptive quality's current level to the renderer and every world's drawing. */
  applyQuality(): void {
    const l = this.host.quality.current;
    const r = this.host.stage.renderer;
    if (!r.xr.isPresenting) r.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2) * l.pixelScale);
    for (const w of this.worlds) applyQualityToWorld(w, l, this.res);
    this.host.settings.qualityChosen = describeLevel(l, window.devicePixelRatio);
    document.body.dataset.quality = l.name;
    this.applyShadows();
  }

  applyShadows(): void {
    this.host.stage.renderer.shadowMap.enabled = this.host.settings.shadows && this.host.quality.current.shadowMapSize > 0;
    for (const w of this.worlds) recompileMaterials(w);
  }
}
