/**
 * The CLI's recording format (JSON Lines, crates/chahan/src/recording.rs) as plain data.
 * Recordings are read, posed and written only by the model, through chahan.wasm
 * (`ChahanModule.openRecording`, `parseRecording`, `writeRecording`), so the page and
 * `chahan replay` accept, refuse, interpolate and write the same files (issues 11, 17). Line 1
 * is a header:
 *   {"format":"chahan-recording","version":1,"units":{"time":"s","position":"m",
 *    "orientation":"quaternion xyzw, pan-local to world"},"frame":"world, y up, gravity -y",
 *    "description":"...","hz":120}
 * (description and hz optional; other keys are kept and ignored), then one sample per line:
 *   {"t":seconds,"p":[x,y,z],"q":[x,y,z,w]}
 * with the pan floor centre in world m and the pan-local → world rotation.
 *
 * The parser refuses position jumps > 0.5 m and non-unit quaternions (as the CLI always did).
 */
import type { Pose } from './bridge.js';

export const RECORDING_FORMAT = 'chahan-recording';
export const RECORDING_VERSION = 1;
/**
 * Version 2 (crates/chahan/src/recording.rs): a cooking tool in the second hand, `"tool":
 * "spatula" | "ladle"` in the header and its world pose `"tp":[x,y,z],"tq":[x,y,z,w]` in every
 * sample. Files without a tool stay version 1.
 */
export const RECORDING_VERSION_TOOL = 2;
export const RECORDING_UNITS = { time: 's', position: 'm', orientation: 'quaternion xyzw, pan-local to world' } as const;
export const RECORDING_FRAME = 'world, y up, gravity -y';

export interface RecordingHeader {
  format: typeof RECORDING_FORMAT;
  version: number;
  units: typeof RECORDING_UNITS;
  frame: typeof RECORDING_FRAME;
  description?: string;
  hz?: number;
  [key: string]: unknown;
}

export interface Sample extends Pose {
  t: number;
  /** The tool's world pose (version 2). */
  tool?: Pose;
}

export interface Recording {
  header: RecordingHeader;
  samples: Sample[];
}

export function newHeader(extra: Record<string, unknown> = {}): RecordingHeader {
  return { format: RECORDING_FORMAT, version: RECORDING_VERSION, units: { ...RECORDING_UNITS }, frame: RECORDING_FRAME, ...extra };
}
