/**
 * The learner's heat (issue 19): the burner, the heat view and its legend, the sizzle and the
 * steam. Keys, the settings panel and the lesson's buttons only ask (`burner`, `heatView`,
 * `sound`, `burnerSteps`); the frame applies the asks (`applyInputs`) and draws the steam and
 * plays the sound from the model's heat report (`update`).
 */
import { HeatKeys } from '../input/heat-keys';
import { stepBurner } from '../heat/report';
import { Steam } from '../scene/steam';
import { TEMPERATURE_RAMP } from '../scene/sim-view';
import { h } from '../ui/dom';
import { toast } from '../ui/messages';
import { Sizzle } from './sizzle';
import type { World } from './world';

/** The legend's ticks, °C (the ramp runs 0–220). */
const LEGEND_TICKS_C = [0, 40, 75, 150, 220];
const LEGEND_TOP_C = 220;
/** The steam's puff radius over the pan, m, and the height over the rig it rises from, m. */
const STEAM_RADIUS_M = 0.12;
const STEAM_RISE_M = 0.1;

export class HeatControl {
  /** The learner's burner, W (0 at start). */
  burnerW = 0;
  /** The heat view (rice coloured by temperature) and the sound, as the settings panel shows them. */
  readonly ui = { burnerW: 0, heatView: false, sound: false };
  readonly sizzle = new Sizzle();
  /** The legend the heat view shows (in the HUD, under its figures). */
  readonly legend: HTMLElement;
  private burnerSteps = 0;
  private burnerSet: number | null = null;
  private heatViewWanted: boolean | null = null;
  private soundWanted: boolean | null = null;
  private readonly keys = new HeatKeys();
  private readonly steams = new Map<World, Steam>();

  constructor(target: Window) {
    this.keys.attach(target);
    const ticks = LEGEND_TICKS_C.map((c) => h('span', { style: `left:${((c / LEGEND_TOP_C) * 100).toFixed(1)}%` }, c === 75 ? '75 hot' : String(c)));
    this.legend = h('div', { id: 'heat-legend', 'data-testid': 'heat-legend', hidden: true }, h('div', { class: 'title' }, 'Heat view: rice temperature, °C (U)'), h('div', { class: 'bar', style: `background:${TEMPERATURE_RAMP.css()}` }), h('div', { class: 'ticks' }, ...ticks));
  }

  /** What the settings panel's heat folder calls: each only asks. */
  get panelHooks(): { state: HeatControl['ui']; burner: (w: number) => void; heatView: (on: boolean) => void; sound: (on: boolean) => void } {
    return {
      state: this.ui,
      burner: (w) => (this.burnerSet = w),
      heatView: (on) => (this.heatViewWanted = on),
      sound: (on) => (this.soundWanted = on),
    };
  }

  /** Asks for the burner `steps` notches up (down when negative): the lesson's buttons. */
  stepBurner(steps: number): void {
    this.burnerSteps += steps;
  }

  /** The burner off, in the panel too (a fresh lesson). */
  burnerOff(): void {
    this.burnerW = 0;
    this.ui.burnerW = 0;
  }

  /** New worlds: each gets its steam. */
  worldsBuilt(worlds: readonly World[]): void {
    this.steams.clear();
    for (const w of worlds) this.steams.set(w, new Steam(w.simRoot, w.view.panRig, STEAM_RADIUS_M));
  }

  /**
   * The frame's asks, applied: the heat view, the sound, the burner (not during a replay: the
   * recording sets its own). `refreshPanel` redraws the settings panel's values.
   */
  applyInputs(worlds: readonly World[], replaying: boolean, refreshPanel: () => void): void {
    const keys = this.keys.take();
    this.burnerSteps += keys.burnerSteps;
    if (keys.toggleHeatView) this.heatViewWanted = !this.ui.heatView;
    if (keys.toggleSound) this.soundWanted = !this.ui.sound;
    if (this.heatViewWanted !== null) {
      this.ui.heatView = this.heatViewWanted;
      this.heatViewWanted = null;
      for (const w of worlds) w.view.heatView = this.ui.heatView;
      this.legend.hidden = !this.ui.heatView;
      refreshPanel();
    }
    if (this.soundWanted !== null) {
      const err = this.sizzle.set(this.soundWanted);
      this.ui.sound = this.sizzle.enabled;
      this.soundWanted = null;
      if (err) toast(err, 4000);
      refreshPanel();
    }
    if (this.burnerSteps !== 0 || this.burnerSet !== null) {
      this.applyBurner(worlds, replaying);
      refreshPanel();
    }
  }

  private applyBurner(worlds: readonly World[], replaying: boolean): void {
    const want = this.burnerSet !== null ? stepBurner(this.burnerSet, 0) : stepBurner(this.burnerW, this.burnerSteps);
    this.burnerSteps = 0;
    this.burnerSet = null;
    if (replaying) toast('Not during a replay: the recording sets its own burner.', 3000);
    else {
      this.burnerW = want;
      try {
        for (const w of worlds) if (w.sim.heatReport()) w.sim.setBurner(want);
        toast(`Burner ${want} W`, 1200);
      } catch (e) {
        toast(`Cannot set the burner: ${(e as Error).message}`, 4000);
      }
    }
    this.ui.burnerW = this.burnerW;
  }

  /** The frame's steam over every pan and the sizzle of the primary's, from the views' heat. */
  update(dt: number, worlds: readonly World[]): void {
    for (const w of worlds) {
      const heat = w.view.heat;
      this.steams.get(w)?.update(dt, heat?.evaporatingKgS ?? 0, heat?.panC ?? 0, w.view.panRig.position, STEAM_RISE_M);
    }
    this.sizzle.update(worlds[0]?.view.heat?.evaporatingKgS ?? 0);
  }
}
