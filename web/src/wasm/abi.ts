/**
 * Constants and export signatures of the Chahan C ABI (crates/chahan-capi/include/chahan.h).
 *
 * Kept as a plain mirror of the header so a reviewer can diff the two side by side. Pointers are
 * wasm32 byte offsets (u32) into the module's exported `memory`.
 */

export const CHAHAN_ABI_VERSION = 1;

export const CHAHAN_OK = 0;
export const CHAHAN_E_INVALID_ARGUMENT = -1;
export const CHAHAN_E_NULL = -2;
export const CHAHAN_E_PARSE = -3;

export const Container = { RoundPan: 0, SquareTray: 1, BakingDish: 2 } as const;
export type Container = (typeof Container)[keyof typeof Container];

export const LatticeKind = { Ring: 0, Square: 1 } as const;
export type LatticeKind = (typeof LatticeKind)[keyof typeof LatticeKind];

export const Model = { Thesis: 0, ThesisStrict: 1, LatticeOnly: 2 } as const;
export type Model = (typeof Model)[keyof typeof Model];

export const MODEL_NAMES: Record<Model, string> = {
  [Model.Thesis]: 'thesis',
  [Model.ThesisStrict]: 'thesis-strict',
  [Model.LatticeOnly]: 'lattice-only',
};

export const Param = { ReposeAngleDeg: 0, MuStatic: 1, MuKinetic: 2 } as const;
export type Param = (typeof Param)[keyof typeof Param];

/** Bodies of a simulation; each is a container with its own lattice. */
export const Body = { Pan: 0, Plate: 1, Counter: 2 } as const;
export type Body = (typeof Body)[keyof typeof Body];

type Ptr = number;

/** The module's exports exactly as chahan.h declares them (wasm32 lowering). */
export interface ChahanExports {
  memory: WebAssembly.Memory;
  chahan_abi_version(): number;
  chahan_sim_new(
    container: number,
    latticeKind: number,
    latticeParam: number,
    model: number,
    seed: number,
    volumeM3: number,
  ): Ptr;
  chahan_last_create_error(): Ptr;
  chahan_last_create_error_len(): number;
  chahan_sim_free(sim: Ptr): void;
  chahan_sim_reset(sim: Ptr, seed: number): number;
  chahan_sim_heap_mound(sim: Ptr, radiusM: number): number;
  chahan_sim_set_param(sim: Ptr, param: number, value: number): number;
  chahan_sim_get_param(sim: Ptr, param: number): number;
  chahan_sim_step(
    sim: Ptr,
    dt: number,
    px: number,
    py: number,
    pz: number,
    qx: number,
    qy: number,
    qz: number,
    qw: number,
  ): number;
  chahan_sim_teleport(sim: Ptr, px: number, py: number, pz: number, qx: number, qy: number, qz: number, qw: number): number;
  chahan_sim_last_error(sim: Ptr): Ptr;
  chahan_sim_last_error_len(sim: Ptr): number;
  chahan_sim_volumes(sim: Ptr): Ptr;
  chahan_sim_step_time_s(sim: Ptr): number;
  chahan_sim_lattice_len(sim: Ptr, body: number): number;
  chahan_sim_lattice_xz(sim: Ptr, body: number): Ptr;
  chahan_sim_mesh_height(sim: Ptr, body: number): Ptr;
  chahan_sim_triangle_count(sim: Ptr, body: number): number;
  chahan_sim_triangles(sim: Ptr, body: number): Ptr;
  chahan_sim_spacing_m(sim: Ptr, body: number): number;
  chahan_sim_outline_len(sim: Ptr, body: number): number;
  chahan_sim_outline_xz(sim: Ptr, body: number): Ptr;
  chahan_sim_wall_height_m(sim: Ptr, body: number): number;
  chahan_sim_body_pose(sim: Ptr, body: number): Ptr;
  chahan_sim_ep_count(sim: Ptr, body: number): number;
  chahan_sim_ep_particles(sim: Ptr, body: number): Ptr;
  chahan_sim_ff_count(sim: Ptr): number;
  chahan_sim_ff_particles(sim: Ptr): Ptr;
  chahan_sim_air_count(sim: Ptr): number;
  chahan_sim_air_particles(sim: Ptr): Ptr;
  // The cooking tool (issue 10): optional, so that an older module still loads.
  chahan_sim_set_tool?(sim: Ptr, kind: number, px: number, py: number, pz: number, qx: number, qy: number, qz: number, qw: number): number;
  chahan_sim_set_tool_pose?(sim: Ptr, px: number, py: number, pz: number, qx: number, qy: number, qz: number, qw: number): number;
  chahan_sim_tool_kind?(sim: Ptr): number;
  chahan_sim_tool_volume_m3?(sim: Ptr): number;
  chahan_sim_tool_pose?(sim: Ptr): Ptr;
  chahan_sim_tool_heap_len?(sim: Ptr): number;
  chahan_sim_tool_heap_xz?(sim: Ptr): Ptr;
  chahan_sim_tool_heap_height?(sim: Ptr): Ptr;
  chahan_alloc(len: number): Ptr;
  chahan_free(ptr: Ptr, len: number): void;
  chahan_replay(
    recording: Ptr,
    len: number,
    container: number,
    latticeKind: number,
    latticeParam: number,
    model: number,
    seed: number,
    volumeM3: number,
    hz: number,
    out: Ptr,
  ): bigint;
  // One recording parser (issue 11): the model's own, so the page and the CLI agree.
  chahan_recording_parse(text: Ptr, len: number): Ptr;
  chahan_recording_free(rec: Ptr): void;
  chahan_recording_status(rec: Ptr): number;
  chahan_recording_error(rec: Ptr): Ptr;
  chahan_recording_error_len(rec: Ptr): number;
  chahan_recording_error_line(rec: Ptr): number;
  chahan_recording_sample_count(rec: Ptr): number;
  chahan_recording_sample_stride(rec: Ptr): number;
  chahan_recording_samples(rec: Ptr): Ptr;
  chahan_recording_tool_kind(rec: Ptr): number;
  chahan_recording_description(rec: Ptr): Ptr;
  chahan_recording_description_len(rec: Ptr): number;
  chahan_recording_scene_json(rec: Ptr): Ptr;
  chahan_recording_scene_json_len(rec: Ptr): number;
}

/** Doubles per sample of chahan_recording_samples: t, px py pz, qx qy qz qw. */
export const CHAHAN_RECORDING_STRIDE = 8;
/** With a tool: the above, then the tool's tpx tpy tpz tqx tqy tqz tqw. */
export const CHAHAN_RECORDING_STRIDE_TOOL = 15;
/** chahan_recording_tool_kind codes → the header's "tool" names (0 is none). */
export const RECORDING_TOOL_NAMES: Record<number, string> = { 1: 'spatula', 2: 'ladle' };

/** Names the bridge requires; checked at load so a stale .wasm fails with a clear message. */
export const REQUIRED_EXPORTS: readonly (keyof ChahanExports)[] = [
  'memory',
  'chahan_abi_version',
  'chahan_sim_new',
  'chahan_last_create_error',
  'chahan_last_create_error_len',
  'chahan_sim_free',
  'chahan_sim_reset',
  'chahan_sim_heap_mound',
  'chahan_sim_set_param',
  'chahan_sim_get_param',
  'chahan_sim_step',
  'chahan_sim_teleport',
  'chahan_sim_last_error',
  'chahan_sim_last_error_len',
  'chahan_sim_volumes',
  'chahan_sim_step_time_s',
  'chahan_sim_lattice_len',
  'chahan_sim_lattice_xz',
  'chahan_sim_mesh_height',
  'chahan_sim_triangle_count',
  'chahan_sim_triangles',
  'chahan_sim_spacing_m',
  'chahan_sim_outline_len',
  'chahan_sim_outline_xz',
  'chahan_sim_wall_height_m',
  'chahan_sim_body_pose',
  'chahan_sim_ep_count',
  'chahan_sim_ep_particles',
  'chahan_sim_ff_count',
  'chahan_sim_ff_particles',
  'chahan_sim_air_count',
  'chahan_sim_air_particles',
  'chahan_alloc',
  'chahan_free',
  'chahan_replay',
  'chahan_recording_parse',
  'chahan_recording_free',
  'chahan_recording_status',
  'chahan_recording_error',
  'chahan_recording_error_len',
  'chahan_recording_error_line',
  'chahan_recording_sample_count',
  'chahan_recording_sample_stride',
  'chahan_recording_samples',
  'chahan_recording_tool_kind',
  'chahan_recording_description',
  'chahan_recording_description_len',
  'chahan_recording_scene_json',
  'chahan_recording_scene_json_len',
];
