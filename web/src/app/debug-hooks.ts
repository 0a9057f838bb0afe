/**
 * What tests and the console read of a running app (`window.__chahan.debugState()`,
 * `xrGeometry()`): the model's volumes, the pan's pose, the devices' state.
 */
import { Body, BODY_EVERYWHERE, type Pose, type Volumes } from '../wasm/chahan';
import type { PanControl } from '../input/pan-control';
import type { PanDriver } from '../input/pan-driver';
import { HANDLE_OFFSET } from '../input/xr';
import { SIM_ROOT_IN_ROOM } from '../scene/stage';
import type { Devices } from './devices';
import type { Stepping } from './stepping';
import type { World } from './world';

export interface DebugState {
  volumes: Volumes;
  pose: Pose;
  device: string;
  presenting: boolean;
  /** XR poses the glitch filter replaced. */
  rejected: number;
  stepError: string | null;
  toolOffset: [number, number, number];
  toolTilt: number;
  /** Each ingredient the model has (laid or poured): its volumes (m³) and Lacey index in the pan. */
  ingredients: { name: string; kind: number; panM3: number; everywhereM3: number; lacey: number; colour: number }[];
  /** Grains drawn per kind (0 rice, 1 egg, 2 scallion, 3 ham) in the last frame's meshes. */
  drawnKinds: number[];
  /** The model's kinds views, counted per kind: pan particles, falling, airborne. */
  modelKinds: { pan: number[]; freeFall: number[]; airborne: number[] };
}

function countKinds(kinds: Uint8Array, n: number): number[] {
  const out = new Array<number>(n).fill(0);
  for (const k of kinds) out[k] = (out[k] ?? 0) + 1;
  return out;
}

export function debugState(a: { primary: World; driver: PanDriver; control: PanControl; devices: Devices; stepping: Stepping; presenting: boolean }): DebugState {
  const tool = a.devices.toolControl;
  const sim = a.primary.sim;
  const presets = sim.module.ingredientPresets;
  return {
    ingredients: presets
      .filter((p) => p.kind > 0 && sim.ingredientField(p.kind) >= 0)
      .map((p) => ({ name: p.name, kind: p.kind, panM3: sim.ingredientVolume(p.kind, Body.Pan), everywhereM3: sim.ingredientVolume(p.kind, BODY_EVERYWHERE), lacey: sim.ingredientLacey(p.kind, Body.Pan), colour: p.colour })),
    drawnKinds: a.primary.view.drawnKinds(),
    modelKinds: { pan: countKinds(sim.body(Body.Pan).epKinds, presets.length), freeFall: countKinds(sim.freeFall().kinds, presets.length), airborne: countKinds(sim.airborne().kinds, presets.length) },
    toolOffset: [...tool.offset],
    toolTilt: tool.tilt,
    volumes: a.primary.sim.volumes(),
    pose: a.driver.current(),
    device: a.control.lastDevice,
    presenting: a.presenting,
    rejected: a.devices.xr.rejected,
    stepError: a.stepping.error,
  };
}

/** Where the sim frame sits in the XR room and how the pan hangs off the grip (automation). */
export function xrGeometry(): { simRoot: Pose; handle: Pose } {
  return { simRoot: SIM_ROOT_IN_ROOM, handle: HANDLE_OFFSET };
}
