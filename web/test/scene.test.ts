import { beforeAll, describe, expect, it } from 'vitest';
import type { ChahanModule } from 'chahan';
import { loadChahan } from './wasm-module';
import { Container, CONTAINER_NAMES, LatticeKind, Model, MODELS, Param } from 'chahan';
import { settingsFromScene } from '../src/recording/scene';
import { LATTICE_PRESETS } from '../src/sim/presets';
import { newHeader } from 'chahan';

let mod: ChahanModule;
beforeAll(async () => {
  mod = await loadChahan();
});

describe('the scene written into recordings (by the model: ChahanSim.sceneJson)', () => {
  it('names every field as the CLI reads it (crates/chahan/src/recorded_scene.rs)', () => {
    const sim = mod.createSim({ container: Container.BakingDish, latticeKind: LatticeKind.Ring, latticeParam: 16, model: Model.ThesisStrict, seed: 7, volumeM3: 0.0012 });
    try {
      sim.setParam(Param.ReposeAngleDeg, 35);
      sim.setParam(Param.MuStatic, 0.36);
      sim.setParam(Param.MuKinetic, 0.3);
      const scene = JSON.parse(sim.sceneJson(120)) as Record<string, unknown>;
      expect(scene).toEqual({
        volume_m3: 0.0012,
        container: 'baking-dish',
        lattice: 'ring:16',
        model: 'thesis-strict',
        parameters: { repose_angle_deg: sim.getParam(Param.ReposeAngleDeg), mu_static: 0.36, mu_kinetic: 0.3 },
        seed: 7,
        hz: 120,
      });
      expect(() => sim.sceneJson(Number.NaN)).toThrow(/step rate NaN Hz/);
    } finally {
      sim.free();
    }
  });

  it('the scene of each model and container uses the names in wasm/abi.ts (one table)', () => {
    for (const m of MODELS) {
      for (const c of [Container.RoundPan, Container.SquareTray, Container.BakingDish]) {
        const sim = mod.createSim({ model: m.code, container: c, latticeParam: 10 });
        const scene = JSON.parse(sim.sceneJson(120)) as { model: string; container: string };
        sim.free();
        expect(scene.model).toBe(m.name);
        expect(scene.container).toBe(CONTAINER_NAMES[c]);
        // and it replays in the same model: the settings a scene gives pick this model's label
        expect(settingsFromScene(scene, LATTICE_PRESETS, 120).settings.model).toBe(m.label);
      }
    }
  });

  it('travels in the header of a recording the model writes and reads back', () => {
    const sim = mod.createSim({ model: Model.LatticeOnly });
    const scene = JSON.parse(sim.sceneJson(120)) as unknown;
    sim.free();
    const text = mod.writeRecording({ header: newHeader({ scene }), samples: [{ t: 0, p: [0, 0.15, 0], q: [0, 0, 0, 1] }] });
    expect(JSON.parse(text.split('\n')[0]!).scene).toEqual(scene);
    expect(mod.parseRecording(text).header.scene).toEqual(scene); // as the model read it
  });
});

describe('replaying a recording in its scene', () => {
  it('takes serving, container, lattice, model, seed and parameters from the scene, as chahan replay does', () => {
    const scene = { volume_m3: 0.0012, container: 'square-tray', lattice: 'ring:10', model: 'lattice-only', parameters: { repose_angle_deg: 30, mu_static: 0.5, mu_kinetic: 0.4 }, seed: 7, hz: 120 };
    const { settings, notes } = settingsFromScene(scene, LATTICE_PRESETS, 120);
    expect(settings).toEqual({ riceML: 1200, container: Container.SquareTray, lattice: 'ring-10', model: 'lattice-only [14]', compare: false, seed: 7, reposeDeg: 30, muStatic: 0.5, muKinetic: 0.4 });
    expect(notes).toEqual([]);
    // mL back to m³ as the app does (÷ 1e6) gives the scene's serving to the bit.
    expect(settings.riceML! / 1e6).toBe(0.0012);
  });
  it('says what it cannot follow, and leaves the settings alone without a scene', () => {
    const { settings, notes } = settingsFromScene({ lattice: 'square:0.0031', hz: 90 }, LATTICE_PRESETS, 120);
    expect(settings.lattice).toBeUndefined();
    expect(notes).toEqual(['lattice square:0.0031 is not offered here: replayed on the current one', 'recorded at 90 Hz, replayed at 120 Hz']);
    expect(settingsFromScene(undefined, LATTICE_PRESETS, 120)).toEqual({ settings: {}, notes: [] });
  });
  it('finds a square preset by its spacing', () => {
    const preset = LATTICE_PRESETS.find((p) => p.kind === LatticeKind.Square)!;
    expect(settingsFromScene({ lattice: `square:${preset.param}` }, LATTICE_PRESETS, 120).settings.lattice).toBe(preset.key);
  });
});
