/**
 * The CLI's recording format (JSON Lines): a header line
 *   {"format":"chahan-recording","version":1, ...}
 * then one sample per line
 *   {"t":seconds,"p":[x,y,z],"q":[x,y,z,w]}
 * with the pan pose in the sim world (y up, m; q rotates pan-local into world).
 * Header fields other than format/version are kept as-is so a round trip loses nothing.
 */
import type { Pose, Quat, Vec3 } from '../wasm/chahan';

export const RECORDING_FORMAT = 'chahan-recording';
export const RECORDING_VERSION = 1;

export interface RecordingHeader {
  format: typeof RECORDING_FORMAT;
  version: number;
  [key: string]: unknown;
}

export interface Sample extends Pose {
  t: number;
}

export interface Recording {
  header: RecordingHeader;
  samples: Sample[];
}

export class RecordingParseError extends Error {
  constructor(
    message: string,
    readonly line: number,
  ) {
    super(`recording line ${line}: ${message}`);
    this.name = 'RecordingParseError';
  }
}

function isNumArray(v: unknown, n: number): v is number[] {
  return Array.isArray(v) && v.length === n && v.every((x) => typeof x === 'number');
}

export function parseRecording(text: string): Recording {
  const lines = text.split(/\r?\n/);
  let header: RecordingHeader | null = null;
  const samples: Sample[] = [];
  for (let i = 0; i < lines.length; i++) {
    const raw = lines[i]!.trim();
    if (raw === '') continue;
    const lineNo = i + 1;
    let obj: unknown;
    try {
      obj = JSON.parse(raw);
    } catch (e) {
      throw new RecordingParseError(`not JSON (${(e as Error).message})`, lineNo);
    }
    if (typeof obj !== 'object' || obj === null || Array.isArray(obj)) {
      throw new RecordingParseError('expected a JSON object', lineNo);
    }
    const o = obj as Record<string, unknown>;
    if (!header) {
      if (o.format !== RECORDING_FORMAT) {
        throw new RecordingParseError(`first line must be a header with "format":"${RECORDING_FORMAT}"`, lineNo);
      }
      if (o.version !== RECORDING_VERSION) {
        throw new RecordingParseError(`unsupported version ${String(o.version)} (this page reads ${RECORDING_VERSION})`, lineNo);
      }
      header = o as RecordingHeader;
      continue;
    }
    if (typeof o.t !== 'number' || !isNumArray(o.p, 3) || !isNumArray(o.q, 4)) {
      throw new RecordingParseError('expected {"t":number,"p":[x,y,z],"q":[x,y,z,w]}', lineNo);
    }
    const prev = samples[samples.length - 1];
    if (prev && !(o.t >= prev.t)) {
      throw new RecordingParseError(`time ${o.t} is before the previous sample's ${prev.t}`, lineNo);
    }
    samples.push({ t: o.t, p: o.p as Vec3, q: o.q as Quat });
  }
  if (!header) throw new RecordingParseError('empty recording (no header line)', 1);
  return { header, samples };
}

export function serialiseRecording(rec: Recording): string {
  const out = [JSON.stringify({ ...rec.header, format: RECORDING_FORMAT, version: RECORDING_VERSION })];
  for (const s of rec.samples) {
    // JSON.stringify writes the shortest string that parses back to the same double.
    out.push(JSON.stringify({ t: s.t, p: s.p, q: s.q }));
  }
  return out.join('\n') + '\n';
}

export function newHeader(extra: Record<string, unknown> = {}): RecordingHeader {
  return { format: RECORDING_FORMAT, version: RECORDING_VERSION, ...extra };
}
