/**
 * The scene a recording is made in, written into its header as "scene" (the fields of
 * crates/chahan/src/recorded_scene.rs), so `chahan replay` reproduces the run the app showed:
 * serving, container, lattice, model, parameters, seed and step rate.
 */
import { Container, LatticeKind } from '../wasm/abi';
import type { LatticePreset } from '../sim/presets';
import type { Settings } from '../ui/gui';

export interface RecordedScene {
  volume_m3: number;
  container: string;
  lattice: string;
  model?: string;
  parameters: { repose_angle_deg: number; mu_static: number; mu_kinetic: number };
  seed: number;
  hz: number;
}

const CONTAINER_NAMES: Record<number, string> = {
  [Container.RoundPan]: 'round-pan',
  [Container.SquareTray]: 'square-tray',
  [Container.BakingDish]: 'baking-dish',
};
const MODEL_NAMES = ['thesis', 'thesis-strict', 'lattice-only'];

export function recordedScene(o: {
  volumeM3: number;
  container: number;
  lattice: LatticePreset;
  model: string;
  reposeDeg: number;
  muStatic: number;
  muKinetic: number;
  seed: number;
  hz: number;
}): RecordedScene {
  const lattice = o.lattice.kind === LatticeKind.Ring ? `ring:${o.lattice.param}` : `square:${o.lattice.param}`;
  const scene: RecordedScene = {
    volume_m3: o.volumeM3,
    container: CONTAINER_NAMES[o.container] ?? 'round-pan',
    lattice,
    parameters: { repose_angle_deg: o.reposeDeg, mu_static: o.muStatic, mu_kinetic: o.muKinetic },
    seed: o.seed,
    hz: o.hz,
  };
  // A comparison of models has no single model to replay: leave it to the replayer's default.
  if (MODEL_NAMES.includes(o.model)) scene.model = o.model;
  return scene;
}

/** The app's settings key of each model name a scene may carry (MODEL_OPTIONS). */
const MODEL_SETTING: Record<string, string> = {
  thesis: 'thesis',
  'thesis-strict': 'thesis-strict',
  'lattice-only': 'lattice-only [14]',
};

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
  if (typeof s.model === 'string' && MODEL_SETTING[s.model]) {
    settings.model = MODEL_SETTING[s.model];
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
