/*
 * libfast's ABI from C, for the sanitizer builds: misuse must return status codes (never crash or
 * touch memory it should not), and a normal run must give finite loads. The model file is the first
 * argument (written by `orcawind export-turbine`).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "libfast.h"

static int failures = 0;

#define EXPECT(cond)                                                   \
    do {                                                               \
        if (!(cond)) {                                                 \
            fprintf(stderr, "%s:%d: failed: %s\n", __FILE__, __LINE__, #cond); \
            ++failures;                                                \
        }                                                              \
    } while (0)

static void identity(double *k) {
    memset(k, 0, LF_KIN_SIZE * sizeof(double));
    k[2] = 15.0;
    k[3] = k[7] = k[11] = 1.0;
}

/* Checkpoints: misuse is refused, a state restored into a second instance steps as the first. */
static void check_state(lf_turbine *t, const char *model, double *kin, const double *loads1, const double *out1) {
    size_t size = 0;
    unsigned char *blob, *copy;
    double kin2[LF_KIN_SIZE], loads2[LF_LOADS_SIZE], *out2;
    char error[512];
    lf_turbine *u = NULL;
    const int n = lf_output_count(t);
    EXPECT(lf_state_size(NULL, &size) == LF_ERR_NULL && lf_state_size(t, NULL) == LF_ERR_NULL);
    EXPECT(lf_state_size(t, &size) == LF_OK && size > 64);
    blob = (unsigned char *)malloc(size);
    copy = (unsigned char *)malloc(size);
    EXPECT(lf_save_state(t, NULL, size) == LF_ERR_NULL);
    EXPECT(lf_save_state(t, blob, size - 1) == LF_ERR_ARGUMENT);
    EXPECT(lf_save_state(t, blob, size) == LF_OK);
    out2 = (double *)calloc((size_t)n, sizeof(double));
    if (lf_create_from_file(model, &u, error, sizeof error) != LF_OK) {
        ++failures;
        return;
    }
    memcpy(kin2, kin, sizeof kin2);
    EXPECT(lf_restore_state(u, blob, size) == LF_ERR_UNBOUND);
    EXPECT(lf_bind_kinematics(u, kin2) == LF_OK && lf_bind_loads(u, loads2) == LF_OK);
    EXPECT(lf_bind_outputs(u, out2, n) == LF_OK);
    EXPECT(lf_set_wind_steady(u, 10.0, 150.0, 0.14, 0.0, 0.0) == LF_OK);
    EXPECT(lf_restore_state(u, NULL, size) == LF_ERR_NULL);
    EXPECT(lf_restore_state(u, blob, 10) == LF_ERR_ARGUMENT);        /* shorter than its header */
    EXPECT(lf_restore_state(u, blob, size - 1) == LF_ERR_ARGUMENT);  /* truncated */
    EXPECT(strstr(lf_last_error(u), "truncated") != NULL);
    memcpy(copy, blob, size);
    copy[size / 2] ^= 0x40;
    EXPECT(lf_restore_state(u, copy, size) == LF_ERR_ARGUMENT);  /* corrupted */
    memcpy(copy, blob, size);
    copy[20] ^= 0x01;                                            /* the model fingerprint */
    EXPECT(lf_restore_state(u, copy, size) == LF_ERR_ARGUMENT);
    EXPECT(strstr(lf_last_error(u), "another turbine model") != NULL);
    memset(copy, 0, size);
    EXPECT(lf_restore_state(u, copy, size) == LF_ERR_ARGUMENT);  /* not a state at all */
    EXPECT(lf_step(u, 11.0) == LF_ERR_STATE);                    /* a failed restore leaves it unstarted */
    EXPECT(lf_restore_state(u, blob, size) == LF_OK);
    EXPECT(lf_time(u) == lf_time(t));
    EXPECT(lf_step(t, 11.0) == LF_OK && lf_step(u, 11.0) == LF_OK);
    EXPECT(lf_step(t, 11.2) == LF_OK && lf_step(u, 11.2) == LF_OK);
    EXPECT(memcmp(loads1, loads2, sizeof loads2) == 0 && memcmp(out1, out2, (size_t)n * sizeof(double)) == 0);
    EXPECT(lf_restore_state(t, blob, size) == LF_OK);  /* without a controller, also into a running instance */
    EXPECT(lf_time(t) == 10.0);
    lf_destroy(u);
    free(out2);
    free(copy);
    free(blob);
}

int main(int argc, char **argv) {
    char error[512];
    lf_turbine *t = NULL;
    const char *bad = "orcawind-turbine 1\nnum_blades 3\ntip_radius -1\nend\n";

    if (argc < 2) {
        fprintf(stderr, "usage: %s MODEL\n", argv[0]);
        return 2;
    }
    /* misuse without an instance */
    EXPECT(lf_create(NULL, 0, &t, error, sizeof error) == LF_ERR_NULL && t == NULL);
    EXPECT(lf_create(bad, strlen(bad), &t, error, sizeof error) == LF_ERR_MODEL && t == NULL);
    EXPECT(strstr(error, "line") != NULL);
    EXPECT(lf_create(bad, strlen(bad), &t, error, 4) == LF_ERR_MODEL);  /* a short buffer is truncated */
    EXPECT(strlen(error) == 3);
    EXPECT(lf_create_from_file("/nonexistent/model", &t, error, sizeof error) == LF_ERR_IO);
    EXPECT(lf_step(NULL, 1.0) == LF_ERR_NULL && lf_start(NULL, 0.0) == LF_ERR_NULL);
    EXPECT(lf_end(NULL) == LF_ERR_NULL);
    lf_destroy(NULL);

    if (lf_create_from_file(argv[1], &t, error, sizeof error) != LF_OK) {
        fprintf(stderr, "cannot load %s: %s\n", argv[1], error);
        return 1;
    }
    {
        double kin[LF_KIN_SIZE], loads[LF_LOADS_SIZE], *out;
        const double pitch[3] = {0.0, 0.0, 0.0};
        const int n = lf_output_count(t);
        int k, i;
        out = (double *)calloc((size_t)n, sizeof(double));
        identity(kin);
        EXPECT(lf_output_name(t, n) == NULL && lf_output_name(t, -1) == NULL);
        EXPECT(lf_start(t, 0.0) == LF_ERR_UNBOUND);
        EXPECT(lf_bind_outputs(t, out, n + 1) == LF_ERR_ARGUMENT);
        EXPECT(lf_set_blade_pitch(t, pitch, 2) == LF_ERR_ARGUMENT);
        EXPECT(lf_set_time_step(t, -1.0) == LF_ERR_TIME);
        EXPECT(lf_set_pitch_actuator(t, 7, 1.0, 1.0, 0.0) == LF_ERR_ARGUMENT);
        EXPECT(lf_set_controller_bladed(t, "/nonexistent.so", "x", "y", 0.0) == LF_ERR_CONTROLLER);
        EXPECT(lf_bind_kinematics(t, kin) == LF_OK && lf_bind_loads(t, loads) == LF_OK);
        EXPECT(lf_bind_outputs(t, out, n) == LF_OK);
        EXPECT(lf_set_wind_steady(t, 10.0, 150.0, 0.14, 0.0, 0.0) == LF_OK);
        EXPECT(lf_set_rotor_speed(t, 0.7) == LF_OK && lf_set_blade_pitch(t, pitch, 3) == LF_OK);
        EXPECT(lf_step(t, 1.0) == LF_ERR_STATE);
        EXPECT(lf_start(t, 0.0) == LF_OK);
        for (k = 1; k <= 50; ++k) EXPECT(lf_step(t, 0.2 * k) == LF_OK);
        EXPECT(lf_step(t, 1.0) == LF_ERR_TIME);
        kin[4] = NAN;
        EXPECT(lf_step(t, 20.0) == LF_ERR_NUMERIC);
        identity(kin);
        for (i = 0; i < LF_LOADS_SIZE; ++i) EXPECT(isfinite(loads[i]));
        EXPECT(loads[0] > 1e5);  /* thrust, N */
        check_state(t, argv[1], kin, loads, out);
        EXPECT(lf_end(t) == LF_OK && lf_step(t, 30.0) == LF_ERR_STATE);
        EXPECT(lf_save_state(t, loads, sizeof loads) == LF_ERR_STATE);  /* after lf_end */
        free(out);
    }
    lf_destroy(t);

    /* a full wind field: misuse, then a small box smaller than the rotor (its edges hold) */
    if (lf_create_from_file(argv[1], &t, error, sizeof error) != LF_OK) return 1;
    {
        double kin[LF_KIN_SIZE], loads[LF_LOADS_SIZE], *out;
        float field[4 * 3 * 5 * 3];
        const int n = lf_output_count(t);
        int k, i;
        out = (double *)calloc((size_t)n, sizeof(double));
        for (i = 0; i < 4 * 3 * 5 * 3; ++i) field[i] = (i % 3 == 0) ? 9.0f + 0.01f * (float)i : 0.1f;
        identity(kin);
        EXPECT(lf_bind_wind_field(NULL, field, 4, 3, 5, 0.5, -50.0, 25.0, 100.0, 50.0, 10.0, 0.0, 1, 0.0) == LF_ERR_NULL);
        EXPECT(lf_bind_wind_field(t, NULL, 4, 3, 5, 0.5, -50.0, 25.0, 100.0, 50.0, 10.0, 0.0, 1, 0.0) == LF_ERR_NULL);
        EXPECT(lf_bind_wind_field(t, field, 0, 3, 5, 0.5, -50.0, 25.0, 100.0, 50.0, 10.0, 0.0, 1, 0.0) == LF_ERR_ARGUMENT);
        EXPECT(lf_bind_wind_field(t, field, 4, 3, 5, 0.5, -50.0, 25.0, 100.0, 50.0, 0.0, 0.0, 1, 0.0) == LF_ERR_ARGUMENT);
        EXPECT(lf_bind_wind_field(t, field, 4, 3, 5, NAN, -50.0, 25.0, 100.0, 50.0, 10.0, 0.0, 1, 0.0) == LF_ERR_ARGUMENT);
        EXPECT(lf_bind_wind_field(t, field, 4, 3, 5, 0.5, -50.0, 25.0, 100.0, 50.0, 10.0, 0.0, 1, INFINITY) == LF_ERR_ARGUMENT);
        EXPECT(lf_bind_wind_field(t, field, 4, 3, 5, 0.5, -50.0, 25.0, 100.0, 50.0, 10.0, 0.3, 0, 130.0) == LF_OK);
        {
            const double probe[3] = {0.0, 0.0, 150.0}, bad[3] = {0.0, NAN, 150.0};
            EXPECT(lf_set_wind_probe(NULL, probe) == LF_ERR_NULL);
            EXPECT(lf_set_wind_probe(t, bad) == LF_ERR_ARGUMENT);
            EXPECT(lf_set_wind_probe(t, probe) == LF_OK && lf_set_wind_probe(t, NULL) == LF_OK);
        }
        EXPECT(lf_bind_kinematics(t, kin) == LF_OK && lf_bind_loads(t, loads) == LF_OK);
        EXPECT(lf_bind_outputs(t, out, n) == LF_OK && lf_set_rotor_speed(t, 0.7) == LF_OK);
        EXPECT(lf_start(t, 0.0) == LF_OK);
        for (k = 1; k <= 40; ++k) EXPECT(lf_step(t, 0.2 * k) == LF_OK);  /* past the box's 2 s: held */
        for (i = 0; i < LF_LOADS_SIZE; ++i) EXPECT(isfinite(loads[i]));
        EXPECT(loads[0] > 1e5);
        free(out);
    }
    lf_destroy(t);
    if (failures) fprintf(stderr, "%d failure(s)\n", failures);
    return failures ? 1 : 0;
}
