/**
 * The JavaScript bridge to chahan.wasm (plain extern "C" exports, no imports, no wasm-bindgen).
 *
 * Design notes:
 * - All bulk data is read through typed-array views over `memory.buffer` at the pointers the
 *   accessors return: no per-point calls across the boundary.
 * - Memory growth detaches every view (the buffer changes identity), so views are cached per
 *   (buffer, pointer, length) and re-created whenever any of the three changed. Callers must
 *   treat returned views as valid only until the next step/reset/free.
 * - Every failing status becomes a thrown `ChahanError` carrying the model's own message.
 */
import {
  type ChahanExports,
  CHAHAN_ABI_VERSION,
  Body,
  Container,
  LatticeKind,
  Model,
  Param,
  REQUIRED_EXPORTS,
  CHAHAN_OK,
  CHAHAN_RECORDING_STRIDE_TOOL,
  RECORDING_TOOL_NAMES,
} from './abi';
import { newHeader, RECORDING_VERSION_TOOL, type Recording, type Sample } from '../recording/format';

export { Body, Container, LatticeKind, Model, Param } from './abi';

export type Vec3 = [number, number, number];
export type Quat = [number, number, number, number];

/** A rigid pose in the simulation world (y up, m): floor-centre position and x,y,z,w rotation. */
export interface Pose {
  p: Vec3;
  q: Quat;
}

export interface Volumes {
  /** m³, rice at creation; the four parts always sum to it (volume closure). */
  initial: number;
  pan: number;
  air: number;
  plate: number;
  counter: number;
  /** On the cooking tool's heap (spatula blade, ladle bowl), m³; 0 without a tool. */
  tool?: number;
}

export interface SimConfig {
  container: Container;
  latticeKind: LatticeKind;
  /** Ring count n for ring lattices, spacing in m for square lattices. */
  latticeParam: number;
  model: Model;
  seed: number;
  volumeM3: number;
}

export const DEFAULT_CONFIG: SimConfig = {
  container: Container.RoundPan,
  latticeKind: LatticeKind.Ring,
  latticeParam: 16,
  model: Model.Thesis,
  seed: 1,
  volumeM3: 0.0006,
};

export class ChahanError extends Error {
  constructor(
    message: string,
    readonly code: number,
  ) {
    super(message);
    this.name = 'ChahanError';
  }
}

const utf8 = new TextDecoder('utf-8');
const utf8Encoder = new TextEncoder();

type TypedCtor<T> = {
  new (buffer: ArrayBufferLike, byteOffset: number, length: number): T;
  readonly BYTES_PER_ELEMENT: number;
};

/** One cached view; re-created when the memory's buffer, the pointer or the length changed. */
class ViewSlot<T> {
  private buffer: ArrayBufferLike | null = null;
  private ptr = -1;
  private len = -1;
  private view: T | null = null;
  constructor(private readonly ctor: TypedCtor<T>) {}
  get(memory: WebAssembly.Memory, ptr: number, len: number): T {
    const buffer = memory.buffer;
    if (this.view === null || buffer !== this.buffer || ptr !== this.ptr || len !== this.len) {
      if (len > 0 && (ptr === 0 || ptr % this.ctor.BYTES_PER_ELEMENT !== 0)) {
        throw new ChahanError(`model returned an invalid pointer ${ptr} for ${len} elements`, -2);
      }
      this.view = new this.ctor(buffer, len > 0 ? ptr : 0, len);
      this.buffer = buffer;
      this.ptr = ptr;
      this.len = len;
    }
    return this.view;
  }
}

/** Typed views of one body's buffers for the current frame. */
export interface BodyFrame {
  /** Lattice points. */
  count: number;
  /** 2 floats per point, body-local m. */
  latticeXZ: Float32Array;
  /** 1 float per point, m: the height the mesh is drawn at. */
  meshHeight: Float32Array;
  /** 3 indices per triangle. */
  triangles: Uint32Array;
  /** Existence-probability particles: 4 floats each (x, y, z, diameter), body-local m. */
  ep: Float32Array;
  epCount: number;
  /** 7 doubles: px py pz qx qy qz qw (world). */
  pose: Float64Array;
}

/** Static description of one body (does not change between steps). */
export interface BodyShape {
  spacingM: number;
  wallHeightM: number;
  /** 2 floats per vertex, body-local m, CCW seen from +y (a copy, safe to keep). */
  outlineXZ: Float32Array;
}

class BodyViews {
  readonly xz = new ViewSlot(Float32Array);
  readonly height = new ViewSlot(Float32Array);
  readonly tris = new ViewSlot(Uint32Array);
  readonly ep = new ViewSlot(Float32Array);
  readonly pose = new ViewSlot(Float64Array);
}

/**
 * A recording the model's parser refused: `message` is its own text ("line N: what is wrong",
 * as `chahan replay` prints after the file name) and `line` the 1-based line it names.
 */
export class RecordingParseError extends ChahanError {
  constructor(
    message: string,
    readonly line: number,
  ) {
    super(message, -3);
    this.name = 'RecordingParseError';
  }
}

export class ChahanModule {
  private constructor(
    readonly exports: ChahanExports,
    readonly abiVersion: number,
  ) {}

  /**
   * Instantiates chahan.wasm with no imports. `source` is a URL (browser), bytes (Node tests)
   * or an already compiled module.
   */
  static async load(source: string | URL | BufferSource | WebAssembly.Module): Promise<ChahanModule> {
    if (typeof WebAssembly === 'undefined') {
      throw new ChahanError('this browser has no WebAssembly support', -1);
    }
    let instance: WebAssembly.Instance;
    if (source instanceof WebAssembly.Module) {
      instance = await WebAssembly.instantiate(source, {});
    } else if (typeof source === 'string' || source instanceof URL) {
      const response = await fetch(source);
      if (!response.ok) {
        throw new ChahanError(`could not fetch ${String(source)}: HTTP ${response.status}`, -1);
      }
      // Streaming compile needs the application/wasm MIME type; fall back to bytes if a server
      // sends something else.
      const bytes = await response.arrayBuffer();
      instance = (await WebAssembly.instantiate(bytes, {})).instance;
    } else {
      instance = (await WebAssembly.instantiate(source, {})).instance;
    }
    return ChahanModule.fromExports(instance.exports as unknown as ChahanExports);
  }

  /** Wraps an exports object (a real instance, or a test double implementing the same ABI). */
  static fromExports(exports: ChahanExports): ChahanModule {
    const missing = REQUIRED_EXPORTS.filter((name) => !(name in exports));
    if (missing.length > 0) {
      throw new ChahanError(`chahan.wasm lacks exports: ${missing.join(', ')}`, -1);
    }
    const version = exports.chahan_abi_version() >>> 0;
    if (version !== CHAHAN_ABI_VERSION) {
      throw new ChahanError(
        `chahan.wasm has ABI version ${version}; this page needs ${CHAHAN_ABI_VERSION}`,
        -1,
      );
    }
    return new ChahanModule(exports, version);
  }

  readString(ptr: number, len: number): string {
    if (ptr === 0 || len === 0) return '';
    return utf8.decode(new Uint8Array(this.exports.memory.buffer, ptr, len));
  }

  lastCreateError(): string {
    const e = this.exports;
    return this.readString(e.chahan_last_create_error(), e.chahan_last_create_error_len() >>> 0);
  }

  createSim(config: Partial<SimConfig> = {}): ChahanSim {
    const cfg: SimConfig = { ...DEFAULT_CONFIG, ...config };
    const handle = this.exports.chahan_sim_new(
      cfg.container,
      cfg.latticeKind,
      cfg.latticeParam,
      cfg.model,
      cfg.seed >>> 0,
      cfg.volumeM3,
    );
    if (handle === 0) {
      throw new ChahanError(this.lastCreateError() || 'chahan_sim_new failed', -1);
    }
    return new ChahanSim(this, handle >>> 0, cfg);
  }

  /**
   * Replays a recording (the CLI's JSON Lines) inside the model, with a fresh simulation of the
   * given configuration, at `hz` steps per second. Returns the step count and final volumes.
   */
  replay(recordingText: string, config: Partial<SimConfig> = {}, hz = 120): { steps: number; volumes: Volumes } {
    const cfg: SimConfig = { ...DEFAULT_CONFIG, ...config };
    const e = this.exports;
    const bytes = utf8Encoder.encode(recordingText);
    const len = Math.max(bytes.length, 1);
    const textPtr = e.chahan_alloc(len) >>> 0;
    // chahan_alloc gives byte-aligned memory; over-allocate so the 5 doubles can be 8-aligned.
    const outLen = 5 * 8 + 8;
    const outRaw = e.chahan_alloc(outLen) >>> 0;
    if (textPtr === 0 || outRaw === 0) {
      throw new ChahanError('chahan_alloc failed', -1);
    }
    try {
      new Uint8Array(e.memory.buffer, textPtr, bytes.length).set(bytes);
      const outPtr = (outRaw + 7) & ~7;
      const steps = e.chahan_replay(
        textPtr,
        bytes.length,
        cfg.container,
        cfg.latticeKind,
        cfg.latticeParam,
        cfg.model,
        cfg.seed >>> 0,
        cfg.volumeM3,
        hz,
        outPtr,
      );
      const n = Number(steps);
      if (n < 0) {
        throw new ChahanError(this.lastCreateError() || `chahan_replay failed (${n})`, n);
      }
      const v = new Float64Array(e.memory.buffer, outPtr, 5);
      return { steps: n, volumes: { initial: v[0]!, pan: v[1]!, air: v[2]!, plate: v[3]!, counter: v[4]! } };
    } finally {
      e.chahan_free(textPtr, len);
      e.chahan_free(outRaw, outLen);
    }
  }

  /**
   * Reads a recording (JSON Lines) with the model's own parser, crates/chahan/src/recording.rs,
   * so the page accepts and refuses exactly the files `chahan replay` does, with the same
   * messages. The text goes into wasm memory once and the samples come back as one Float64Array
   * (8 or 15 doubles a sample), copied before the handle is freed. Throws RecordingParseError.
   *
   * The header keeps the fields the parser validated (description, tool, scene as the model
   * read it) and, after it accepted the file, any further keys of line 1 (hz, source, ...), so
   * that a parse → write round trip keeps them.
   */
  parseRecording(text: string): Recording {
    const e = this.exports;
    const bytes = utf8Encoder.encode(text);
    const len = Math.max(bytes.length, 1);
    const textPtr = e.chahan_alloc(len) >>> 0;
    if (textPtr === 0) throw new ChahanError('chahan_alloc failed', -1);
    let rec = 0;
    try {
      new Uint8Array(e.memory.buffer, textPtr, bytes.length).set(bytes);
      rec = e.chahan_recording_parse(textPtr, bytes.length) >>> 0;
      if (rec === 0) throw new ChahanError('chahan_recording_parse failed', -1);
      const status = e.chahan_recording_status(rec);
      if (status !== CHAHAN_OK) {
        const msg = this.readString(e.chahan_recording_error(rec) >>> 0, e.chahan_recording_error_len(rec) >>> 0);
        throw new RecordingParseError(msg || `chahan_recording_parse failed (${status})`, e.chahan_recording_error_line(rec) >>> 0);
      }
      const count = e.chahan_recording_sample_count(rec) >>> 0;
      const stride = e.chahan_recording_sample_stride(rec) >>> 0;
      const ptr = e.chahan_recording_samples(rec) >>> 0;
      if (ptr === 0 || ptr % 8 !== 0) throw new ChahanError(`model returned an invalid sample pointer ${ptr}`, -2);
      const flat = new Float64Array(e.memory.buffer, ptr, count * stride);
      const withTool = stride === CHAHAN_RECORDING_STRIDE_TOOL;
      const samples: Sample[] = new Array<Sample>(count);
      for (let i = 0; i < count; i++) {
        const o = i * stride;
        const s: Sample = { t: flat[o]!, p: [flat[o + 1]!, flat[o + 2]!, flat[o + 3]!], q: [flat[o + 4]!, flat[o + 5]!, flat[o + 6]!, flat[o + 7]!] };
        if (withTool) s.tool = { p: [flat[o + 8]!, flat[o + 9]!, flat[o + 10]!], q: [flat[o + 11]!, flat[o + 12]!, flat[o + 13]!, flat[o + 14]!] };
        samples[i] = s;
      }
      const description = this.readString(e.chahan_recording_description(rec) >>> 0, e.chahan_recording_description_len(rec) >>> 0);
      const sceneJson = this.readString(e.chahan_recording_scene_json(rec) >>> 0, e.chahan_recording_scene_json_len(rec) >>> 0);
      const tool = RECORDING_TOOL_NAMES[e.chahan_recording_tool_kind(rec) >>> 0];
      // The model accepted line 1 as a JSON object; its other keys are only carried along.
      let line1: Record<string, unknown> = {};
      try {
        line1 = JSON.parse(text.replace(/^\uFEFF/, '').split('\n', 1)[0]!) as Record<string, unknown>;
      } catch {
        // JSON.parse and serde_json differ only on exotica (1e400); the extras are then dropped.
      }
      const { format: _f, units: _u, frame: _fr, version: _v, description: _d, scene: _s, tool: _t, ...extra } = line1;
      void [_f, _u, _fr, _v, _d, _s, _t];
      const header = newHeader(extra);
      if (description !== '') header.description = description;
      if (tool !== undefined) {
        header.version = RECORDING_VERSION_TOOL;
        header.tool = tool;
      }
      if (sceneJson !== '') header.scene = JSON.parse(sceneJson) as unknown;
      return { header, samples };
    } finally {
      if (rec !== 0) e.chahan_recording_free(rec);
      e.chahan_free(textPtr, len);
    }
  }
}

export class ChahanSim {
  private handle: number;
  private readonly volumeView = new ViewSlot(Float64Array);
  private readonly ffView = new ViewSlot(Float32Array);
  private readonly airView = new ViewSlot(Float32Array);
  private readonly bodies = [new BodyViews(), new BodyViews(), new BodyViews()];

  constructor(
    readonly module: ChahanModule,
    handle: number,
    readonly config: SimConfig,
  ) {
    this.handle = handle;
  }

  private get e(): ChahanExports {
    return this.module.exports;
  }

  private h(): number {
    if (this.handle === 0) throw new ChahanError('simulation used after free()', -2);
    return this.handle;
  }

  private check(status: number, what: string): void {
    if (status < 0) {
      const e = this.e;
      const msg = this.module.readString(
        e.chahan_sim_last_error(this.handle) >>> 0,
        e.chahan_sim_last_error_len(this.handle) >>> 0,
      );
      throw new ChahanError(msg || `${what} failed with status ${status}`, status);
    }
  }

  get alive(): boolean {
    return this.handle !== 0;
  }

  /** Advances by dt seconds with the pan at `pose` (world) at the end of the step. */
  step(dt: number, pose: Pose): void {
    const { p, q } = pose;
    this.check(this.e.chahan_sim_step(this.h(), dt, p[0], p[1], p[2], q[0], q[1], q[2], q[3]), 'step');
  }

  /** Puts the pan at `pose` (world), at rest, without stepping: a replay's first pose. */
  teleport(pose: Pose): void {
    const { p, q } = pose;
    this.check(this.e.chahan_sim_teleport(this.h(), p[0], p[1], p[2], q[0], q[1], q[2], q[3]), 'teleport');
  }

  reset(seed: number): void {
    this.check(this.e.chahan_sim_reset(this.h(), seed >>> 0), 'reset');
  }

  /** Heaps the serving into a low mound of `radiusM` in the middle, as rice tipped into a pan. */
  heapMound(radiusM: number): void {
    this.check(this.e.chahan_sim_heap_mound(this.h(), radiusM), 'heap_mound');
  }

  setParam(param: Param, value: number): void {
    this.check(this.e.chahan_sim_set_param(this.h(), param, value), 'set_param');
  }

  getParam(param: Param): number {
    return this.e.chahan_sim_get_param(this.h(), param);
  }

  /** Simulated time so far, s. */
  time(): number {
    return this.e.chahan_sim_step_time_s(this.h());
  }

  volumes(): Volumes {
    const e = this.e;
    const v = this.volumeView.get(e.memory, e.chahan_sim_volumes(this.h()) >>> 0, 5);
    const out: Volumes = { initial: v[0]!, pan: v[1]!, air: v[2]!, plate: v[3]!, counter: v[4]! };
    // `tool` only while a tool is held (so volumes without one compare equal as before).
    if (e.chahan_sim_tool_kind?.(this.h()) && e.chahan_sim_tool_volume_m3) out.tool = e.chahan_sim_tool_volume_m3(this.h());
    return out;
  }

  /**
   * Takes up a cooking tool (1 spatula, 2 ladle; 0 puts it down) at `pose` (world, the tool
   * frame of crates/chahan/src/tool.rs). Needs a module with the tool exports.
   */
  setTool(kind: 0 | 1 | 2, pose: Pose): void {
    const e = this.e;
    if (!e.chahan_sim_set_tool) throw new Error('this chahan.wasm has no tool exports (rebuild it)');
    const { p, q } = pose;
    this.check(e.chahan_sim_set_tool(this.h(), kind, p[0], p[1], p[2], q[0], q[1], q[2], q[3]), 'set_tool');
  }

  /** Where the hand holds the tool (world), applied at the next step. */
  setToolPose(pose: Pose): void {
    const e = this.e;
    if (!e.chahan_sim_set_tool_pose) return;
    const { p, q } = pose;
    this.check(e.chahan_sim_set_tool_pose(this.h(), p[0], p[1], p[2], q[0], q[1], q[2], q[3]), 'set_tool_pose');
  }

  /** The tool held (0 none, 1 spatula, 2 ladle) and its pose after it was stopped at the pan. */
  tool(): { kind: number; pose: Pose | null } {
    const e = this.e;
    if (!e.chahan_sim_tool_kind || !e.chahan_sim_tool_pose) return { kind: 0, pose: null };
    const kind = e.chahan_sim_tool_kind(this.h()) >>> 0;
    const ptr = e.chahan_sim_tool_pose(this.h()) >>> 0;
    if (kind === 0 || ptr === 0) return { kind, pose: null };
    const v = new Float64Array(e.memory.buffer, ptr, 7);
    return { kind, pose: { p: [v[0]!, v[1]!, v[2]!], q: [v[3]!, v[4]!, v[5]!, v[6]!] } };
  }

  /** The tool heap's lattice x/z (tool frame) and mesh heights, m, as copies (this allocates). */
  toolHeap(): { xz: Float32Array; height: Float32Array } | null {
    const e = this.e;
    if (!e.chahan_sim_tool_heap_len || !e.chahan_sim_tool_heap_xz || !e.chahan_sim_tool_heap_height) return null;
    const n = e.chahan_sim_tool_heap_len(this.h()) >>> 0;
    if (n === 0) return null;
    const xzPtr = e.chahan_sim_tool_heap_xz(this.h()) >>> 0; // allocates: read it first
    const hPtr = e.chahan_sim_tool_heap_height(this.h()) >>> 0;
    return { xz: new Float32Array(e.memory.buffer, xzPtr, 2 * n).slice(), height: new Float32Array(e.memory.buffer, hPtr, n).slice() };
  }

  latticeLen(body: Body): number {
    return this.e.chahan_sim_lattice_len(this.h(), body) >>> 0;
  }

  shape(body: Body): BodyShape {
    const e = this.e;
    const h = this.h();
    const n = e.chahan_sim_outline_len(h, body) >>> 0;
    const ptr = e.chahan_sim_outline_xz(h, body) >>> 0;
    return {
      spacingM: e.chahan_sim_spacing_m(h, body),
      wallHeightM: e.chahan_sim_wall_height_m(h, body),
      outlineXZ: n > 0 ? new Float32Array(e.memory.buffer, ptr, 2 * n).slice() : new Float32Array(0),
    };
  }

  /** Views of one body's per-frame buffers; valid until the next step/reset/free. */
  body(body: Body): BodyFrame {
    const e = this.e;
    const h = this.h();
    const mem = e.memory;
    const slots = this.bodies[body]!;
    const count = e.chahan_sim_lattice_len(h, body) >>> 0;
    const triCount = e.chahan_sim_triangle_count(h, body) >>> 0;
    const epCount = e.chahan_sim_ep_count(h, body) >>> 0;
    // Read all pointers first: none of these accessors allocates, so the buffer is stable now.
    const xzPtr = e.chahan_sim_lattice_xz(h, body) >>> 0;
    const hPtr = e.chahan_sim_mesh_height(h, body) >>> 0;
    const tPtr = e.chahan_sim_triangles(h, body) >>> 0;
    const epPtr = e.chahan_sim_ep_particles(h, body) >>> 0;
    const posePtr = e.chahan_sim_body_pose(h, body) >>> 0;
    return {
      count,
      latticeXZ: slots.xz.get(mem, xzPtr, 2 * count),
      meshHeight: slots.height.get(mem, hPtr, count),
      triangles: slots.tris.get(mem, tPtr, 3 * triCount),
      ep: slots.ep.get(mem, epPtr, 4 * epCount),
      epCount,
      pose: slots.pose.get(mem, posePtr, 7),
    };
  }

  /** Free-fall particles: 4 floats each (x, y, z, diameter), world m. */
  freeFall(): { count: number; data: Float32Array } {
    const e = this.e;
    const h = this.h();
    const count = e.chahan_sim_ff_count(h) >>> 0;
    return { count, data: this.ffView.get(e.memory, e.chahan_sim_ff_particles(h) >>> 0, 4 * count) };
  }

  /** Airborne rice of a toss as grains: 4 floats each (x, y, z, diameter), world m. */
  airborne(): { count: number; data: Float32Array } {
    const e = this.e;
    const h = this.h();
    const count = e.chahan_sim_air_count(h) >>> 0;
    return { count, data: this.airView.get(e.memory, e.chahan_sim_air_particles(h) >>> 0, 4 * count) };
  }

  free(): void {
    if (this.handle !== 0) {
      this.e.chahan_sim_free(this.handle);
      this.handle = 0;
    }
  }
}
