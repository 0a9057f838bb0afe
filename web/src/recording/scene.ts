/**
 * The scene a recording was made in (its header's "scene", as the model read it: the fields of
 * crates/chahan/src/recorded_scene.rs) turned into the app's settings. The model writes the
 * scene too (`ChahanSim.sceneJson`); this file only maps its names onto the settings panel,
 * through the one table of models and containers in wasm/abi.ts.
 */
import { CONTAINER_NAMES, findModel, LatticeKind } from 'chahan';
import type { LatticePreset } from '../sim/presets';
import type { Settings } from '../ui/gui';

/** The fields of a header's scene that the app follows (RecordedScene::to_json's keys). */
interface RecordedScene {
  volume_m3: number;
  container: string;
  lattice: string;
  model: string;
  parameters: { repose_angle_deg?: number; mu_static?: number; mu_kinetic?: number };
  seed: number;
  hz: number;
}

/**
 * The settings that replay a recording in the scene it was made in, as `chahan replay` does
 * with its header's scene (crates/chahan/src/recorded_scene.rs), and a note for each part the
 * app cannot follow (a lattice it does not offer, another step rate). A recording without a
 * scene keeps the current settings. `stepHz` is the app's fixed step rate.
 */
export function settingsFromScene(scene: unknown, presets: readonly LatticePreset[], stepHz: number): { settings: Partial<Settings>; notes: string[] } {
  const settings: Partial<Settings> = {};
  const notes: string[] = [];
  if (typeof scene !== 'object' || scene === null) return { settings, notes };
  const s = scene as Partial<RecordedScene>;
  if (typeof s.volume_m3 === 'number') settings.riceML = s.volume_m3 * 1e6;
  const container = Object.entries(CONTAINER_NAMES).find(([, name]) => name === s.container);
  if (container) settings.container = Number(container[0]);
  if (typeof s.lattice === 'string') {
    const [kind, value] = s.lattice.split(':');
    const param = Number(value);
    const preset = presets.find((p) => (kind === 'ring' ? p.kind === LatticeKind.Ring : kind === 'square' && p.kind === LatticeKind.Square) && Math.abs(p.param - param) <= 1e-12 * Math.max(1, param));
    if (preset) settings.lattice = preset.key;
    else notes.push(`lattice ${s.lattice} is not offered here: replayed on the current one`);
  }
  const model = typeof s.model === 'string' ? findModel({ name: s.model }) : undefined;
  if (model) {
    settings.model = model.label;
    settings.compare = false;
  }
  if (typeof s.seed === 'number') settings.seed = s.seed;
  const p = s.parameters;
  if (p) {
    if (typeof p.repose_angle_deg === 'number') settings.reposeDeg = p.repose_angle_deg;
    if (typeof p.mu_static === 'number') settings.muStatic = p.mu_static;
    if (typeof p.mu_kinetic === 'number') settings.muKinetic = p.mu_kinetic;
  }
  if (typeof s.hz === 'number' && s.hz !== stepHz) notes.push(`recorded at ${s.hz} Hz, replayed at ${stepHz} Hz`);
  return { settings, notes };
}

/** The settings a recording's scene replaces (settingsFromScene's fields), to put back after it. */
export type SceneSettings = Pick<Settings, 'lattice' | 'model' | 'container' | 'compare' | 'reposeDeg' | 'muStatic' | 'muKinetic' | 'seed' | 'riceML'>;

/** A copy of the scene fields of `s` (the user's, before a replay replaces them). */
export function sceneSettingsOf(s: Settings): SceneSettings {
  const { lattice, model, container, compare, reposeDeg, muStatic, muKinetic, seed, riceML } = s;
  return { lattice, model, container, compare, reposeDeg, muStatic, muKinetic, seed, riceML };
}
