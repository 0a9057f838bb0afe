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

/**
 * The one table of models: the ABI code, the model's own name (`Model::name`: what a
 * recording's scene, the CLI and `?model=` say) and the settings panel's label (also the study
 * CSV's model column). test/abi-exports.test.ts checks the names against the model's.
 */
export const MODELS: readonly { code: Model; name: string; label: string }[] = [
  { code: Model.Thesis, name: 'thesis', label: 'thesis' },
  { code: Model.ThesisStrict, name: 'thesis-strict', label: 'thesis-strict' },
  { code: Model.LatticeOnly, name: 'lattice-only', label: 'lattice-only [14]' },
];

/** The entry of MODELS with this code, name or label (undefined for none). */
export function findModel(key: { code?: number; name?: string; label?: string }): (typeof MODELS)[number] | undefined {
  return MODELS.find((m) => m.code === key.code || m.name === key.name || m.label === key.label);
}

/** Container presets' names in a recording's scene, by ABI code (checked against the model too). */
export const CONTAINER_NAMES: Record<Container, string> = {
  [Container.RoundPan]: 'round-pan',
  [Container.SquareTray]: 'square-tray',
  [Container.BakingDish]: 'baking-dish',
};

export const Param = { ReposeAngleDeg: 0, MuStatic: 1, MuKinetic: 2 } as const;
export type Param = (typeof Param)[keyof typeof Param];

/** Bodies of a simulation; each is a container with its own lattice. */
export const Body = { Pan: 0, Plate: 1, Counter: 2 } as const;
export type Body = (typeof Body)[keyof typeof Body];

/** The heat quantities `chahan_sim_heat_field` gives the field of. */
export const HeatField = { Energy: 0, Water: 1, Browning: 2, EggSet: 3, ContactAge: 4 } as const;
export type HeatField = (typeof HeatField)[keyof typeof HeatField];

/** chahan_sim_ingredient_volume's body code for "everywhere" (pan, plate, counter, tool, air). */
export const BODY_EVERYWHERE = 3;

/**
 * Ingredient kinds are the model's preset indices (crates/chahan/src/mixing/ingredient.rs,
 * PRESETS): the ABI gives colours, sizes and shapes by index, the names are these.
 */
export const INGREDIENT_NAMES = ['rice', 'egg', 'scallion', 'ham'] as const;
export type IngredientName = (typeof INGREDIENT_NAMES)[number];

/** chahan_ingredient_shape codes. */
export const INGREDIENT_SHAPES = ['grain', 'bits', 'ring', 'cube'] as const;
export type IngredientShape = (typeof INGREDIENT_SHAPES)[number];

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
  chahan_sim_height(sim: Ptr, body: number): Ptr;
  chahan_sim_cell_area_m2(sim: Ptr, body: number): number;
  chahan_sim_add_field(sim: Ptr, values: Ptr, len: number): number;
  chahan_sim_field_count(sim: Ptr): number;
  chahan_sim_field_total(sim: Ptr, field: number): number;
  chahan_sim_field_content(sim: Ptr, body: number, field: number): Ptr;
  chahan_ingredient_kind_count(): number;
  chahan_ingredient_colour_rgb(kind: number): number;
  chahan_ingredient_size_m(kind: number): number;
  chahan_ingredient_shape(kind: number): number;
  chahan_sim_lay_ingredient(sim: Ptr, kind: number, volumeM3: number, x: number, z: number, radius: number): number;
  chahan_sim_add_ingredient(sim: Ptr, kind: number, volumeM3: number, x: number, z: number, radius: number): number;
  chahan_sim_ingredient_field(sim: Ptr, kind: number): number;
  chahan_sim_ingredient_lacey(sim: Ptr, kind: number, body: number): number;
  chahan_sim_ingredient_volume(sim: Ptr, kind: number, body: number): number;
  chahan_sim_ep_kinds(sim: Ptr, body: number): Ptr;
  chahan_sim_ff_kinds(sim: Ptr): Ptr;
  chahan_sim_air_kinds(sim: Ptr): Ptr;
  chahan_sim_recording_ingredients_due(sim: Ptr, rec: Ptr, k: bigint, hz: number): number;
  chahan_sim_enable_heat(sim: Ptr, burnerW: number, panC: number, foodC: number, roomC: number): number;
  chahan_sim_set_burner(sim: Ptr, powerW: number): number;
  chahan_sim_heat_report(sim: Ptr): Ptr;
  chahan_sim_surface_temperature(sim: Ptr): Ptr;
  chahan_sim_surface_browning(sim: Ptr): Ptr;
  chahan_sim_heat_field(sim: Ptr, which: number): number;
  chahan_sim_write_scene(sim: Ptr, hz: number): number;
  chahan_sim_scene_json(sim: Ptr): Ptr;
  chahan_sim_scene_json_len(sim: Ptr): number;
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
  // Recordings posed, counted and written by the model (issue 17): the page has no copy.
  chahan_recording_new(samples: Ptr, count: number, stride: number, tool: number, description: Ptr, descriptionLen: number, sceneJson: Ptr, sceneJsonLen: number): Ptr;
  chahan_recording_jsonl(rec: Ptr): Ptr;
  chahan_recording_jsonl_len(rec: Ptr): number;
  chahan_recording_pose_at(rec: Ptr, t: number, out: Ptr): number;
  chahan_recording_tool_pose_at(rec: Ptr, t: number, out: Ptr): number;
  chahan_recording_duration_s(rec: Ptr): number;
  chahan_recording_step_count(rec: Ptr, hz: number): bigint;
  chahan_recording_last_error(rec: Ptr): Ptr;
  chahan_recording_last_error_len(rec: Ptr): number;
}

/** Doubles per sample of chahan_recording_samples: t, px py pz, qx qy qz qw. */
export const CHAHAN_RECORDING_STRIDE = 8;
/** With a tool: the above, then the tool's tpx tpy tpz tqx tqy tqz tqw. */
export const CHAHAN_RECORDING_STRIDE_TOOL = 15;
/** chahan_recording_tool_kind codes → the header's "tool" names (0 is none). */
export const RECORDING_TOOL_NAMES: Record<number, string> = { 1: 'spatula', 2: 'ladle' };

/** Exports an older module may lack (the bridge then goes without the tool). */
export const OPTIONAL_EXPORTS = [
  'chahan_sim_set_tool',
  'chahan_sim_set_tool_pose',
  'chahan_sim_tool_kind',
  'chahan_sim_tool_volume_m3',
  'chahan_sim_tool_pose',
  'chahan_sim_tool_heap_len',
  'chahan_sim_tool_heap_xz',
  'chahan_sim_tool_heap_height',
] as const satisfies readonly (keyof ChahanExports)[];

/** Names the bridge requires; checked at load so a stale .wasm fails with a clear message. */
export const REQUIRED_EXPORTS = [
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
  'chahan_sim_height',
  'chahan_sim_cell_area_m2',
  'chahan_sim_add_field',
  'chahan_sim_field_count',
  'chahan_sim_field_total',
  'chahan_sim_field_content',
  'chahan_ingredient_kind_count',
  'chahan_ingredient_colour_rgb',
  'chahan_ingredient_size_m',
  'chahan_ingredient_shape',
  'chahan_sim_lay_ingredient',
  'chahan_sim_add_ingredient',
  'chahan_sim_ingredient_field',
  'chahan_sim_ingredient_lacey',
  'chahan_sim_ingredient_volume',
  'chahan_sim_ep_kinds',
  'chahan_sim_ff_kinds',
  'chahan_sim_air_kinds',
  'chahan_sim_recording_ingredients_due',
  'chahan_sim_enable_heat',
  'chahan_sim_set_burner',
  'chahan_sim_heat_report',
  'chahan_sim_surface_temperature',
  'chahan_sim_surface_browning',
  'chahan_sim_heat_field',
  'chahan_sim_write_scene',
  'chahan_sim_scene_json',
  'chahan_sim_scene_json_len',
  'chahan_recording_new',
  'chahan_recording_jsonl',
  'chahan_recording_jsonl_len',
  'chahan_recording_pose_at',
  'chahan_recording_tool_pose_at',
  'chahan_recording_duration_s',
  'chahan_recording_step_count',
  'chahan_recording_last_error',
  'chahan_recording_last_error_len',
] as const satisfies readonly (keyof ChahanExports)[];

/** Every export ChahanExports declares is listed above (tsc fails naming the one left out). */
type Unlisted = Exclude<keyof ChahanExports, (typeof REQUIRED_EXPORTS)[number] | (typeof OPTIONAL_EXPORTS)[number]>;
export const EVERY_EXPORT_IS_LISTED: [Unlisted] extends [never] ? true : Unlisted = true;
