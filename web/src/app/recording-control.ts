/**
 * Recording and replaying in the app. Both go through the model: the recorder's file is written
 * by Recording::to_jsonl in the scene the model says it runs (ChahanSim.sceneJson), and a replay
 * opens the file with the model's parser and asks it for each step's pose (app/stepping.ts).
 */
import type { ChahanModule, ModelRecording, SceneIngredient } from '../wasm/chahan';
import type { ToolKindCode } from '../input/tool-control';
import type { PanDriver } from '../input/pan-driver';
import { Recorder } from '../recording/recorder';
import { settingsFromScene } from '../recording/scene';
import { LATTICE_PRESETS } from '../sim/presets';
import { SIM_DT } from '../sim/stepper';
import { download } from '../ui/dom';
import { toast } from '../ui/messages';
import type { Settings } from '../ui/gui';
import type { Stepping } from './stepping';
import type { World } from './world';
import type { WorldControl } from './world-control';

/** What recording and replaying need of the App. */
export interface RecordingHost {
  readonly module: ChahanModule;
  readonly settings: Settings;
  readonly worlds: readonly World[];
  readonly stepping: Stepping;
  readonly driver: PanDriver;
  /** The worlds' lifecycle: a replay runs in worlds built for its recording's scene (stepped on this thread), and the user's scene is kept to come back to. */
  readonly world: WorldControl;
  applyParams(): void;
  refreshPanel(): void;
}

/** Starts recording, or stops and downloads the file; returns the button's new label. */
export function toggleRecording(app: RecordingHost): string {
  const s = app.stepping;
  if (s.recorder) {
    const rec = s.recorder;
    s.recorder = null;
    if (rec.length > 0) saveRecording(rec);
    return '● Record';
  }
  s.stopReplay();
  // The scene as the model runs it (its model, lattice, parameters...), so the file replays in
  // it; read again when the file is written for the ingredients laid and poured (the model's
  // write_scene lists them; the Recorder puts the pours on the recording's clock).
  s.recorder = new Recorder(app.module, () => app.worlds[0]!.sim.sceneJson(1 / SIM_DT));
  return '■ Stop & download';
}

function saveRecording(rec: Recorder): void {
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
}

/** Replays a recording live: fresh rice, poses from the file at simulation time. */
export function startReplay(app: RecordingHost, text: string, name: string): void {
  let rec: ModelRecording;
  try {
    // The model's own parser (as `chahan replay`): it refuses jumps and non-unit quaternions.
    rec = app.module.openRecording(text);
  } catch (e) {
    toast(`Cannot replay ${name}: ${(e as Error).message}`, 6000);
    return;
  }
  // As `chahan replay`: in the recording's scene (serving, container, lattice, model,
  // parameters, seed), the serving spread evenly, the pan put at the first pose at rest and
  // the tool taken up at its first pose, stepped at the file's poses. So the app shows the run
  // the CLI computes, bit for bit (e2e/08-replay).
  const { settings, notes } = settingsFromScene(rec.scene, LATTICE_PRESETS, 1 / SIM_DT);
  // The user's settings are put back when the replay ends (App.replayFinished), and a refill then
  // gives the user's scene: kept from before the first of replays that follow one another.
  const world = app.world;
  const user = world.userScene ?? world.currentUserScene();
  Object.assign(app.settings, settings);
  world.rebuild({ forReplay: true });
  world.userScene = user;
  app.refreshPanel();
  const first = rec.poseAt(0);
  const tool: ToolKindCode = rec.toolKind;
  const pours: SceneIngredient[][] = [];
  try {
    for (const w of app.worlds) w.sim.reset(app.settings.seed);
    // The scene's parameters: rebuild() skips them when nothing structural changed.
    if (!Number.isNaN(app.settings.reposeDeg)) app.applyParams();
    for (const w of app.worlds) {
      // The first pose at rest, the tool, the scene's laid ingredients (the egg on one side);
      // its pours come at their times (app/stepping.ts).
      pours.push(rec.begin(w.sim));
      w.view.update();
    }
  } catch (e) {
    toast(`Cannot replay ${name}: ${(e as Error).message}`, 6000);
    rec.free();
    app.world.resetRice();
    return;
  }
  app.stepping.replay = { recording: rec, k: 0, steps: rec.stepCount(1 / SIM_DT), name, tool, pours };
  app.driver.snapTo(first);
  const also = notes.length > 0 ? ` (${notes.join('; ')})` : '';
  toast(`Replaying ${name} (${rec.duration.toFixed(1)} s)${also}.`, 4000);
}
