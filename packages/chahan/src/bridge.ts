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
  type HeatField,
  Container,
  LatticeKind,
  Model,
  Param,
  REQUIRED_EXPORTS,
  CHAHAN_OK,
  BODY_EVERYWHERE,
  INGREDIENT_NAMES,
  INGREDIENT_SHAPES,
  type IngredientShape,
  CHAHAN_RECORDING_STRIDE,
  CHAHAN_RECORDING_STRIDE_TOOL,
  RECORDING_TOOL_NAMES,
} from './abi.js';
import { newHeader, RECORDING_VERSION_TOOL, type Recording, type Sample } from './recording.js';

export { Body, Container, HeatField, LatticeKind, Model, Param } from './abi.js';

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
  /** 1 double per point, m: the rice heights the model computes with (what to measure). */
  height: Float64Array;
  /** 3 indices per triangle. */
  triangles: Uint32Array;
  /** Existence-probability particles: 4 floats each (x, y, z, diameter), body-local m. */
  ep: Float32Array;
  epCount: number;
  /** 7 doubles: px py pz qx qy qz qw (world). */
  pose: Float64Array;
  /** 1 byte per existence-probability particle: the ingredient kind it is drawn as (0 rice). */
  epKinds: Uint8Array;
}

/** Particles in the world frame (free fall, airborne): x, y, z, diameter each, and their kinds. */
export interface ParticleFrame {
  count: number;
  /** 4 floats per particle: x, y, z, diameter, world m. */
  data: Float32Array;
  /** 1 byte per particle: the ingredient kind it is drawn as (0 rice). */
  kinds: Uint8Array;
}

/** One ingredient preset of the model (chahan_ingredient_*): what it is and how it is drawn. */
export interface IngredientPreset {
  /** The preset index, the kind the *_kinds views give. */
  kind: number;
  name: string;
  /** 0xRRGGBB. */
  colour: number;
  /** A typical piece's size, m. */
  sizeM: number;
  shape: IngredientShape;
}

/** Static description of one body (does not change between steps). */
export interface BodyShape {
  spacingM: number;
  /** Floor area each lattice point stands for, m² (equal cells; not spacing² on ring lattices). */
  cellAreaM2: number;
  wallHeightM: number;
  /** 2 floats per vertex, body-local m, CCW seen from +y (a copy, safe to keep). */
  outlineXZ: Float32Array;
}

class BodyViews {
  readonly xz = new ViewSlot(Float32Array);
  readonly height = new ViewSlot(Float32Array);
  readonly riceHeight = new ViewSlot(Float64Array);
  readonly tris = new ViewSlot(Uint32Array);
  readonly ep = new ViewSlot(Float32Array);
  readonly pose = new ViewSlot(Float64Array);
  readonly epKinds = new ViewSlot(Uint8Array);
}

/**
 * One ingredient of a recording's scene (`"ingredients":[{"name":"egg","volume_m3":5e-5,
 * "at":[x,z],"radius_m":0.06,"time_s":T}]`, as the model read it): laid on the rice before the
 * first step, or with `timeS` poured in at that time (crates/chahan/src/io/replay.rs).
 */
export interface SceneIngredient {
  name: string;
  /** The preset index (-1 for a name this module does not know; the model refuses those first). */
  kind: number;
  volumeM3: number;
  at: [number, number];
  radiusM: number;
  timeS?: number;
}

/** The scene's ingredients (RecordedScene::to_json's "ingredients"), pours sorted by time. */
export function sceneIngredients(scene: Record<string, unknown> | undefined, presets: readonly IngredientPreset[]): SceneIngredient[] {
  const list = scene?.ingredients;
  if (!Array.isArray(list)) return [];
  const out: SceneIngredient[] = [];
  for (const g of list as Record<string, unknown>[]) {
    const name = String(g.name);
    const at = Array.isArray(g.at) ? (g.at as number[]) : [0, 0];
    const item: SceneIngredient = { name, kind: presets.findIndex((p) => p.name === name), volumeM3: Number(g.volume_m3), at: [Number(at[0]), Number(at[1])], radiusM: Number(g.radius_m) };
    if (typeof g.time_s === 'number') item.timeS = g.time_s;
    out.push(item);
  }
  // Laid ones first (in order), then the pours by time, as replay.rs does.
  return [...out.filter((g) => g.timeS === undefined), ...out.filter((g) => g.timeS !== undefined).sort((a, b) => a.timeS! - b.timeS!)];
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

/** Where chahan.wasm comes from: see ChahanModule.load. */
export type WasmSource =
  | string
  | URL
  | ArrayBuffer
  | ArrayBufferView
  | Response
  | WebAssembly.Module
  | Promise<string | URL | ArrayBuffer | ArrayBufferView | Response | WebAssembly.Module>;

/** A value for an error message: its type and, for short values, the value (`NaN`, `the string "abc"`, `an array of 3`). */
export function describeValue(v: unknown): string {
  if (v === null) return 'null';
  if (v === undefined) return 'undefined';
  if (typeof v === 'number') return Number.isNaN(v) ? 'NaN' : `${v}`;
  if (typeof v === 'string') return `the string ${JSON.stringify(v.length > 40 ? v.slice(0, 40) + '…' : v)}`;
  if (typeof v === 'bigint' || typeof v === 'boolean') return `${typeof v} ${String(v)}`;
  if (Array.isArray(v)) return `an array of ${v.length}`;
  if (typeof v === 'function') return 'a function';
  const name = (v as object).constructor?.name;
  return name && name !== 'Object' ? `a ${name}` : 'an object';
}

async function fetchBytes(url: string | URL): Promise<BufferSource> {
  const href = String(url);
  // Node: fetch() cannot read file: URLs; read the file instead. (getBuiltinModule, not an
  // import, so that bundlers see no node: module.)
  const proc = (globalThis as { process?: { getBuiltinModule?: (id: string) => unknown } }).process;
  if (href.startsWith('file:') && typeof proc?.getBuiltinModule === 'function') {
    const fs = proc.getBuiltinModule('node:fs') as { readFileSync(p: URL): Uint8Array<ArrayBuffer> };
    try {
      return fs.readFileSync(new URL(href));
    } catch (e) {
      throw new ChahanError(`could not read ${href}: ${(e as Error).message}`, -1);
    }
  }
  let response: Response;
  try {
    response = await fetch(url);
  } catch (e) {
    throw new ChahanError(`could not fetch ${href}: ${(e as Error).message}`, -1);
  }
  if (!response.ok) {
    throw new ChahanError(`could not fetch ${href}: HTTP ${response.status}`, -1);
  }
  // Streaming compile needs the application/wasm MIME type; bytes work with any server.
  return response.arrayBuffer();
}

async function instantiateBytes(bytes: BufferSource, what: string): Promise<WebAssembly.WebAssemblyInstantiatedSource> {
  try {
    return await WebAssembly.instantiate(bytes, {});
  } catch (e) {
    throw new ChahanError(`${what} is not a loadable chahan.wasm: ${(e as Error).message}`, -1);
  }
}

export class ChahanModule {
  private presets: readonly IngredientPreset[] | null = null;

  private constructor(
    readonly exports: ChahanExports,
    readonly abiVersion: number,
  ) {}

  /**
   * Instantiates chahan.wasm with no imports. `source` is a URL or URL string (fetched; a
   * `file:` URL is read from disk under Node), the module's bytes (ArrayBuffer or a typed
   * array, e.g. Node's Buffer), a fetch `Response` (or a promise of one), or an already
   * compiled `WebAssembly.Module`.
   */
  static async load(source: WasmSource): Promise<ChahanModule> {
    if (typeof WebAssembly === 'undefined') {
      throw new ChahanError('this browser has no WebAssembly support', -1);
    }
    const resolved: unknown = await source;
    let instance: WebAssembly.Instance;
    if (resolved instanceof WebAssembly.Module) {
      instance = await WebAssembly.instantiate(resolved, {});
    } else if (typeof resolved === 'string' || resolved instanceof URL) {
      const bytes = await fetchBytes(resolved);
      instance = (await instantiateBytes(bytes, String(resolved))).instance;
    } else if (typeof Response !== 'undefined' && resolved instanceof Response) {
      if (!resolved.ok) throw new ChahanError(`could not fetch ${resolved.url || 'chahan.wasm'}: HTTP ${resolved.status}`, -1);
      instance = (await instantiateBytes(await resolved.arrayBuffer(), resolved.url || 'the response')).instance;
    } else if (resolved instanceof ArrayBuffer || ArrayBuffer.isView(resolved)) {
      instance = (await instantiateBytes(resolved as BufferSource, 'the given bytes')).instance;
    } else {
      throw new ChahanError(
        `ChahanModule.load: the wasm source must be a URL, a URL string, an ArrayBuffer or typed array, a Response or a WebAssembly.Module; got ${describeValue(resolved)}`,
        -1,
      );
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

  /**
   * The model's ingredient presets by kind (0 rice, 1 egg, 2 scallion, 3 ham): colour, piece
   * size and shape read from the ABI once, frozen.
   */
  get ingredientPresets(): readonly IngredientPreset[] {
    if (this.presets) return this.presets;
    const e = this.exports;
    const n = e.chahan_ingredient_kind_count() >>> 0;
    const out: IngredientPreset[] = [];
    for (let k = 0; k < n; k++) {
      const shape = e.chahan_ingredient_shape(k) >>> 0;
      out.push(
        Object.freeze({
          kind: k,
          name: INGREDIENT_NAMES[k] ?? `kind ${k}`,
          colour: e.chahan_ingredient_colour_rgb(k) >>> 0,
          sizeM: e.chahan_ingredient_size_m(k),
          shape: INGREDIENT_SHAPES[shape] ?? 'grain',
        }),
      );
    }
    this.presets = Object.freeze(out);
    return this.presets;
  }

  /** The kind of an ingredient's name ('egg' → 1), or -1 for a name the model does not have. */
  ingredientKind(name: string): number {
    return this.ingredientPresets.findIndex((p) => p.name === name);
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

  /** `bytes` of wasm memory for one call (`run` gets the pointer, byte-aligned), freed after it. */
  withAlloc<T>(bytes: number, run: (ptr: number) => T): T {
    const e = this.exports;
    const len = Math.max(bytes, 1);
    const ptr = e.chahan_alloc(len) >>> 0;
    if (ptr === 0) throw new ChahanError('chahan_alloc failed', -1);
    try {
      return run(ptr);
    } finally {
      e.chahan_free(ptr, len);
    }
  }

  /** Copies `bytes` into wasm memory for one call; `run` gets the pointer and length. */
  private withBytes<T>(bytes: Uint8Array, run: (ptr: number, len: number) => T): T {
    return this.withAlloc(bytes.length, (ptr) => {
      new Uint8Array(this.exports.memory.buffer, ptr, bytes.length).set(bytes);
      return run(ptr, bytes.length);
    });
  }

  /**
   * Reads a recording (JSON Lines) with the model's own parser, crates/chahan/src/recording.rs,
   * and keeps it in the model: a replay asks it for each step's pose (`poseAt`, as `chahan
   * replay` does), so the page has no copy of the interpolation. Throws RecordingParseError
   * with the parser's message. Free it with `free()`.
   */
  openRecording(text: string): ModelRecording {
    const e = this.exports;
    const rec = this.withBytes(utf8Encoder.encode(text), (ptr, len) => e.chahan_recording_parse(ptr, len) >>> 0);
    return ModelRecording.adopt(this, rec);
  }

  /**
   * Reads a recording as plain data (samples, description, tool, the scene as the model read
   * it): the model's parser, copied out and freed.
   */
  parseRecording(text: string): Recording {
    const rec = this.openRecording(text);
    try {
      return rec.toRecording();
    } finally {
      rec.free();
    }
  }

  /**
   * The recording as the model writes it (`Recording::to_jsonl`, the CLI's bytes), refused with
   * a ChahanError naming the sample unless `chahan replay` would read it back.
   */
  writeRecording(rec: Recording): string {
    const e = this.exports;
    const tool = TOOL_CODES[rec.header.tool as string] ?? 0;
    const stride = tool !== 0 ? CHAHAN_RECORDING_STRIDE_TOOL : CHAHAN_RECORDING_STRIDE;
    const flat = new Float64Array(rec.samples.length * stride);
    rec.samples.forEach((s, i) => {
      flat.set([s.t, ...s.p, ...s.q], i * stride);
      if (tool !== 0) flat.set(s.tool ? [...s.tool.p, ...s.tool.q] : [Number.NaN], i * stride + 8);
    });
    const description = utf8Encoder.encode(rec.header.description ?? '');
    const scene = utf8Encoder.encode(rec.header.scene === undefined ? '' : JSON.stringify(rec.header.scene));
    // One allocation: the samples (8-aligned), then the description, then the scene.
    const handle = this.withAlloc(flat.byteLength + 8 + description.length + scene.length, (ptr) => {
      const aligned = (ptr + 7) & ~7;
      new Float64Array(e.memory.buffer, aligned, flat.length).set(flat);
      const descriptionPtr = aligned + flat.byteLength;
      const scenePtr = descriptionPtr + description.length;
      new Uint8Array(e.memory.buffer, descriptionPtr, description.length).set(description);
      new Uint8Array(e.memory.buffer, scenePtr, scene.length).set(scene);
      return e.chahan_recording_new(aligned, rec.samples.length, stride, tool, descriptionPtr, description.length, scenePtr, scene.length) >>> 0;
    });
    const model = ModelRecording.adopt(this, handle);
    try {
      return model.toJsonl();
    } finally {
      model.free();
    }
  }
}

/** chahan_recording_tool_kind codes by the header's "tool" names. */
const TOOL_CODES: Record<string, number> = Object.fromEntries(Object.entries(RECORDING_TOOL_NAMES).map(([code, name]) => [name, Number(code)]));

/**
 * A recording held by the model (a `ChahanRecording*`): its poses, step count and text come
 * from crates/chahan/src/recording.rs and replay.rs, so a live replay feeds the model exactly
 * the poses `chahan replay` does. One call per pose, never per sample.
 */
export class ModelRecording {
  readonly description: string;
  /** 0 none, 1 spatula, 2 ladle. */
  readonly toolKind: 0 | 1 | 2;
  /** The header's scene as the model read it (RecordedScene::to_json), or undefined. */
  readonly scene: Record<string, unknown> | undefined;
  /** The last sample's time, s (Recording::duration_s). */
  readonly duration: number;
  /** The scene's ingredients: laid before the first step, or poured at `timeS` (sorted). */
  readonly ingredients: readonly SceneIngredient[];
  private handle: number;
  /** 7 doubles of wasm memory the pose calls write into (8-aligned inside a byte allocation). */
  private readonly scratch: number;
  private readonly scratchRaw: number;

  private constructor(
    private readonly module: ChahanModule,
    handle: number,
  ) {
    const e = module.exports;
    this.handle = handle;
    this.description = module.readString(e.chahan_recording_description(handle) >>> 0, e.chahan_recording_description_len(handle) >>> 0);
    this.toolKind = (e.chahan_recording_tool_kind(handle) >>> 0) as 0 | 1 | 2;
    const scene = module.readString(e.chahan_recording_scene_json(handle) >>> 0, e.chahan_recording_scene_json_len(handle) >>> 0);
    this.scene = scene !== '' ? (JSON.parse(scene) as Record<string, unknown>) : undefined;
    this.duration = e.chahan_recording_duration_s(handle);
    this.ingredients = sceneIngredients(this.scene, module.ingredientPresets);
    this.scratchRaw = e.chahan_alloc(SCRATCH_BYTES) >>> 0;
    this.scratch = (this.scratchRaw + 7) & ~7;
  }

  /** Takes over a handle from chahan_recording_parse/new: throws (and frees it) if refused. */
  static adopt(module: ChahanModule, handle: number): ModelRecording {
    const e = module.exports;
    if (handle === 0) throw new ChahanError('the model returned no recording handle', -1);
    const status = e.chahan_recording_status(handle);
    if (status !== CHAHAN_OK) {
      const msg = module.readString(e.chahan_recording_error(handle) >>> 0, e.chahan_recording_error_len(handle) >>> 0);
      const line = e.chahan_recording_error_line(handle) >>> 0;
      e.chahan_recording_free(handle);
      if (line > 0) throw new RecordingParseError(msg, line);
      throw new ChahanError(msg || `the recording was refused (${status})`, status);
    }
    return new ModelRecording(module, handle);
  }

  private h(): number {
    if (this.handle === 0) throw new ChahanError('recording used after free()', -2);
    return this.handle;
  }

  private check(status: number): void {
    if (status === CHAHAN_OK) return;
    const e = this.module.exports;
    throw new ChahanError(this.module.readString(e.chahan_recording_last_error(this.handle) >>> 0, e.chahan_recording_last_error_len(this.handle) >>> 0), status);
  }

  private pose(): Pose {
    const v = new Float64Array(this.module.exports.memory.buffer, this.scratch, 7);
    return { p: [v[0]!, v[1]!, v[2]!], q: [v[3]!, v[4]!, v[5]!, v[6]!] };
  }

  /** The pan's pose at recording time `t`, s (Recording::pose_at); a NaN time throws. */
  poseAt(t: number): Pose {
    this.check(this.module.exports.chahan_recording_pose_at(this.h(), t, this.scratch));
    return this.pose();
  }

  /** The tool's pose at `t` (Recording::tool_pose_at), or null for a recording without a tool. */
  toolPoseAt(t: number): Pose | null {
    if (this.toolKind === 0) return null;
    this.check(this.module.exports.chahan_recording_tool_pose_at(this.h(), t, this.scratch));
    return this.pose();
  }

  /** Steps of 1/hz that cover the recording (replay::step_count); a rate out of range throws. */
  stepCount(hz: number): number {
    const n = Number(this.module.exports.chahan_recording_step_count(this.h(), hz));
    if (n < 0) this.check(n);
    return n;
  }

  /** The recording as JSON Lines, as the CLI writes it (Recording::to_jsonl). */
  toJsonl(): string {
    const e = this.module.exports;
    const ptr = e.chahan_recording_jsonl(this.h()) >>> 0;
    return this.module.readString(ptr, e.chahan_recording_jsonl_len(this.h()) >>> 0);
  }

  /**
   * Sets up `sim` as `chahan replay` does before its first step (crates/chahan/src/io/replay.rs):
   * the pan at the first pose at rest, the tool taken up, then the model's own `scene_due` at
   * step 0 (heat turned on, untimed ingredients laid). Returns the pours still to come, in the
   * order of their times (`due` pours them, with the burner settings, before their steps).
   */
  begin(sim: ChahanSim): SceneIngredient[] {
    sim.teleport(this.poseAt(0));
    if (this.toolKind !== 0) sim.setTool(this.toolKind, this.toolPoseAt(0)!);
    for (const g of this.ingredients) kindOrFail(g);
    sim.sceneDue(this.h(), 0, 60);
    return this.ingredients.filter((g) => g.timeS !== undefined).sort((a, b) => a.timeS! - b.timeS!);
  }

  /**
   * Before step k (1-based) of `dt` s: what the scene has due then (pours, burner settings),
   * applied by the model's own `replay::scene_due`, so every target times it alike.
   */
  due(sim: ChahanSim, k: number, dt: number): void {
    sim.sceneDue(this.h(), k, 1 / dt);
  }

  /** The samples and header fields as plain data (copied). */
  toRecording(): Recording {
    const e = this.module.exports;
    const h = this.h();
    const count = e.chahan_recording_sample_count(h) >>> 0;
    const stride = e.chahan_recording_sample_stride(h) >>> 0;
    const ptr = e.chahan_recording_samples(h) >>> 0;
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
    const header = newHeader();
    if (this.description !== '') header.description = this.description;
    if (this.toolKind !== 0) {
      header.version = RECORDING_VERSION_TOOL;
      header.tool = RECORDING_TOOL_NAMES[this.toolKind];
    }
    if (this.scene !== undefined) header.scene = this.scene;
    return { header, samples };
  }

  free(): void {
    if (this.handle === 0) return;
    const e = this.module.exports;
    e.chahan_recording_free(this.handle);
    e.chahan_free(this.scratchRaw, SCRATCH_BYTES);
    this.handle = 0;
  }
}

const SCRATCH_BYTES = 7 * 8 + 8;

function kindOrFail(g: SceneIngredient): number {
  if (g.kind < 0) throw new ChahanError(`the recording's scene has an ingredient ${JSON.stringify(g.name)} this chahan.wasm does not know`, -1);
  return g.kind;
}

/** Values of chahan_sim_heat_report (chahan.h's CHAHAN_HEAT_REPORT_LEN). */
export const HEAT_REPORT_LEN = 20;

export class ChahanSim {
  private handle: number;
  private readonly volumeView = new ViewSlot(Float64Array);
  private readonly ffView = new ViewSlot(Float32Array);
  private readonly airView = new ViewSlot(Float32Array);
  private readonly ffKindsView = new ViewSlot(Uint8Array);
  private readonly airKindsView = new ViewSlot(Uint8Array);
  private readonly surfaceTView = new ViewSlot(Float32Array);
  private readonly surfaceBView = new ViewSlot(Float32Array);
  private readonly bodies = [new BodyViews(), new BodyViews(), new BodyViews()];
  private readonly fieldViews: ViewSlot<Float64Array>[][] = [];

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

  /** The model's `replay::scene_due` for recording handle `rec` before step k at `hz` (ModelRecording.begin/due). */
  sceneDue(rec: number, k: number, hz: number): void {
    this.check(this.e.chahan_sim_recording_ingredients_due(this.h(), rec, BigInt(k), hz), 'scene_due');
  }

  // ---- heat (issue 19) ----

  /** Turns heat on before the first step: burner W; pan, food and room °C. Refused (ChahanError with the model's reason) once stepped, twice, or for a bad value. */
  enableHeat(burnerW: number, panC: number, foodC: number, roomC: number): void {
    this.check(this.e.chahan_sim_enable_heat(this.h(), burnerW, panC, foodC, roomC), 'enable_heat');
  }

  /** Sets the burner, W; refused with heat off or a bad power. */
  setBurner(powerW: number): void {
    this.check(this.e.chahan_sim_set_burner(this.h(), powerW), 'set_burner');
  }

  /** The model's heat report (HEAT_REPORT_LEN values, chahan.h's order), a copy; null with heat off. */
  heatReport(): Float64Array | null {
    const ptr = this.e.chahan_sim_heat_report(this.h()) >>> 0;
    if (ptr === 0) return null;
    return new Float64Array(this.e.memory.buffer, ptr, HEAT_REPORT_LEN).slice();
  }

  /** View: each pan point's top-layer temperature, °C; null with heat off. */
  surfaceTemperature(): Float32Array | null {
    const ptr = this.e.chahan_sim_surface_temperature(this.h()) >>> 0;
    if (ptr === 0) return null;
    return this.surfaceTView.get(this.e.memory, ptr, this.e.chahan_sim_lattice_len(this.h(), 0) >>> 0);
  }

  /** View: each pan point's top-layer browning index; null with heat off. */
  surfaceBrowning(): Float32Array | null {
    const ptr = this.e.chahan_sim_surface_browning(this.h()) >>> 0;
    if (ptr === 0) return null;
    return this.surfaceBView.get(this.e.memory, ptr, this.e.chahan_sim_lattice_len(this.h(), 0) >>> 0);
  }

  /** The field (for fieldContent) carrying heat quantity `which`, or -1 with heat off. */
  heatField(which: HeatField): number {
    return this.e.chahan_sim_heat_field(this.h(), which >>> 0);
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

  /**
   * The scene this simulation runs in, at `hz` steps a second, as a recording header's
   * "scene" (JSON text written by the model): a recording made here replays in it.
   */
  sceneJson(hz: number): string {
    const e = this.e;
    this.check(e.chahan_sim_write_scene(this.h(), hz), 'write_scene');
    return this.module.readString(e.chahan_sim_scene_json(this.h()) >>> 0, e.chahan_sim_scene_json_len(this.h()) >>> 0);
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
      cellAreaM2: e.chahan_sim_cell_area_m2(h, body),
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
    const riceHPtr = e.chahan_sim_height(h, body) >>> 0;
    const tPtr = e.chahan_sim_triangles(h, body) >>> 0;
    const epPtr = e.chahan_sim_ep_particles(h, body) >>> 0;
    const posePtr = e.chahan_sim_body_pose(h, body) >>> 0;
    const kindsPtr = e.chahan_sim_ep_kinds(h, body) >>> 0;
    return {
      count,
      latticeXZ: slots.xz.get(mem, xzPtr, 2 * count),
      meshHeight: slots.height.get(mem, hPtr, count),
      height: slots.riceHeight.get(mem, riceHPtr, count),
      triangles: slots.tris.get(mem, tPtr, 3 * triCount),
      ep: slots.ep.get(mem, epPtr, 4 * epCount),
      epCount,
      pose: slots.pose.get(mem, posePtr, 7),
      epKinds: slots.epKinds.get(mem, kindsPtr, epCount),
    };
  }

  /**
   * Registers a field that rides on the rice (an ingredient's share, heat): one value per pan
   * lattice point (unit of your choosing); every stage carries it with the rice, conserved.
   * Returns the field's index.
   */
  addField(values: Float64Array): number {
    const e = this.e;
    const h = this.h();
    const status = this.module.withAlloc(values.byteLength + 8, (raw) => {
      const ptr = (raw + 7) & ~7;
      new Float64Array(e.memory.buffer, ptr, values.length).set(values);
      return e.chahan_sim_add_field(h, ptr, values.length);
    });
    this.check(status, 'add_field');
    return status;
  }

  fieldCount(): number {
    return this.e.chahan_sim_field_count(this.h()) >>> 0;
  }

  /** The field over every body, the tool and the air: unit x m^3 (conserved). */
  fieldTotal(field: number): number {
    return this.e.chahan_sim_field_total(this.h(), field);
  }

  /** The field's content per lattice point of a body, unit x m of height; valid until the next step. */
  fieldContent(body: Body, field: number): Float64Array {
    const e = this.e;
    const h = this.h();
    const count = e.chahan_sim_lattice_len(h, body) >>> 0;
    const ptr = e.chahan_sim_field_content(h, body, field) >>> 0;
    if (ptr === 0) throw new ChahanError(`no field ${field} on body ${body}`, -1);
    const slots = (this.fieldViews[body] ??= []);
    const slot = (slots[field] ??= new ViewSlot(Float64Array));
    return slot.get(e.memory, ptr, count);
  }

  /** Free-fall particles: 4 floats each (x, y, z, diameter), world m, and their kinds. */
  freeFall(): ParticleFrame {
    const e = this.e;
    const h = this.h();
    const count = e.chahan_sim_ff_count(h) >>> 0;
    const ptr = e.chahan_sim_ff_particles(h) >>> 0;
    const kinds = e.chahan_sim_ff_kinds(h) >>> 0;
    return { count, data: this.ffView.get(e.memory, ptr, 4 * count), kinds: this.ffKindsView.get(e.memory, kinds, count) };
  }

  /** Airborne rice of a toss as grains: 4 floats each (x, y, z, diameter), world m, and their kinds. */
  airborne(): ParticleFrame {
    const e = this.e;
    const h = this.h();
    const count = e.chahan_sim_air_count(h) >>> 0;
    const ptr = e.chahan_sim_air_particles(h) >>> 0;
    const kinds = e.chahan_sim_air_kinds(h) >>> 0;
    return { count, data: this.airView.get(e.memory, ptr, 4 * count), kinds: this.airKindsView.get(e.memory, kinds, count) };
  }

  // ---- ingredients (issue 18): kinds are the model's preset indices (ChahanModule.ingredientPresets) ----

  /**
   * Lays `volumeM3` of ingredient `kind` on top of the pan's rice over the disc of `radiusM`
   * around pan-frame (x, z), before the first step. Refused (ChahanError with the model's
   * reason, nothing changed) for an unknown kind, rice, a volume that is not positive or does
   * not fit, a disc off the floor, or after the first step.
   */
  layIngredient(kind: number, volumeM3: number, x: number, z: number, radiusM: number): void {
    this.check(this.e.chahan_sim_lay_ingredient(this.h(), kind >>> 0, volumeM3, x, z, radiusM), 'lay_ingredient');
  }

  /**
   * Pours `volumeM3` of ingredient `kind` into the pan: free-fall particles dropped 5 cm above
   * the rim over the disc of `radiusM` around pan-frame (x, z); they land and join the heap.
   * Refused like layIngredient (any time).
   */
  pourIngredient(kind: number, volumeM3: number, x: number, z: number, radiusM: number): void {
    this.check(this.e.chahan_sim_add_ingredient(this.h(), kind >>> 0, volumeM3, x, z, radiusM), 'add_ingredient');
  }

  /** The field carrying ingredient `kind` (for fieldContent), or -1 if it was never added. */
  ingredientField(kind: number): number {
    return this.e.chahan_sim_ingredient_field(this.h(), kind >>> 0);
  }

  /** Ingredient `kind`'s Lacey mixing index over a body's rice (pan or plate); NaN where undefined. */
  ingredientLacey(kind: number, body: Body): number {
    return this.e.chahan_sim_ingredient_lacey(this.h(), kind >>> 0, body);
  }

  /** Ingredient `kind`'s volume on a body, or with BODY_EVERYWHERE (3) everywhere, m³; 0 if never added. */
  ingredientVolume(kind: number, body: Body | typeof BODY_EVERYWHERE): number {
    return this.e.chahan_sim_ingredient_volume(this.h(), kind >>> 0, body);
  }

  /**
   * Ingredient `kind`'s share of the rice per point of a body (content / height, 0 where there
   * is no rice or it was never added), written into `out` (one per lattice point; allocated
   * when not given or of the wrong length). Two views read, no call per point.
   */
  ingredientShare(kind: number, body: Body, out?: Float64Array): Float64Array {
    const n = this.e.chahan_sim_lattice_len(this.h(), body) >>> 0;
    const share = out && out.length === n ? out : new Float64Array(n);
    const field = this.ingredientField(kind);
    if (field < 0) return share.fill(0);
    const content = this.fieldContent(body, field);
    const height = this.body(body).height;
    for (let i = 0; i < n; i++) {
      const hi = height[i]!;
      share[i] = hi > 1e-9 ? content[i]! / hi : 0;
    }
    return share;
  }

  free(): void {
    if (this.handle !== 0) {
      this.e.chahan_sim_free(this.handle);
      this.handle = 0;
    }
  }
}
