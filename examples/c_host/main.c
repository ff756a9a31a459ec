/*
 * A host in plain C: runs the turbine from a model file that `orcawind export-turbine` wrote,
 * on a platform surging and pitching sinusoidally, and writes the aerodynamic loads to CSV.
 * No Python at run time.
 *
 *   c_host MODEL OUT.csv [wind m/s] [rotor rpm] [pitch deg] [tmax s]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "libfast.h"

#define PI 3.14159265358979323846

static const double kSurgeAmplitude = 2.0, kSurgePeriod = 60.0;  /* m, s */
static const double kPitchAmplitude = 2.0, kPitchPeriod = 30.0;  /* deg, s */
static const double kTowerBase = 15.0;                           /* m above the platform origin */
static const double kHostStep = 0.2;                             /* s */

/* Tower-base kinematics of a platform surging (x) and pitching (about y) about its origin. */
static void platform_motion(double t, double *k) {
    const double ws = 2 * PI / kSurgePeriod, wp = 2 * PI / kPitchPeriod;
    const double x = kSurgeAmplitude * sin(ws * t), xd = kSurgeAmplitude * ws * cos(ws * t);
    const double xdd = -kSurgeAmplitude * ws * ws * sin(ws * t);
    const double a = kPitchAmplitude * PI / 180.0;
    const double th = a * sin(wp * t), thd = a * wp * cos(wp * t), thdd = -a * wp * wp * sin(wp * t);
    const double c = cos(th), s = sin(th), h = kTowerBase;
    memset(k, 0, LF_KIN_SIZE * sizeof(double));
    /* R = Ry(theta); the base point r = R (0, 0, h) = (h s, 0, h c) */
    k[0] = x + h * s;
    k[2] = h * c;
    k[3] = c, k[5] = s, k[7] = 1.0, k[9] = -s, k[11] = c;
    k[12] = xd + h * c * thd;                      /* v = v0 + w x r, w = (0, thd, 0) */
    k[14] = -h * s * thd;
    k[16] = thd;
    k[18] = xdd + h * (c * thdd - s * thd * thd);  /* a = a0 + alpha x r + w x (w x r) */
    k[20] = -h * (s * thdd + c * thd * thd);
    k[22] = thdd;
}

static int check(lf_turbine *t, int status, const char *what) {
    if (status != LF_OK) {
        fprintf(stderr, "c_host: %s failed (%d): %s\n", what, status, lf_last_error(t));
        return 1;
    }
    return 0;
}

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: %s MODEL OUT.csv [wind m/s] [rotor rpm] [pitch deg] [tmax s]\n", argv[0]);
        return 2;
    }
    const double wind = argc > 3 ? atof(argv[3]) : 8.0;
    const double rpm = argc > 4 ? atof(argv[4]) : 5.69;
    const double pitch_deg = argc > 5 ? atof(argv[5]) : 0.1;
    const double tmax = argc > 6 ? atof(argv[6]) : 60.0;

    char error[1024];
    lf_turbine *t = NULL;
    if (lf_create_from_file(argv[1], &t, error, sizeof error) != LF_OK) {
        fprintf(stderr, "c_host: %s\n", error);
        return 1;
    }
    const int n = lf_output_count(t);
    double kinematics[LF_KIN_SIZE], loads[LF_LOADS_SIZE];
    double *outputs = calloc((size_t)n, sizeof(double));
    const double pitch[3] = {pitch_deg * PI / 180.0, pitch_deg * PI / 180.0, pitch_deg * PI / 180.0};
    int failed = !outputs;
    failed = failed || check(t, lf_set_wind_steady(t, wind, 150.0, 0.0, 0.0, 0.0), "lf_set_wind_steady");
    failed = failed || check(t, lf_set_rotor_speed(t, rpm * PI / 30.0), "lf_set_rotor_speed");
    failed = failed || check(t, lf_set_blade_pitch(t, pitch, 3), "lf_set_blade_pitch");
    failed = failed || check(t, lf_bind_kinematics(t, kinematics), "lf_bind_kinematics");
    failed = failed || check(t, lf_bind_loads(t, loads), "lf_bind_loads");
    failed = failed || check(t, lf_bind_outputs(t, outputs, n), "lf_bind_outputs");
    FILE *csv = failed ? NULL : fopen(argv[2], "w");
    if (!failed && !csv) {
        fprintf(stderr, "c_host: cannot write %s\n", argv[2]);
        failed = 1;
    }
    int thrust = -1;
    for (int i = 0; i < n; ++i)
        if (strcmp(lf_output_name(t, i), "RtAeroFxh") == 0) thrust = i;
    if (!failed) {
        fprintf(csv, "Time,AeroFxi,AeroFyi,AeroFzi,AeroMxi,AeroMyi,AeroMzi,RtAeroFxh\n");
        platform_motion(0.0, kinematics);
        failed = check(t, lf_start(t, 0.0), "lf_start");
    }
    const int steps = (int)ceil(tmax / kHostStep - 1e-9);
    for (int k = 0; !failed && k <= steps; ++k) {
        const double time = k * kHostStep;
        if (k > 0) {
            platform_motion(time, kinematics);
            failed = check(t, lf_step(t, time), "lf_step");
        }
        if (!failed)
            fprintf(csv, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", time, loads[0], loads[1], loads[2],
                    loads[3], loads[4], loads[5], thrust >= 0 ? outputs[thrust] : 0.0);
    }
    if (!failed) failed = check(t, lf_end(t), "lf_end");
    if (csv) fclose(csv);
    free(outputs);
    lf_destroy(t);
    return failed;
}
