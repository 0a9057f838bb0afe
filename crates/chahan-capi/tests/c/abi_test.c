/* abi_test.c: the C ABI of include/chahan.h, called from C. Built twice by tests/c_abi.rs,
 * against libchahan.a and against libchahan.so, with -std=c99 -Wall -Wextra -Werror.
 *
 * Checks: create (good and bad input), step (good and bad input), the volume books (pan +
 * air + plate + counter = serving), the buffers (lattice, mesh, triangles, outline, poses,
 * particles) and replay of a recording (good and malformed). Prints one line per check and
 * exits non-zero on the first failure. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chahan.h"

static int checks = 0;

#define CHECK(cond, ...)                                                                   \
    do {                                                                                   \
        checks++;                                                                          \
        if (!(cond)) {                                                                     \
            fprintf(stderr, "FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);                \
            fprintf(stderr, __VA_ARGS__);                                                  \
            fprintf(stderr, "\n");                                                         \
            exit(1);                                                                       \
        }                                                                                  \
    } while (0)

/* Half the round pan's diameter (chahan.h: 0.325 m), m. */
#define PAN_RADIUS_M 0.1625
/* The books must close to this relative error (the project's closure tolerance). */
#define CLOSURE_TOL 1e-9

static double closure(const double *v) {
    return fabs(v[1] + v[2] + v[3] + v[4] - v[0]) / v[0];
}

static void check_create(void) {
    ChahanSim *sim;
    CHECK(chahan_abi_version() == CHAHAN_ABI_VERSION, "abi %u", chahan_abi_version());

    /* Bad input is refused with a reason, never a handle. */
    sim = chahan_sim_new(99u, CHAHAN_LATTICE_RING, 10.0, CHAHAN_MODEL_THESIS, 1u, 0.0008);
    CHECK(sim == NULL, "container 99 accepted");
    CHECK(chahan_last_create_error_len() > 0, "no reason given for container 99");
    sim = chahan_sim_new(CHAHAN_CONTAINER_ROUND_PAN, CHAHAN_LATTICE_RING, 10.0,
                         CHAHAN_MODEL_THESIS, 1u, NAN);
    CHECK(sim == NULL, "a NaN volume accepted");
    CHECK(chahan_last_create_error_len() > 0, "no reason given for a NaN volume");
    sim = chahan_sim_new(CHAHAN_CONTAINER_ROUND_PAN, CHAHAN_LATTICE_RING, 10.0, 7u, 1u, 0.0008);
    CHECK(sim == NULL, "model 7 accepted");
    sim = chahan_sim_new(CHAHAN_CONTAINER_ROUND_PAN, 5u, 10.0, CHAHAN_MODEL_THESIS, 1u, 0.0008);
    CHECK(sim == NULL, "lattice kind 5 accepted");

    /* A null handle is refused, not dereferenced. */
    CHECK(chahan_sim_step(NULL, 0.01, 0, 0, 0, 0, 0, 0, 1) == CHAHAN_E_NULL, "null step");
    chahan_sim_free(NULL);
    printf("ok create: bad input refused with a reason\n");
}

static void check_buffers(const ChahanSim *sim) {
    uint32_t body;
    for (body = 0; body < 3; body++) {
        uint32_t n = chahan_sim_lattice_len(sim, body);
        const float *xz = chahan_sim_lattice_xz(sim, body);
        const float *h = chahan_sim_mesh_height(sim, body);
        uint32_t nt = chahan_sim_triangle_count(sim, body);
        const uint32_t *tri = chahan_sim_triangles(sim, body);
        uint32_t no = chahan_sim_outline_len(sim, body);
        const float *outline = chahan_sim_outline_xz(sim, body);
        const double *pose = chahan_sim_body_pose(sim, body);
        uint32_t ne = chahan_sim_ep_count(sim, body);
        uint32_t i;
        CHECK(n > 0 && xz != NULL && h != NULL, "body %u: no lattice", body);
        CHECK(nt > 0 && tri != NULL, "body %u: no triangles", body);
        for (i = 0; i < 3 * nt; i++) CHECK(tri[i] < n, "body %u: index %u >= %u", body, tri[i], n);
        for (i = 0; i < n; i++) {
            CHECK(isfinite(xz[2 * i]) && isfinite(xz[2 * i + 1]), "body %u point %u", body, i);
            CHECK(isfinite(h[i]) && h[i] >= 0.0f, "body %u height %u = %g", body, i, h[i]);
        }
        CHECK(no >= 3 && outline != NULL, "body %u: outline of %u vertices", body, no);
        CHECK(chahan_sim_spacing_m(sim, body) > 0.0, "body %u: spacing", body);
        CHECK(chahan_sim_wall_height_m(sim, body) >= 0.0, "body %u: wall", body);
        CHECK(pose != NULL, "body %u: no pose", body);
        for (i = 0; i < 7; i++) CHECK(isfinite(pose[i]), "body %u pose[%u]", body, i);
        CHECK(ne == 0 || chahan_sim_ep_particles(sim, body) != NULL, "body %u: ep", body);
    }
    CHECK(chahan_sim_ff_count(sim) == 0 || chahan_sim_ff_particles(sim) != NULL, "ff");
}

static void check_step(void) {
    /* 1.2 L in the round pan: more than it holds at 70° (about 0.5 L), so rice spills. */
    const double serving = 0.0012, hz = 120.0;
    ChahanSim *sim = chahan_sim_new(CHAHAN_CONTAINER_ROUND_PAN, CHAHAN_LATTICE_RING, 10.0,
                                    CHAHAN_MODEL_THESIS, 1u, serving);
    const double *v;
    uint32_t i, n;
    const float *xz;
    CHECK(sim != NULL, "%.*s", (int)chahan_last_create_error_len(), chahan_last_create_error());
    n = chahan_sim_lattice_len(sim, 0);
    CHECK(n == 1 + 3 * 10 * 11, "ring:10 has %u points, not 331", n);
    xz = chahan_sim_lattice_xz(sim, 0);
    for (i = 0; i < n; i++) {
        double r = sqrt((double)xz[2 * i] * xz[2 * i] + (double)xz[2 * i + 1] * xz[2 * i + 1]);
        CHECK(r <= PAN_RADIUS_M + 1e-6, "point %u at r = %g outside the pan", i, r);
    }
    v = chahan_sim_volumes(sim);
    CHECK(fabs(v[0] - serving) < 1e-15 && fabs(v[1] - serving) < 1e-12,
          "initial %g, pan %g, not the serving %g", v[0], v[1], serving);
    check_buffers(sim);

    /* Bad steps are refused with a reason and change nothing. */
    CHECK(chahan_sim_step(sim, 0.0, 0, 0.15, 0, 0, 0, 0, 1) == CHAHAN_E_INVALID_ARGUMENT, "dt 0");
    CHECK(chahan_sim_last_error_len(sim) > 0, "no reason for dt 0");
    CHECK(chahan_sim_step(sim, 1.0 / hz, NAN, 0.15, 0, 0, 0, 0, 1) == CHAHAN_E_INVALID_ARGUMENT,
          "a NaN position accepted");
    CHECK(chahan_sim_step_time_s(sim) == 0.0, "a refused step advanced the time");

    /* Tilt about z (the +x side down) to 70° over 2 s, hold 2 s. */
    for (i = 1; i <= (uint32_t)(4.0 * hz); i++) {
        double u = i / (2.0 * hz), deg, half;
        if (u > 1.0) u = 1.0;
        deg = 70.0 * u * u * (3.0 - 2.0 * u);
        half = -deg * 3.14159265358979323846 / 360.0;
        CHECK(chahan_sim_step(sim, 1.0 / hz, 0, 0.15, 0, 0, 0, sin(half), cos(half)) == CHAHAN_OK,
              "step %u: %.*s", i, (int)chahan_sim_last_error_len(sim), chahan_sim_last_error(sim));
        v = chahan_sim_volumes(sim);
        CHECK(closure(v) < CLOSURE_TOL, "step %u: books off by %g", i, closure(v));
    }
    CHECK(fabs(chahan_sim_step_time_s(sim) - 4.0) < 1e-9, "time %g", chahan_sim_step_time_s(sim));
    v = chahan_sim_volumes(sim);
    CHECK(v[1] < 0.8 * serving, "pan still holds %g of %g m^3 at 70 degrees", v[1], serving);
    CHECK(v[3] + v[4] > 0.1 * serving, "only %g m^3 landed", v[3] + v[4]);
    check_buffers(sim);
    printf("ok step: %u steps, pan %.1f mL, plate %.1f mL, counter %.1f mL, air %.1f mL, "
           "closure %.1e\n",
           (uint32_t)(4.0 * hz), v[1] * 1e6, v[3] * 1e6, v[4] * 1e6, v[2] * 1e6, closure(v));

    CHECK(chahan_sim_reset(sim, 2u) == CHAHAN_OK, "reset");
    v = chahan_sim_volumes(sim);
    CHECK(fabs(v[1] - serving) < 1e-12 && chahan_sim_step_time_s(sim) == 0.0, "reset state");
    /* Teleported 10 cm lower and held there: at rest, so nothing leaves the floor (stepped
     * there without it, the floor drops 10 cm in a step and the rice takes off). */
    CHECK(chahan_sim_teleport(sim, 0, 0.05, 0, 0, 0, 0, 1) == CHAHAN_OK, "teleport");
    CHECK(chahan_sim_teleport(sim, 0, NAN, 0, 0, 0, 0, 1) == CHAHAN_E_INVALID_ARGUMENT,
          "a NaN pose teleported to");
    CHECK(chahan_sim_step_time_s(sim) == 0.0, "teleport took time");
    CHECK(chahan_sim_step(sim, 1.0 / 120.0, 0, 0.05, 0, 0, 0, 0, 1) == CHAHAN_OK, "step there");
    v = chahan_sim_volumes(sim);
    CHECK(fabs(v[1] - serving) < 1e-12 && v[2] == 0.0, "a teleported pan felt a jump: air %g m^3",
          v[2]);
    CHECK(chahan_sim_set_param(sim, CHAHAN_PARAM_REPOSE_ANGLE_DEG, NAN) ==
              CHAHAN_E_INVALID_ARGUMENT,
          "a NaN angle of repose accepted");
    CHECK(chahan_sim_set_param(sim, CHAHAN_PARAM_REPOSE_ANGLE_DEG, 30.0) == CHAHAN_OK, "set");
    CHECK(fabs(chahan_sim_get_param(sim, CHAHAN_PARAM_REPOSE_ANGLE_DEG) - 30.0) < 1e-9, "get");
    chahan_sim_free(sim);
    printf("ok reset and parameters\n");
}

/* The header line every recording starts with (crates/chahan/src/recording.rs). */
#define HEADER                                                                             \
    "{\"format\":\"chahan-recording\",\"version\":1,\"units\":{\"time\":\"s\",\"position\":\"m\","   \
    "\"orientation\":\"quaternion xyzw, pan-local to world\"},\"frame\":\"world, y up, gravity -y\"}\n"

static int64_t replay(const char *text, double *out) {
    uint32_t len = (uint32_t)strlen(text);
    uint8_t *buf = chahan_alloc(len);
    int64_t r;
    memcpy(buf, text, len);
    r = chahan_replay(buf, len, CHAHAN_CONTAINER_ROUND_PAN, CHAHAN_LATTICE_RING, 10.0,
                      CHAHAN_MODEL_THESIS, 1u, 0.0008, 120.0, out);
    chahan_free(buf, len);
    return r;
}

static void check_replay(void) {
    double out[5];
    const char *good =
        HEADER
        "{\"t\":0,\"p\":[0,0.15,0],\"q\":[0,0,0,1]}\n"
        "{\"t\":0.5,\"p\":[0,0.15,0],\"q\":[0,0,0,1]}\n";
    const char *bad = HEADER "{\"t\":\"soon\"}\n";
    int64_t steps = replay(good, out);
    CHECK(steps == 60, "replayed %lld steps, not 60: %.*s", (long long)steps,
          (int)chahan_last_create_error_len(), chahan_last_create_error());
    CHECK(closure(out) < CLOSURE_TOL && fabs(out[1] - 0.0008) < 1e-9, "level pan lost rice");
    steps = replay(bad, out);
    CHECK(steps == CHAHAN_E_PARSE, "a malformed recording gave %lld", (long long)steps);
    CHECK(chahan_last_create_error_len() > 0 &&
              memchr(chahan_last_create_error(), '2', chahan_last_create_error_len()) != NULL,
          "the error does not name line 2: %.*s", (int)chahan_last_create_error_len(),
          chahan_last_create_error());
    printf("ok replay: good recording stepped, malformed one refused naming its line\n");
}

static void check_recording_parse(void) {
    const char *good =
        "{\"format\":\"chahan-recording\",\"version\":2,\"units\":{\"time\":\"s\",\"position\":\"m\","
        "\"orientation\":\"quaternion xyzw, pan-local to world\"},\"frame\":\"world, y up, gravity -y\","
        "\"description\":\"stir\",\"tool\":\"spatula\",\"scene\":{\"volume_m3\":0.0012}}\n"
        "{\"t\":0,\"p\":[0,0.15,0],\"q\":[0,0,0,1],\"tp\":[0.05,0.2,0],\"tq\":[0,0,0,1]}\n"
        "{\"t\":0.25,\"p\":[0,0.15,0],\"q\":[0,0,0,1],\"tp\":[0.06,0.2,0],\"tq\":[0,0,0,1]}\n";
    const char *bad = HEADER "{\"t\":0,\"p\":[0,0.15,0],\"q\":[0,0,0,1]}\n"
                             "{\"t\":0.1,\"p\":[0.9,0.15,0],\"q\":[0,0,0,1]}\n";
    const char *expected = "line 3: jump of 0.900 m in one sample (at most 0.5 m)";
    ChahanRecording *r = chahan_recording_parse((const uint8_t *)good, (uint32_t)strlen(good));
    const double *s;
    CHECK(chahan_recording_status(r) == CHAHAN_OK, "a good recording refused: %.*s",
          (int)chahan_recording_error_len(r), chahan_recording_error(r));
    CHECK(chahan_recording_sample_count(r) == 2, "sample count");
    CHECK(chahan_recording_sample_stride(r) == CHAHAN_RECORDING_STRIDE_TOOL, "stride");
    CHECK(chahan_recording_tool_kind(r) == 1u, "tool kind");
    s = chahan_recording_samples(r);
    CHECK(s != NULL && s[15] == 0.25 && s[23] == 0.06 && s[29] == 1.0, "sample buffer");
    CHECK(chahan_recording_description_len(r) == 4 &&
              memcmp(chahan_recording_description(r), "stir", 4) == 0,
          "description");
    CHECK(chahan_recording_scene_json_len(r) == strlen("{\"volume_m3\":0.0012}") &&
              memcmp(chahan_recording_scene_json(r), "{\"volume_m3\":0.0012}",
                     chahan_recording_scene_json_len(r)) == 0,
          "scene: %.*s", (int)chahan_recording_scene_json_len(r), chahan_recording_scene_json(r));
    chahan_recording_free(r);

    r = chahan_recording_parse((const uint8_t *)bad, (uint32_t)strlen(bad));
    CHECK(chahan_recording_status(r) == CHAHAN_E_PARSE, "a position jump accepted");
    CHECK(chahan_recording_error_line(r) == 3, "error line %u", chahan_recording_error_line(r));
    CHECK(chahan_recording_error_len(r) == strlen(expected) &&
              memcmp(chahan_recording_error(r), expected, strlen(expected)) == 0,
          "error: %.*s", (int)chahan_recording_error_len(r), chahan_recording_error(r));
    CHECK(chahan_recording_samples(r) == NULL && chahan_recording_sample_count(r) == 0,
          "a refused recording has samples");
    chahan_recording_free(r);
    r = chahan_recording_parse((const uint8_t *)"", 0);
    CHECK(chahan_recording_status(r) == CHAHAN_E_PARSE && chahan_recording_error_line(r) == 1,
          "an empty file accepted");
    chahan_recording_free(r);
    CHECK(chahan_recording_status(NULL) == CHAHAN_E_NULL, "null handle");
    printf("ok recording parse: good v2 read as one buffer, a jump refused with its line\n");
}

/* Recordings written, posed and counted by the model; the scene and heights of a simulation. */
static void check_recording_write(void) {
    const double samples[16] = {0, 0, 0.15, 0, 0, 0, 0, 1, 0.1, 0.02, 0.15, 0, 0, 0, 0, 1};
    const char *scene = "{\"model\":\"lattice-only\"}";
    double pose[7], area, sum = 0.0;
    const double *h;
    uint32_t i, n;
    ChahanRecording *r = chahan_recording_new(samples, 2, CHAHAN_RECORDING_STRIDE, 0,
                                              (const uint8_t *)"two", 3,
                                              (const uint8_t *)scene, (uint32_t)strlen(scene));
    ChahanRecording *back;
    ChahanSim *sim;
    const char *text;
    CHECK(chahan_recording_status(r) == CHAHAN_OK, "built recording refused: %.*s",
          (int)chahan_recording_error_len(r), chahan_recording_error(r));
    text = chahan_recording_jsonl(r);
    CHECK(text != NULL && strstr(text, "\"scene\":{\"model\":\"lattice-only\"}") != NULL,
          "written text: %.*s", (int)chahan_recording_jsonl_len(r), text);
    back = chahan_recording_parse((const uint8_t *)text, chahan_recording_jsonl_len(r));
    CHECK(chahan_recording_status(back) == CHAHAN_OK, "the written text does not parse");
    CHECK(chahan_recording_pose_at(back, 0.05, pose) == CHAHAN_OK && fabs(pose[0] - 0.01) < 1e-15,
          "pose at 0.05 s: x = %g", pose[0]);
    CHECK(chahan_recording_pose_at(back, NAN, pose) == CHAHAN_E_INVALID_ARGUMENT &&
              chahan_recording_last_error_len(back) > 0,
          "a NaN time accepted");
    CHECK(chahan_recording_tool_pose_at(back, 0.0, pose) == CHAHAN_E_INVALID_ARGUMENT,
          "a tool pose without a tool");
    CHECK(chahan_recording_step_count(back, 120.0) == 12, "steps %lld",
          (long long)chahan_recording_step_count(back, 120.0));
    CHECK(chahan_recording_duration_s(back) == 0.1, "duration");
    chahan_recording_free(back);
    chahan_recording_free(r);
    r = chahan_recording_new(samples, 2, CHAHAN_RECORDING_STRIDE_TOOL, 0, NULL, 0, NULL, 0);
    CHECK(chahan_recording_status(r) == CHAHAN_E_PARSE && chahan_recording_error_len(r) > 0,
          "a wrong stride accepted");
    chahan_recording_free(r);

    sim = chahan_sim_new(CHAHAN_CONTAINER_ROUND_PAN, CHAHAN_LATTICE_RING, 10.0,
                         CHAHAN_MODEL_LATTICE_ONLY, 3u, 0.0008);
    CHECK(chahan_sim_write_scene(sim, 120.0) == CHAHAN_OK &&
              strstr(chahan_sim_scene_json(sim), "\"model\":\"lattice-only\"") != NULL,
          "scene: %.*s", (int)chahan_sim_scene_json_len(sim), chahan_sim_scene_json(sim));
    CHECK(chahan_sim_write_scene(sim, NAN) == CHAHAN_E_INVALID_ARGUMENT, "a NaN rate accepted");
    n = chahan_sim_lattice_len(sim, 0);
    h = chahan_sim_height(sim, 0);
    area = chahan_sim_cell_area_m2(sim, 0);
    for (i = 0; i < n; i++) sum += h[i];
    CHECK(fabs(sum * area - chahan_sim_volumes(sim)[1]) < 1e-15, "heights x cell area %g",
          sum * area);
    chahan_sim_free(sim);
    printf("ok recording write: written, read back, posed and counted; scene and heights\n");
}

int main(void) {
    check_create();
    check_step();
    check_replay();
    check_recording_parse();
    check_recording_write();
    printf("%d passed, 0 failed\n", checks);
    return 0;
}
