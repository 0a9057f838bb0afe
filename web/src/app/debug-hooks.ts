/**
 * What tests and the console read of a running app (`window.__chahan.debugState()`,
 * `xrGeometry()`): the model's volumes, the pan's pose, the devices' state.
 */
import type { Pose, Volumes } from '../wasm/chahan';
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
}

export function debugState(a: { primary: World; driver: PanDriver; control: PanControl; devices: Devices; stepping: Stepping; presenting: boolean }): DebugState {
  const tool = a.devices.toolControl;
  return {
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
