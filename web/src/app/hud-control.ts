/**
 * The HUD's buttons (VR, phone, Wii Remote, record, recordings, study, toss lesson), the study
 * panel's and the settings panel's wiring, and the HUD's once-a-frame update (volumes, timing,
 * what is replaying or recording). Buttons and controls only call the App; the App decides what
 * a press means.
 */
import type GUI from 'lil-gui';
import { Body, type Volumes } from '../wasm/chahan';
import { PhoneInput } from '../input/phone';
import { WiimoteInput } from '../input/wiimote';
import type { PanControl } from '../input/pan-control';
import { SIM_DT } from '../sim/stepper';
import { StudyPanel, type StudyMirror } from '../study/panel';
import type { PlatingReport } from '../study/plating';
import { latticePreset } from '../sim/presets';
import { buildGui, type Settings } from '../ui/gui';
import type { PourName } from '../input/keyboard';
import type { AdaptiveQuality } from '../scene/quality';
import type { HeatControl } from './heat-control';
import { TossLessonPanel } from '../study/toss-lesson';
import type { Hud } from '../ui/hud';
import { attachRecordingSources } from '../ui/recording-sources';
import { toast } from '../ui/messages';
import type { Stepping } from './stepping';
import { heatLines } from '../heat/report';
import type { World } from './world';

export interface HudHost {
  readonly hud: Hud;
  readonly control: PanControl;
  readonly phone: PhoneInput;
  readonly study: StudyPanel;
  toggleVR(): void;
  toggleRecording(): void;
  startReplay(text: string, name: string): void;
}

/** Adds the HUD's buttons; returns those the App relabels, and the toss lesson's panel. */
export function buildButtons(app: HudHost): { vr: HTMLButtonElement; record: HTMLButtonElement; tossLesson: TossLessonPanel } {
  const { hud } = app;
  const vr = hud.addButton('Enter VR', 'enter-vr', () => app.toggleVR());
  if (PhoneInput.available() && ('ontouchstart' in window || new URLSearchParams(location.search).has('phone'))) {
    const b = hud.addButton('Use phone as handle', 'phone', () => {
      if (app.phone.enabled) {
        app.phone.recalibrate();
        toast('Level re-calibrated: hold the phone flat, top away from you.');
        return;
      }
      void app.phone.enable().then((err) => {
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
    const wiimote = new WiimoteInput(app.control);
    const b = hud.addButton('Connect Wii Remote', 'wiimote', () => {
      void wiimote.connect().then((err) => {
        if (err) toast(err, 6000);
        else {
          b.textContent = 'Wii Remote connected';
          toast('Wii Remote: hold it flat, pointing away, and press A for level; roll right to pour, B to toss.');
        }
      });
    });
  }
  const record = hud.addButton('● Record', 'record', () => app.toggleRecording());
  // Recordings come from a file picker, drag-and-drop, or the shipped list; all replay live.
  attachRecordingSources(hud, (text, name) => app.startReplay(text, name));
  hud.addButton('User study', 'study', () => app.study.toggle());
  const tossLesson = new TossLessonPanel(document.body);
  hud.addButton('Toss lesson', 'toss-lesson-button', () => tossLesson.toggle());
  return { vr, record, tossLesson };
}

/** What the settings panel's controls ask of the App. */
export interface SettingsPanelHost {
  readonly settings: Settings;
  readonly control: PanControl;
  readonly quality: AdaptiveQuality;
  readonly heat: HeatControl;
  rebuild(): void;
  applyParams(): void;
  resetRice(): void;
  applyQuality(): void;
  applyShadows(): void;
  requestPour(name: PourName): void;
  /** The "colour rice by egg share" view changed. */
  retint(): void;
}

/** The settings panel (lil-gui): each control edits the settings and asks; the App applies. */
export function buildSettingsPanel(app: SettingsPanelHost): GUI {
  return buildGui(app.settings, {
    rebuild: () => app.rebuild(),
    params: () => app.applyParams(),
    reset: () => app.resetRice(),
    level: () => app.control.level(),
    shadows: () => app.applyShadows(),
    pour: (name) => app.requestPour(name),
    tint: () => app.retint(),
    heat: app.heat.panelHooks,
    quality: () => {
      const pin = app.settings.qualityPin ?? -1;
      app.quality.pin(pin >= 0 ? pin : null);
      app.applyQuality();
    },
  });
}

/** What the study panel asks of the App. */
export interface StudyHost {
  readonly settings: Settings;
  readonly control: PanControl;
  readonly primary: World;
  rebuild(): void;
  resetRice(): void;
  platingNow(): PlatingReport;
}

/** The user study's panel (thesis §4.3), its conditions run in the App; `mirror` shows it in VR. */
export function buildStudyPanel(app: StudyHost, parent: HTMLElement, mirror: (v: StudyMirror | null) => void): StudyPanel {
  return new StudyPanel(parent, {
    startCondition: (model) => {
      app.settings.model = model;
      app.settings.compare = false;
      app.rebuild();
    },
    resetRice: () => app.resetRice(),
    volumes: () => app.primary.sim.volumes(),
    plating: () => app.platingNow(),
    context: () => ({ lattice: latticePreset(app.settings.lattice).label, latticePoints: app.primary.sim.latticeLen(Body.Pan), device: app.control.lastDevice }),
    movers: () => app.control.takeMovers(),
    mirror,
  });
}

/** How fast the frames and steps run, for the HUD. */
export interface FrameStats {
  fps: number;
  msPerStep: number;
  /** Simulated seconds per real second, smoothed over ~2 s (1 = the machine keeps up). */
  simPerReal: number;
}

/** Each ingredient now in the pan (above a drop's worth) with its Lacey index there. */
export function ingredientsInPan(w: World): { name: string; lacey: number; colour: number }[] {
  const out: { name: string; lacey: number; colour: number }[] = [];
  for (const p of w.sim.module.ingredientPresets) {
    if (p.kind === 0 || w.sim.ingredientField(p.kind) < 0) continue;
    if (!(w.sim.ingredientVolume(p.kind, Body.Pan) > 1e-9)) continue;
    out.push({ name: p.name, lacey: w.sim.ingredientLacey(p.kind, Body.Pan), colour: p.colour });
  }
  return out;
}

/** The HUD's line for the frame at `now` (ms): volumes, timing, model, device, replay/recording. */
export function updateHud(hud: Hud, worlds: readonly World[], stepping: Stepping, control: PanControl, stats: FrameStats, now: number, afterRecording = false, tool = '', slowed = ''): void {
  const w = worlds[0]!;
  const v: Volumes = w.sim.volumes();
  const r = stepping.replay;
  // A replay runs in its recording's scene (serving, lattice, model...), not the user's: said so.
  const status = r
    ? `▶ replaying ${r.name}, playing in the recording's scene (${(r.k * SIM_DT).toFixed(1)} / ${r.recording.duration.toFixed(1)} s)`
    : stepping.recorder
      ? `● recording (${stepping.recorder.duration.toFixed(1)} s)`
      : afterRecording
        ? "still in the recording's scene: Backspace refills with your settings"
        : '';
  hud.update(
    {
      volumes: v,
      fps: stats.fps,
      msPerStep: stats.msPerStep,
      simPerReal: stats.simPerReal,
      slowed,
      latticePoints: w.sim.latticeLen(Body.Pan),
      model: worlds.map((x) => x.label).join(' | '),
      device: control.lastDevice,
      simTime: w.sim.time(),
      status,
      ingredients: ingredientsInPan(w),
      heat: heatLines(w.view.heat),
      tool,
      heatActive: !!w.view.heat && (w.view.heat.burnerW > 0 || Math.abs(w.view.heat.panC - 20) > 10),
    },
    now,
  );
}
