/*
 * libhost.h -- the host's native kernel: free rigid bodies and their generalized-alpha step.
 *
 * Each body has coordinates q = (x, y, z of its reference point, roll, pitch, yaw), R = Rz Ry Rx, and
 * obeys the Newton-Euler equations about the reference point with no small-angle shortcut; a
 * constant added-mass matrix (A_inf) joins its mass. The loads come from the host through a
 * callback: the kernel writes the trial states into the bound arrays, the callback fills the bound
 * forces (6 per body, global frame, about the reference point).
 *
 *   lh_create    masses, centres of mass, inertias, added masses
 *   lh_bind      the caller's arrays, once
 *   lh_start     accelerations of the bound (q, qd)
 *   lh_step      one step, Newton iterations calling the loads back
 *   lh_save_state / lh_restore_state   what a step carries beyond the bound arrays (checkpoints)
 *   lh_destroy
 *
 * Every call returns an lh_status; errors are kept per instance (lh_last_error).
 *
 * Versions: 0.4 (this one) adds native load kernels (lh_add_kernel: another library's trial loads,
 * called without the host's Python), the weight (lh_set_gravity) and the held loads (lh_bind_applied)
 * added by libhost itself, so that the Python callback is optional (NULL: none), and the step's start t0
 * to lh_accelerations; 0.3 added lh_bind_load_change, Newton's first iterate from the loads' change
 * known before the step; 0.2 took the full (6 count)^2 added-mass matrix in
 * lh_create, so that bodies coupled hydrodynamically (multi-body WAMIT data) carry their cross
 * terms, and added lh_version; 0.1 took 36 values per body.
 */
#ifndef LIBHOST_H
#define LIBHOST_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
#define LH_VERSION_MAJOR 0
#define LH_VERSION_MINOR 4

/* LH_VERSION_MAJOR * 1000 + LH_VERSION_MINOR of the library itself (to check it matches this header). */
int lh_version(void);

typedef enum { LH_OK = 0, LH_ERR_ARGUMENT = 1, LH_ERR_NOT_CONVERGED = 2, LH_ERR_CALLBACK = 3 } lh_status;

/* Fill the bound forces for the bound trial states at time t; non-zero stops the step. */
typedef int (*lh_forces_fn)(void* user, double t);

/* A native load kernel: another library's loads at the trial states, called at every evaluation after
 * the callback, with t0 the start of the step the trial time t lies in (t0 = t: the committed state), and
 * the bound arrays of the trial states (q 6, position 3, rotation 9, velocity 3, angular velocity 3 per
 * body). It adds its loads (6 per body, global, about the reference points) to `forces`; non-zero stops
 * the step with the message its lh_kernel_error_fn gives. */
typedef int (*lh_kernel_fn)(void* user, double t0, double t, const double* q, const double* position,
                            const double* rotation, const double* velocity, const double* angular_velocity,
                            double* forces);
typedef const char* (*lh_kernel_error_fn)(void* user);

typedef struct lh_bodies lh_bodies;

/* count bodies: the reference point at rest (3 each, global), mass (kg), cm (3 each, body frame,
 * from the reference point), inertia (9 each, row-major, about the reference point, body frame),
 * added mass ((6 count)^2, row-major, global, constant: each body's own 6 x 6 block on the diagonal,
 * block (i, j) the force on body i per acceleration of body j, as multi-body WAMIT data give). */
lh_bodies* lh_create(int count, const double* origin, const double* mass, const double* cm, const double* inertia,
                     const double* added_mass, char* error, int error_size);
void lh_destroy(lh_bodies* bodies);
const char* lh_last_error(const lh_bodies* bodies);

/* The caller's arrays: q, qd, qdd (6 each; during a step q and qd show the trial state the loads
 * are asked at, and at its end the end state); that trial state also as position (3),
 * rotation (9, row-major body-to-global), velocity (3), angular velocity (3), angular acceleration
 * (3, at the state lh_start / lh_step leave); forces (6 each) the callback fills. */
int lh_bind(lh_bodies* bodies, double* q, double* qd, double* qdd, double* position, double* rotation,
            double* velocity, double* angular_velocity, double* angular_acceleration, double* forces);

/* Optional: reactions (6 each, global, about the reference point) of structures a body carries
 * whose motion another solver follows, such as a flexible tower's modes: held over a step (read at
 * its start) and balanced with the bodies' inertia, so generalized-alpha weights them as the mass
 * terms (alpha_m), not as the loads (alpha_f). */
int lh_bind_reactions(lh_bodies* bodies, double* reactions);

/* Optional: the loads' change over the next step (6 each, global, about the reference point) as far
 * as the caller knows it before the step (held turbine loads, wave excitation); read at each step's
 * start. Newton's first iterate then solves the step's equations with the last loads plus this
 * change, instead of repeating the last acceleration: a closer start, the converged step the same
 * within the tolerance. */
int lh_bind_load_change(lh_bodies* bodies, double* change);

/* Optional: loads held over a step (6 each, global, about the reference point), such as the turbines';
 * added at every evaluation. */
int lh_bind_applied(lh_bodies* bodies, double* applied);

/* The weight (mass times g, down -z, at the centre of mass) added at every evaluation; 0 (the default):
 * none, the callback's to give. */
int lh_set_gravity(lh_bodies* bodies, double g);

/* A native load kernel for the evaluations from now on, after those added before (lh_kernel_fn);
 * `error` may be NULL. lh_clear_kernels removes them all. */
int lh_add_kernel(lh_bodies* bodies, lh_kernel_fn kernel, lh_kernel_error_fn error, void* user);
int lh_clear_kernels(lh_bodies* bodies);

/* Fill the bound position, rotation, velocity and angular velocity from the bound q and qd (after
 * the caller set them: before the first start, or to restart from a new state). */
int lh_place(lh_bodies* bodies);

/* Generalized-alpha (Chung & Hulbert 1993, force averaging) with spectral radius rho_inf; Newton
 * stops when |correction| <= tolerance |acceleration| (2-norms). */
int lh_set_scheme(lh_bodies* bodies, double rho_inf, double tolerance, int max_iterations);

/* Every evaluation's loads: the callback's (if `forces` is not NULL; else none), then the applied loads,
 * the weight and the kernels' added to the bound forces. */

/* The accelerations qdd of the bound (q, qd) at time t, within the step that started at t0 (t0 = t: the
 * committed state; the loads evaluated once). */
int lh_accelerations(lh_bodies* bodies, double t0, double t, lh_forces_fn forces, void* user);

/* Start: lh_accelerations at t0 = t, and the state generalized-alpha carries. */
int lh_start(lh_bodies* bodies, double t, lh_forces_fn forces, void* user);

/* One step t -> t + h of the bound state; stiffness and damping ((6 n)^2 row-major) are the loads'
 * estimates for the iteration matrix. The end state is the last one the loads were evaluated at. */
int lh_step(lh_bodies* bodies, double t, double h, const double* stiffness, const double* damping,
            lh_forces_fn forces, void* user);

/* Newton iterations of the last step. */
int lh_iterations(const lh_bodies* bodies);

/* What generalized-alpha carries from one step to the next besides the bound q, qd, qdd: the mass
 * matrix, the loads and the reactions of the last evaluated state (force averaging) and whether
 * lh_start ran.
 * lh_state_size gives the number of doubles; lh_save_state writes them, lh_restore_state reads them
 * back (the caller restores its bound arrays itself). A wrong size is LH_ERR_ARGUMENT. */
int lh_state_size(const lh_bodies* bodies);
int lh_save_state(const lh_bodies* bodies, double* state, int size);
int lh_restore_state(lh_bodies* bodies, const double* state, int size);
/* cffi-end */

#ifdef __cplusplus
}
#endif

#endif
