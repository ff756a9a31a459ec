/*
 * libfast.h -- the whole public ABI of libfast, orcawind's turbine library.
 *
 * A turbine (rotor, nacelle, tower) driven by the prescribed motion of the
 * body it stands on. The host owns that body (its mass includes the
 * turbine's); libfast returns only the aerodynamic loads.
 *
 * Life cycle, as FMI co-simulation:
 *
 *   lf_create / lf_create_from_file   read a turbine model, allocate
 *   lf_set_*                          wind, time step, rotor speed, pitch
 *   lf_bind_*                         hand over caller-owned arrays (once)
 *   lf_set_controller_*               optional: a controller drives the rotor
 *   lf_start(t0)                      read the kinematics at t0, initial loads
 *   lf_step(t) ... lf_step(t)         sub-step to t, write loads and outputs
 *   lf_save_state / lf_restore_state  optional: a checkpoint, and a run continued from it
 *   lf_end                            the controller's last call
 *   lf_destroy                        free
 *
 * Frames and units: SI, right-handed global frame with z up (OpenFAST's
 * inertial frame); angles in radians at this interface. Output channels use
 * OpenFAST's names and units (see lf_output_name / lf_output_unit).
 *
 * Kinematics array (LF_KIN_SIZE doubles), all of the tower-base point, in
 * the global frame:
 *   [0..2]   position
 *   [3..11]  orientation R (body-to-global rotation matrix, row-major:
 *            R[i][j] at 3 + 3*i + j); a vector v_b in the body frame is
 *            R v_b in the global frame
 *   [12..14] linear velocity
 *   [15..17] angular velocity
 *   [18..20] linear acceleration
 *   [21..23] angular acceleration
 * The turbine's own frame at the tower base has x downwind for zero
 * heading (the rotor faces -x), z along the tower.
 *
 * Loads array (LF_LOADS_SIZE doubles): aerodynamic force [0..2] (N) and
 * moment [3..5] (N m) on the turbine, in the global frame, about the
 * tower-base point. Unless the model sets spin_reaction 0, the moment also
 * holds the spinning drivetrain's reaction on the nacelle (-dH/dt of its
 * spin momentum: spin acceleration and gyroscopic moment), which a host
 * whose body carries the rotor as rigid mass would otherwise miss.
 * With a flexible tower (model keys tower_fa_dof1/2, tower_ss_dof1/2: ElastoDyn's
 * four tower modes, the rotor on the deflected top) the loads also hold
 * what the elastic tower adds beyond the rigid turbine mass the host
 * carries at the undeflected positions: the moment of the apparent weight
 * (gravity less the base acceleration) of the deflected tower and RNA,
 * (sum q_i p_i) x (g - a_base), and, unless the model sets
 * tower_inertial_loads 0, the inertial reaction of the elastic motion,
 * -sum p_i q_i'' (force) and -sum h_i q_i'' (moment about the base), p_i and
 * h_i being mode i's mass-weighted displacement and its moment. Without a
 * controller the rotor turns at its prescribed speed with the nacelle, so
 * its spin inertia is part of the RNA's in the tower modes. Left out:
 * Coriolis and centrifugal terms of the elastic motion in the rotating
 * base frame, and the tower's axial shortening. The tower-base loads with
 * gravity and inertia (TwrBs*t) are output channels.
 * With flexible blades (model keys blade_flap_dof1/2, blade_edge_dof: ElastoDyn's
 * flap 1/2 and edge 1 modes of every blade, the blade elements on the
 * deflected blades) the loads hold the aerodynamic forces at the deflected
 * nodes and what the deflection adds to the rigid rotor (to first order:
 * the inertial reaction of its motion, the apparent weight and the hub's
 * rigid-motion load on the deflected masses); tower, blades and (under a
 * controller) the rotor's spin are solved as one structure. Blade 1's tip
 * deflection and root moments (OoPDefl1, IPDefl1, RootMxc1, RootMyc1) are
 * output channels. RotSpeed, GenSpeed and the controller's speeds are
 * relative to the nacelle (which turns with the platform and the tower top).
 *
 * Every function returns an lf_status; on error the message is kept in the
 * instance (lf_last_error). Nothing here calls exit() or abort(), and no
 * state is shared between instances.
 *
 * Versioning: LF_VERSION_MAJOR changes when a call, an array layout or a
 * status code changes meaning; LF_VERSION_MINOR when something is added;
 * LF_VERSION_PATCH for fixes. A host checks lf_version() against the
 * header it was built with.
 */
#ifndef LIBFAST_H
#define LIBFAST_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
#define LF_VERSION_MAJOR 0
#define LF_VERSION_MINOR 11
#define LF_VERSION_PATCH 0

#define LF_KIN_SIZE 24
#define LF_LOADS_SIZE 6

/* Status codes. */
#define LF_OK 0
#define LF_ERR_NULL 1        /* a null handle or pointer argument */
#define LF_ERR_MODEL 2       /* the turbine model is malformed or inconsistent */
#define LF_ERR_UNBOUND 3     /* lf_start/lf_step before the arrays were bound */
#define LF_ERR_TIME 4        /* a step backwards in time, or a bad time step */
#define LF_ERR_STATE 5       /* a call out of order (e.g. lf_step before lf_start) */
#define LF_ERR_ARGUMENT 6    /* an argument out of its range */
#define LF_ERR_NUMERIC 7     /* non-finite input kinematics or results */
#define LF_ERR_IO 8          /* a file could not be read */
#define LF_ERR_CONTROLLER 9  /* the controller could not be loaded, or asked to stop */

typedef struct lf_turbine lf_turbine;

/* Version of the library as "MAJOR.MINOR.PATCH"; fills the numbers if the
 * pointers are non-null. */
const char *lf_version(int *major, int *minor, int *patch);

/* Build a turbine from the text of an orcawind turbine model (the format
 * `orcawind export-turbine` writes). On failure *out is NULL and, if
 * errbuf is non-null, the reason (with the line number) is written there. */
int lf_create(const char *model_text, size_t length, lf_turbine **out,
              char *errbuf, size_t errbuf_size);

/* As lf_create, reading the model from a file. */
int lf_create_from_file(const char *path, lf_turbine **out, char *errbuf,
                        size_t errbuf_size);

/* Free the instance. Safe on NULL. */
void lf_destroy(lf_turbine *t);

/* The message of the last error of this instance ("" if none). */
const char *lf_last_error(const lf_turbine *t);

/* Internal time step of the turbine (s); the default is the model's. */
int lf_set_time_step(lf_turbine *t, double dt);

/* Steady wind as InflowWind's WindType 1: horizontal speed at the
 * reference height, power-law exponent, propagation direction (rad, about
 * z, 0 = towards +x) and upflow angle (rad, positive upwards). Heights are
 * measured from z = 0 (mean sea level). */
int lf_set_wind_steady(lf_turbine *t, double speed, double ref_height,
                       double shear_exponent, double direction,
                       double upflow);

/* Uniform wind varying in time, as InflowWind's WindType 2 (speed column):
 * the speed at ref_height interpolated linearly between the n samples
 * (times increasing) and held outside them; the rest as lf_set_wind_steady. */
int lf_set_wind_uniform(lf_turbine *t, int n, const double *times, const double *speeds, double ref_height,
                        double shear_exponent, double direction, double upflow);

/* A full wind field, as InflowWind's WindType 3 (TurbSim's boxes): velocities u, v, w (m/s, in the
 * wind's frame: u along `direction`, rad about z) as float[nt][nz][ny][3] on the grid y0 + dy j,
 * z0 + dz i, every dt seconds, frozen turbulence convected at `speed`: a point at x along the
 * direction sees at time t the slice of time t - (x - x_start) / speed, x_start being where the
 * box's first slice is at t = 0 (InflowWind: half the grid width for a non-periodic TurbSim box, so
 * that the rotor starts inside it; 0 for a periodic one). Periodic boxes wrap in time, others hold
 * their ends; outside the grid the nearest edge holds. The caller owns `field` and keeps it alive
 * and unchanged while the turbine runs (no copy is made). */
int lf_bind_wind_field(lf_turbine *t, const float *field, int nt, int nz, int ny, double dt, double y0, double dy,
                       double z0, double dz, double speed, double direction, int periodic, double x_start);

/* Where the outputs Wind1VelX/Y/Z sample the wind: a fixed point (m, global, as InflowWind's
 * WindVxiList/WindVyiList/WindVziList), or NULL for the moving hub (the default). The controller's
 * hub wind speed is the hub's either way. */
int lf_set_wind_probe(lf_turbine *t, const double *point);

/* Rotor speed (rad/s, positive clockwise seen from upwind): prescribed for
 * good without a controller; the initial speed with one. */
int lf_set_rotor_speed(lf_turbine *t, double omega);

/* Blade pitch angles (rad), one per blade: prescribed without a controller,
 * initial with one. */
int lf_set_blade_pitch(lf_turbine *t, const double *pitch, int n);

/* Initial rotor azimuth (rad, 0 = blade 1 up). Before lf_start. */
int lf_set_azimuth(lf_turbine *t, double azimuth);

/* What a controller sees and sets, once per communication interval. The
 * Bladed adapter maps it onto the avrSWAP records; a callback gets it as is.
 * Frames: "nacelle" has x along the shaft's horizontal projection (downwind),
 * z up. The platform block is of the tower base, as OpenFAST's extended
 * Bladed interface orders it: displacement x, y, z (m) and rotation x, y, z
 * (rad, from the start), their velocities, their accelerations. */
typedef struct lf_controller_io {
    int status;                 /* 0 first call, 1 running, -1 last call */
    double time;                /* s */
    double dt;                  /* s, communication interval */
    double rotor_speed;         /* rad/s */
    double generator_speed;     /* rad/s, high-speed shaft */
    double blade_pitch[3];      /* rad, actual */
    double generator_torque;    /* N m, applied, high-speed shaft */
    double electrical_power;    /* W */
    double shaft_power;         /* W, mechanical, at the generator */
    double hub_wind_speed;      /* m/s, horizontal, at the hub */
    double yaw_error;           /* rad, wind direction relative to the nacelle */
    double nacelle_heading;     /* rad, about z */
    double azimuth;             /* rad, blade 1, 0 = up */
    double tower_top_acceleration[2];       /* m/s^2, nacelle x (fore-aft) and y */
    double nacelle_angular_acceleration[3]; /* rad/s^2, nacelle x, y (fore-aft pitch), z */
    double platform[18];
    double generator_torque_demand;         /* N m, set by the controller */
    double pitch_demand[3];                 /* rad, set by the controller */
    char message[512];                      /* the controller's message */
} lf_controller_io;

/* A controller as a function: return 0 to go on, < 0 to stop the run (with
 * io->message), > 0 to go on with io->message as a warning. */
typedef int (*lf_controller_fn)(void *user, lf_controller_io *io);

/* A controller in a Bladed-style shared library (DISCON), as OpenFAST's
 * ServoDyn calls it. Each instance loads its own copy of the library, so
 * controllers that keep global state (ROSCO does) stay apart. infile is
 * passed as DISCON's accINFILE, outname as avcOUTNAME (the root name of the
 * controller's own files). dt: communication interval (s), 0 = the turbine
 * time step. The library is loaded at once; a missing file or a library
 * without DISCON is reported here. */
int lf_set_controller_bladed(lf_turbine *t, const char *library, const char *infile, const char *outname,
                             double dt);

/* A controller as a C function (or a cffi callback); dt as above. */
int lf_set_controller_callback(lf_turbine *t, lf_controller_fn fn, void *user, double dt);

/* Pitch actuator between the controller's demand and the blade:
 * kind 0 none (the blade follows the demand), 1 first order (parameter:
 * time constant, s), 2 second order (natural frequency, rad/s, and damping
 * ratio); rate_limit (rad/s, 0 = none) applies to kinds 1 and 2. */
int lf_set_pitch_actuator(lf_turbine *t, int kind, double parameter, double damping, double rate_limit);

/* Caller-owned arrays, bound once; lf_step reads and writes them in place.
 * kinematics: LF_KIN_SIZE doubles (input, valid at the time passed to the
 * next lf_start/lf_step); loads: LF_LOADS_SIZE doubles (output, at the
 * terminal sub-step); outputs: lf_output_count() doubles (output).
 * mean_loads is optional: LF_LOADS_SIZE doubles, the loads averaged over
 * the sub-steps of the last lf_step (all but the flexible tower's inertial
 * reaction, which is the terminal sub-step's: see lf_correct). */
int lf_bind_kinematics(lf_turbine *t, const double *kinematics);
int lf_bind_loads(lf_turbine *t, double *loads);
int lf_bind_outputs(lf_turbine *t, double *outputs, int n);
int lf_bind_mean_loads(lf_turbine *t, double *mean_loads);
/* Optional: LF_LOADS_SIZE doubles, the flexible tower's inertial reaction
 * at the end of the last lf_step or lf_correct (global frame, about the
 * tower base), which loads and mean_loads include. */
int lf_bind_reaction(lf_turbine *t, double *reaction);

/* Number of output channels, their names and units (OpenFAST's). Name and
 * unit are NULL for an index out of range. */
int lf_output_count(const lf_turbine *t);
const char *lf_output_name(const lf_turbine *t, int i);
const char *lf_output_unit(const lf_turbine *t, int i);

/* Initialise at time t0 with the kinematics in the bound array. */
int lf_start(lf_turbine *t, double t0);

/* Advance to time t_end (>= the current time) in sub-steps of at most the
 * turbine time step; the sub-step count comes from the time markers, so
 * t_end need not be a multiple of it. The kinematics are interpolated
 * between those of the previous call and those now in the bound array
 * (taken as valid at t_end): positions and velocities on cubic Hermite
 * curves through the end values and their derivatives (velocities and
 * accelerations), accelerations linearly, the orientation along the relative
 * rotation. */
int lf_step(lf_turbine *t, double t_end);

/* Optional, for a host that solves its body implicitly with the flexible
 * tower's inertial reaction (tower_inertial_loads 1). Fed back a step late,
 * that reaction acts on a floating body as a negative added mass of about
 * the RNA's size, and the coupling diverges at the steps a platform solver
 * takes. Instead, per host step of length h:
 *   1. lf_step towards a predicted target;
 *   2. the host solves its body with the reaction (lf_bind_reaction) less
 *      S a_target, balanced with its inertia, and with -S added to its
 *      mass matrix, S from lf_load_sensitivity(h) (the
 *      tower-base frame at rest: the reaction about the base, from the
 *      base's acceleration [a; alpha] at the end of the step; row-major
 *      6x6; zeros for a rigid tower or tower_inertial_loads 0; the
 *      tower's share only: the flexible blades' reaction follows the base
 *      acceleration too, and is not in it yet);
 *   3. lf_correct with the solved end state in the bound kinematics array:
 *      libfast moves the tower's modes to where that state would have
 *      taken them (they are linear in the base acceleration) and starts the
 *      next step from it.
 * The mean loads (lf_bind_mean_loads) hold that reaction at the terminal
 * sub-step, not its mean, for this balance at the end of the step.
 * lf_correct is refused before lf_start; call lf_save_state after it, not
 * between lf_step and lf_correct. */
int lf_load_sensitivity(lf_turbine *t, double span, double *matrix);
int lf_correct(lf_turbine *t);

/* End the run: the controller's last call (status -1). lf_step after it
 * is refused; lf_destroy calls it if it was not called. */
int lf_end(lf_turbine *t);

/* Current time of the instance (s). */
double lf_time(const lf_turbine *t);

/* Dynamic stall of one blade section on its own, as AeroDyn's unsteady-aerodynamics driver runs it:
 * the section of airfoil table `airfoil` (0-based, in the model's order) with chord `chord` (m)
 * through n samples, dt seconds apart, of angle of attack alpha (rad) and relative wind speed (m/s);
 * cl, cd and cm (n each) get its coefficients. mode: 0 the static polar, 3 Beddoes-Leishman, 6 Oye
 * (the model's ua_mode is not used). The section starts at rest at the first sample. Independent of
 * the turbine's own state. */
int lf_section_response(lf_turbine *t, int airfoil, int mode, double chord, double dt, int n, const double *alpha,
                        const double *speed, double *cl, double *cd, double *cm);

/* Checkpoints. A saved state is an opaque byte string: a header (magic "LFSTATE", state format,
 * library version, a fingerprint of the model text), every evolving state of the turbine (time,
 * azimuth, rotor and generator speed, shaft twist, pitch actuators, tower modes, each blade element's
 * BEM guess and dynamic-inflow filters, the previous kinematics the sub-steps interpolate from, the
 * controller's timing and demands, the loads and channels of the last step) and a checksum.
 * Configuration (wind, time step, controller, actuator kind) is not in it: the host sets it up again.
 * The controller's own state is reached by replay: the state holds every call made to the controller
 * since lf_start (42 doubles each), and lf_restore_state makes them again, in order, to the instance's
 * fresh controller, then checks that its demands are the saved ones (a controller that is not
 * deterministic is refused with LF_ERR_CONTROLLER).
 * Both between lf_start and lf_end (LF_ERR_STATE otherwise). */

/* The size (bytes) of the instance's state now. */
int lf_state_size(lf_turbine *t, size_t *size);

/* Writes the state into buffer (size bytes, at least lf_state_size's; LF_ERR_ARGUMENT if smaller). */
int lf_save_state(lf_turbine *t, void *buffer, size_t size);

/* Continues from a saved state, in place of lf_start: the instance, created from the same model text
 * and set up as the saved one was (time step, wind, controller, actuator; arrays bound), takes the
 * saved time and state, and the bound loads and outputs are those of the saved instance. Also on a
 * running instance without a controller (a controller library cannot be rewound: LF_ERR_STATE).
 * A state of another model, another state format, or truncated or corrupted is refused with
 * LF_ERR_ARGUMENT and a message; after any failure the instance is unstarted (lf_start or another
 * lf_restore_state). */
int lf_restore_state(lf_turbine *t, const void *buffer, size_t size);
/* cffi-end */

#ifdef __cplusplus
}
#endif

#endif /* LIBFAST_H */
