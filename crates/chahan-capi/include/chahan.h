/* chahan.h — the stable C ABI of the Chahan granular-food model.
 *
 * The same functions are exported by the WebAssembly module (chahan.wasm, no imports) and
 * by the native libraries of crate `chahan-capi`: libchahan.a (static) and libchahan.so
 * (shared); link with -lchahan (the static library also needs -lm -lpthread -ldl).
 *
 * Conventions: SI units (m, s, kg). World frame: y up, gravity (0, -9.81, 0) m/s^2.
 * Pan-local frame: origin at the floor centre, y along the floor normal, x and z in the
 * floor plane. Quaternions are (x, y, z, w) and rotate pan-local vectors into the world.
 *
 * Buffers returned by the accessors belong to the simulation and stay valid until the next
 * call of chahan_sim_step / chahan_sim_reset / chahan_sim_free. In WebAssembly, memory growth
 * detaches typed-array views: re-create views from the pointers once per frame.
 *
 * Every function that can fail returns a status: 0 on success, a negative CHAHAN_E_* code on
 * failure; chahan_sim_last_error() then describes what was wrong. No call stores NaN.
 */
#ifndef CHAHAN_H
#define CHAHAN_H
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define CHAHAN_ABI_VERSION 1u

#define CHAHAN_OK 0
#define CHAHAN_E_INVALID_ARGUMENT (-1) /* a non-finite or out-of-range argument */
#define CHAHAN_E_NULL (-2)             /* a null handle */
#define CHAHAN_E_PARSE (-3)            /* a malformed recording */

/* Container presets. */
#define CHAHAN_CONTAINER_ROUND_PAN 0u   /* the thesis's pan: diameter 0.325 m, wall 0.064 m */
#define CHAHAN_CONTAINER_SQUARE_TRAY 1u /* 0.30 m x 0.30 m, wall 0.04 m */
#define CHAHAN_CONTAINER_BAKING_DISH 2u /* 0.33 m x 0.23 m, wall 0.06 m */

/* Lattice kinds. */
#define CHAHAN_LATTICE_RING 0u   /* param = number of rings n: 1 + 3n(n+1) points */
#define CHAHAN_LATTICE_SQUARE 1u /* param = spacing in m */

/* Models. */
#define CHAHAN_MODEL_THESIS 0u        /* thesis model + readings + repose collapse (default) */
#define CHAHAN_MODEL_THESIS_STRICT 1u /* the equations as printed, no repose collapse */
#define CHAHAN_MODEL_LATTICE_ONLY 2u  /* the old lattice model of reference [14] */

/* Parameter ids for chahan_sim_set_param / chahan_sim_get_param. */
#define CHAHAN_PARAM_REPOSE_ANGLE_DEG 0u /* angle of repose theta, degrees */
#define CHAHAN_PARAM_MU_STATIC 1u        /* static friction coefficient, floor */
#define CHAHAN_PARAM_MU_KINETIC 2u       /* kinetic friction coefficient, floor */

typedef struct ChahanSim ChahanSim;

uint32_t chahan_abi_version(void);

/* Creates a simulation: container preset, lattice kind and parameter, model, seed, and the
 * initial volume of rice in m^3 (spread evenly over the floor). Returns NULL on invalid input;
 * chahan_last_create_error() then says why. */
ChahanSim *chahan_sim_new(uint32_t container, uint32_t lattice_kind, double lattice_param,
                          uint32_t model, uint32_t seed, double volume_m3);
const char *chahan_last_create_error(void);
uint32_t chahan_last_create_error_len(void);
void chahan_sim_free(ChahanSim *sim);
int32_t chahan_sim_reset(ChahanSim *sim, uint32_t seed);

/* Heaps the serving into a low mound of radius radius_m (m) in the middle of the floor, as rice
 * looks just tipped into the pan; empties plate, counter and air. */
int32_t chahan_sim_heap_mound(ChahanSim *sim, double radius_m);

int32_t chahan_sim_set_param(ChahanSim *sim, uint32_t param, double value);
double chahan_sim_get_param(const ChahanSim *sim, uint32_t param);

/* Advances by dt seconds (0 < dt <= 0.1) with the pan at the given world pose at the end of
 * the step (position m, orientation quaternion x y z w, need not be exactly unit). */
int32_t chahan_sim_step(ChahanSim *sim, double dt_s, double px, double py, double pz,
                        double qx, double qy, double qz, double qw);

/* Puts the pan at a world pose, at rest, without stepping (no acceleration is felt): as
 * `chahan replay` does with a recording's first pose. Refuses a non-finite pose. */
int32_t chahan_sim_teleport(ChahanSim *sim, double px, double py, double pz, double qx,
                            double qy, double qz, double qw);

const char *chahan_sim_last_error(const ChahanSim *sim);
uint32_t chahan_sim_last_error_len(const ChahanSim *sim);

/* Volumes, m^3: [initial, pan, air, plate, counter] (5 doubles). */
const double *chahan_sim_volumes(const ChahanSim *sim);
double chahan_sim_step_time_s(const ChahanSim *sim); /* simulated time so far, s */

/* Which body: 0 = pan, 1 = plate, 2 = counter. Each is a container with its own lattice. */
uint32_t chahan_sim_lattice_len(const ChahanSim *sim, uint32_t body);
const float *chahan_sim_lattice_xz(const ChahanSim *sim, uint32_t body);      /* 2 floats per point, body-local m */
const float *chahan_sim_mesh_height(const ChahanSim *sim, uint32_t body);     /* 1 float per point, m, height to draw the mesh at */
const double *chahan_sim_height(const ChahanSim *sim, uint32_t body);         /* 1 double per point, m: the rice heights the model computes with */
double chahan_sim_cell_area_m2(const ChahanSim *sim, uint32_t body);          /* floor area each point stands for, m^2 (equal cells) */
/* Fields that ride on the rice (an ingredient's share, heat): every stage carries them with the
 * rice. add_field takes one value per pan point and returns the field's index (>= 0) or an
 * error code; field_content is the field's content per point of a body, unit x m of height
 * (value = content / height), NULL for an unknown body or field; field_total is the field
 * over every body, the tool and the air, unit x m^3 (NaN for an unknown field). */
int32_t chahan_sim_add_field(ChahanSim *sim, const double *values, uint32_t len);
uint32_t chahan_sim_field_count(const ChahanSim *sim);
double chahan_sim_field_total(const ChahanSim *sim, uint32_t field);
const double *chahan_sim_field_content(const ChahanSim *sim, uint32_t body, uint32_t field);

/* Ingredients (issue 18). A kind is an index into the presets: 0 rice, 1 egg, 2 scallion,
 * 3 ham (kind_count of them), each with a drawn colour (0xRRGGBB), piece size (m) and shape
 * (0 grain, 1 bits, 2 ring, 3 cube). lay_ingredient lays volume_m3 on top of the pan's rice
 * over the disc of radius_m around pan-frame (x, z), before the first step; add_ingredient
 * pours it in as free-fall particles. Both return CHAHAN_OK or an error (nothing changed).
 * ingredient_field is the field carrying it (-1 if never added); ingredient_lacey its Lacey
 * index over body 0 (pan) or 1 (plate), NaN where undefined; ingredient_volume its m^3 on a
 * body, or with body 3 everywhere. ep_kinds, ff_kinds and air_kinds give the kind each drawn
 * particle is drawn as (1 byte each, in the order of the particle buffers). */
uint32_t chahan_ingredient_kind_count(void);
uint32_t chahan_ingredient_colour_rgb(uint32_t kind);
double chahan_ingredient_size_m(uint32_t kind);
uint32_t chahan_ingredient_shape(uint32_t kind);
int32_t chahan_sim_lay_ingredient(ChahanSim *sim, uint32_t kind, double volume_m3, double x_m, double z_m, double radius_m);
int32_t chahan_sim_add_ingredient(ChahanSim *sim, uint32_t kind, double volume_m3, double x_m, double z_m, double radius_m);
int32_t chahan_sim_ingredient_field(const ChahanSim *sim, uint32_t kind);
double chahan_sim_ingredient_lacey(const ChahanSim *sim, uint32_t kind, uint32_t body);
double chahan_sim_ingredient_volume(const ChahanSim *sim, uint32_t kind, uint32_t body);
const uint8_t *chahan_sim_ep_kinds(const ChahanSim *sim, uint32_t body);
/* Heat (issue 19). enable_heat turns it on before the first step (burner W; pan, food and
 * room in degrees C); set_burner sets the burner, W (0..15000). heat_report returns
 * CHAHAN_HEAT_REPORT_LEN doubles, valid until the next call, NULL with heat off:
 *  0 burner W, 1 pan C, 2 food mean C, 3 hot share (>= 75 C), 4 golden share, 5 burnt share,
 *  6 egg set share, 7 served mean C, 8 served hot, 9 served golden, 10 served burnt,
 *  11 water evaporated kg, 12 evaporating kg/s, 13 stored J, 14 burner in J, 15 to room J,
 *  16 with the vapour J, 17 energy closure (relative), 18 golden index, 19 burnt index.
 * surface_temperature and surface_browning give each pan point's top layer (1 float per
 * point; NULL with heat off): the heat view and the rice's colour. heat_field is the field
 * (for field_content) carrying 0 energy, 1 water, 2 browning, 3 egg set or 4 contact age;
 * -1 with heat off or for another number. */
#define CHAHAN_HEAT_REPORT_LEN 20
int32_t chahan_sim_enable_heat(ChahanSim *sim, double burner_w, double pan_temperature_c, double food_temperature_c, double room_temperature_c);
int32_t chahan_sim_set_burner(ChahanSim *sim, double power_w);
const double *chahan_sim_heat_report(ChahanSim *sim);
const float *chahan_sim_surface_temperature(const ChahanSim *sim);
const float *chahan_sim_surface_browning(const ChahanSim *sim);
int32_t chahan_sim_heat_field(const ChahanSim *sim, uint32_t which);
const uint8_t *chahan_sim_ff_kinds(const ChahanSim *sim);
const uint8_t *chahan_sim_air_kinds(const ChahanSim *sim);
uint32_t chahan_sim_triangle_count(const ChahanSim *sim, uint32_t body);
const uint32_t *chahan_sim_triangles(const ChahanSim *sim, uint32_t body);    /* 3 indices per triangle */
double chahan_sim_spacing_m(const ChahanSim *sim, uint32_t body);             /* H_m, m */
uint32_t chahan_sim_outline_len(const ChahanSim *sim, uint32_t body);         /* polygon vertices */
const float *chahan_sim_outline_xz(const ChahanSim *sim, uint32_t body);      /* 2 floats per vertex, body-local m, CCW seen from +y */
double chahan_sim_wall_height_m(const ChahanSim *sim, uint32_t body);
/* Body pose in the world: 7 doubles (px py pz qx qy qz qw). The pan's is the last step's pose. */
const double *chahan_sim_body_pose(const ChahanSim *sim, uint32_t body);

/* Existence-probability particles of a body: count, and 4 floats each (x, y, z, diameter),
 * body-local m. */
uint32_t chahan_sim_ep_count(const ChahanSim *sim, uint32_t body);
const float *chahan_sim_ep_particles(const ChahanSim *sim, uint32_t body);

/* Free-fall particles: count, and 4 floats each (x, y, z, diameter), world m. */
uint32_t chahan_sim_ff_count(const ChahanSim *sim);
const float *chahan_sim_ff_particles(const ChahanSim *sim);

/* Airborne rice of a toss, drawn as grains: count, and 4 floats each (x, y, z, diameter),
 * world m. Its volume is part of volumes[2] (air). */
uint32_t chahan_sim_air_count(const ChahanSim *sim);
const float *chahan_sim_air_particles(const ChahanSim *sim);

/* The scene the simulation runs in (serving, container, lattice, model, parameters, seed) at
 * hz steps per second, as a recording header's "scene" JSON object: write it, then read the
 * text. Refuses hz outside 10..10000. The text lives until the next write or free. */
int32_t chahan_sim_write_scene(ChahanSim *sim, double hz);
const char *chahan_sim_scene_json(const ChahanSim *sim);
uint32_t chahan_sim_scene_json_len(const ChahanSim *sim);

/* Bytes for passing a recording in: allocate, write UTF-8 JSON Lines, call, free. */
uint8_t *chahan_alloc(uint32_t len);
void chahan_free(uint8_t *ptr, uint32_t len);

/* Replays a recording (the CLI's format) at hz steps per second with a fresh simulation of
 * the given configuration; writes the final volumes [initial, pan, air, plate, counter] to
 * out (5 doubles). Returns the number of steps, or a negative status (then
 * chahan_last_create_error() says why, naming the line). */
int64_t chahan_replay(const uint8_t *recording, uint32_t len, uint32_t container,
                      uint32_t lattice_kind, double lattice_param, uint32_t model, uint32_t seed,
                      double volume_m3, double hz, double *out);

/* The cooking tool in the second hand (format version 2 recordings carry its pose).
 * kind: 0 none (put down: its rice goes as a block onto what is below), 1 spatula, 2 ladle.
 * Poses are world (y up), m and unit quaternion xyzw, of the tool frame: origin at the
 * carrying face's centre, y its normal, x towards the tip (crates/chahan/src/tool.rs). */
int32_t chahan_sim_set_tool(ChahanSim *sim, uint32_t kind, double px, double py, double pz,
                            double qx, double qy, double qz, double qw);
/* Where the hand holds the tool, applied at the next step. */
int32_t chahan_sim_set_tool_pose(ChahanSim *sim, double px, double py, double pz, double qx,
                                 double qy, double qz, double qw);
uint32_t chahan_sim_tool_kind(const ChahanSim *sim);
/* Rice on the tool, m^3 (pan + tool + air + plate + counter = initial). */
double chahan_sim_tool_volume_m3(const ChahanSim *sim);
/* The tool's pose after it was stopped at the pan (7 doubles), or NULL without a tool. */
const double *chahan_sim_tool_pose(const ChahanSim *sim);
/* The tool's heap: point count, x/z in the tool frame (2 floats each), mesh heights (m). */
uint32_t chahan_sim_tool_heap_len(const ChahanSim *sim);
const float *chahan_sim_tool_heap_xz(const ChahanSim *sim);
const float *chahan_sim_tool_heap_height(const ChahanSim *sim);

/* One parser for every caller: reads a recording exactly as `chahan replay` does (versions 1
 * and 2, the header's optional scene), so a page and the CLI accept and refuse the same files.
 * Never returns NULL; chahan_recording_status() is CHAHAN_OK when it parsed, CHAHAN_E_PARSE
 * when refused (chahan_recording_error() then gives "line N: what is wrong", UTF-8, and
 * chahan_recording_error_line() N). Bytes that are not UTF-8 read as U+FFFD. The buffers
 * belong to the handle and live until chahan_recording_free(). */
typedef struct ChahanRecording ChahanRecording;
#define CHAHAN_RECORDING_STRIDE 8u       /* doubles per sample: t, px py pz, qx qy qz qw */
#define CHAHAN_RECORDING_STRIDE_TOOL 15u /* the above, then the tool's tpx tpy tpz tqx tqy tqz tqw */
ChahanRecording *chahan_recording_parse(const uint8_t *text, uint32_t len);
/* What a recording's scene lays (k = 0, before the first step) or pours (before step k >= 1 of
 * a replay at hz) into the simulation: call it before every step of a loop that steps through
 * a recording itself, so the scene is applied as chahan replay applies it. */
int32_t chahan_sim_recording_ingredients_due(ChahanSim *sim, const ChahanRecording *rec, uint64_t k, double hz);
void chahan_recording_free(ChahanRecording *rec);
int32_t chahan_recording_status(const ChahanRecording *rec);
const char *chahan_recording_error(const ChahanRecording *rec);
uint32_t chahan_recording_error_len(const ChahanRecording *rec);
uint32_t chahan_recording_error_line(const ChahanRecording *rec); /* 0 when it parsed */
uint32_t chahan_recording_sample_count(const ChahanRecording *rec);
uint32_t chahan_recording_sample_stride(const ChahanRecording *rec); /* 8 or 15 */
/* count x stride doubles (time s; world positions m; unit quaternions xyzw), NULL if refused. */
const double *chahan_recording_samples(const ChahanRecording *rec);
uint32_t chahan_recording_tool_kind(const ChahanRecording *rec); /* 0 none, 1 spatula, 2 ladle */
const char *chahan_recording_description(const ChahanRecording *rec);
uint32_t chahan_recording_description_len(const ChahanRecording *rec);
/* The header's "scene" as a JSON object text (only the fields it gives), empty without one. */
const char *chahan_recording_scene_json(const ChahanRecording *rec);
uint32_t chahan_recording_scene_json_len(const ChahanRecording *rec);

/* A recording to write: count samples of stride doubles (8, or 15 with tool 1 spatula or
 * 2 ladle), a UTF-8 description and the header's scene JSON (len 0 for none). Never returns
 * NULL; it is refused (chahan_recording_status, chahan_recording_error: "sample K: what is
 * wrong") unless the parser above would read it back. */
ChahanRecording *chahan_recording_new(const double *samples, uint32_t count, uint32_t stride,
                                      uint32_t tool, const uint8_t *description,
                                      uint32_t description_len, const uint8_t *scene_json,
                                      uint32_t scene_json_len);
/* The recording as JSON Lines, exactly as `chahan` writes it (NULL if refused); the length is
 * valid after the pointer was asked for. */
const char *chahan_recording_jsonl(const ChahanRecording *rec);
uint32_t chahan_recording_jsonl_len(const ChahanRecording *rec);
/* What `chahan replay` steps through: the pan's (and the tool's) pose at t_s, interpolated
 * between samples and held outside them, 7 doubles to out; the last sample's time; the
 * number of steps of 1/hz that cover the recording. A non-finite t_s, hz outside 10..10000 or
 * a tool pose of a recording without a tool is CHAHAN_E_INVALID_ARGUMENT, and
 * chahan_recording_last_error() says why. */
int32_t chahan_recording_pose_at(const ChahanRecording *rec, double t_s, double *out);
int32_t chahan_recording_tool_pose_at(const ChahanRecording *rec, double t_s, double *out);
double chahan_recording_duration_s(const ChahanRecording *rec);
int64_t chahan_recording_step_count(const ChahanRecording *rec, double hz);
const char *chahan_recording_last_error(const ChahanRecording *rec);
uint32_t chahan_recording_last_error_len(const ChahanRecording *rec);

#ifdef __cplusplus
}
#endif
#endif /* CHAHAN_H */
