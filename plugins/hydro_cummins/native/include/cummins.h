/*
 * cummins.h -- the whole public ABI of libcummins: the trial loads of orcawind's Cummins backend as a
 * native load kernel for libhost (libhost.h's lh_kernel_fn and lh_kernel_error_fn), so that the host's
 * Newton iterations need no call into Python.
 *
 * A kernel acts on one body and sees the motion of the `count` bodies its WAMIT rows couple it to, itself
 * among them (member `own`):
 *
 *   F = c(t) - K q - B u + (buoyancy - C q_h)_turned + damping
 *
 * q: each member's displacement from its reference point at rest, then its roll, pitch and yaw; u: its
 * velocity and angular velocity (global); K, B: 6 x 6 count, row-major; c(t): what the motion does not
 * change (wave excitation, preload, the radiation memory of past steps), given for the step's evaluation
 * times by lc_prepare; q_h: the body's own q in its heading frame (the yaw taken out), the restoring load
 * turned back by the yaw; damping: -(R D1 v + R D2 |v| v) per half, v = (R^T u, R^T w) in body axes.
 *
 *   lc_create, lc_prepare (before each step), lc_loads (libhost calls it), lc_last, lc_destroy
 *
 * Every function returns 0 or an error; lc_error gives the last message.
 */
#ifndef CUMMINS_H
#define CUMMINS_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
typedef struct lc_kernel lc_kernel;

/* A kernel, or NULL with the reason in `error`. body: each member's libhost body index; origin: each
 * member's reference point at rest (3 each); stiffness, instant: 6 x 6 count; restoring, linear and
 * quadratic damping: 6 x 6; buoyancy: 6 (row-major throughout). */
lc_kernel* lc_create(int count, const int* body, const double* origin, int own, const double* stiffness,
                     const double* instant, const double* restoring, const double* buoyancy,
                     const double* linear_damping, const double* quadratic_damping, char* error, int error_size);
void lc_destroy(lc_kernel* kernel);

/* c(t) at the step's evaluation times (count of them, at most 4; 6 values each): an evaluation at
 * another time is an error. */
int lc_prepare(lc_kernel* kernel, int count, const double* times, const double* constant);

int lc_loads(void* kernel, double t0, double t, const double* q, const double* position, const double* rotation,
             const double* velocity, const double* angular_velocity, double* forces);
const char* lc_error(void* kernel);

/* The last evaluation: its time (NaN: none yet), q and u (6 count each) and the load (6). */
int lc_last(const lc_kernel* kernel, double* t, double* q, double* u, double* load);
/* cffi-end */

#ifdef __cplusplus
}
#endif

#endif
