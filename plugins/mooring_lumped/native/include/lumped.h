/*
 * lumped.h -- the whole public ABI of liblumped, orcawind's lumped-mass
 * mooring solver.
 *
 * A mooring system is points and lines. Points are fixed (anchors),
 * coupled (fairleads: the host moves them) or free (connections, clump
 * weights, buoys). A line runs between two points as N segments whose
 * N - 1 inner nodes carry the line's lumped mass, added mass, weight,
 * buoyancy, Morison drag and seabed contact; its end nodes are the points,
 * which receive the line's half-segment mass and loads.
 *
 * Life cycle:
 *
 *   lm_create                 points, lines, environment -> a system
 *   lm_set_coupled            where the host puts the coupled points
 *   lm_statics                static equilibrium of every free node
 *   lm_step(h, commit)        advance from the committed state by h; a
 *                             step with commit = 0 is a trial (the host's
 *                             Newton iterations), commit = 1 keeps it
 *   lm_coupled_forces / lm_coupled_stiffness / lm_line_* / lm_point_*
 *   lm_destroy
 *
 * Frames and units: SI, global frame with z up and the still-water level at
 * z = 0, the seabed the plane z = -depth + sx x + sy y (flat by default).
 *
 * Every function returns an lm_status; on error the message is kept in the
 * system (lm_last_error). Nothing here calls exit() or abort().
 */
#ifndef LUMPED_H
#define LUMPED_H

#ifdef __cplusplus
extern "C" {
#endif

/* cffi-begin */
#define LM_VERSION_MAJOR 0
#define LM_VERSION_MINOR 2

typedef enum {
    LM_OK = 0,
    LM_ERR_ARGUMENT = 1,      /* a bad value or index */
    LM_ERR_NOT_CONVERGED = 2, /* statics or a step's Newton iterations */
    LM_ERR_DIVERGED = 3       /* non-finite state */
} lm_status;

typedef enum { LM_POINT_FIXED = 0, LM_POINT_COUPLED = 1, LM_POINT_FREE = 2 } lm_point_kind;

typedef enum {
    LM_IMPLICIT = 0, /* generalized-alpha at the host's step, Newton on a sparse LDL^T */
    LM_EXPLICIT = 1  /* second-order Runge-Kutta sub-steps of at most `parameter` s */
} lm_scheme;

typedef struct {
    double gravity;          /* m/s^2 */
    double water_density;    /* kg/m^3 */
    double depth;            /* m, the seabed at z = -depth */
    double seabed_stiffness; /* Pa/m, per contact area (MoorDyn's kbot) */
    double seabed_damping;   /* Pa s/m (MoorDyn's cbot) */
    double current[3];       /* m/s, uniform */
    double seabed_slope[2];  /* dz/dx, dz/dy of the seabed plane through (0, 0, -depth) */
    double friction[2];      /* Coulomb coefficients on the seabed: across and along the line */
    double slip_velocity;    /* m/s, friction reaches tanh(1) of its Coulomb value at this speed */
} lm_environment;

typedef struct {
    int kind;           /* lm_point_kind */
    double position[3]; /* m, global */
    double mass;        /* kg, a clump weight */
    double volume;      /* m^3, displaced: buoyancy */
    double drag_area;   /* m^2, Cd A for the point's own drag */
    double added_mass;  /* Ca: added mass rho Ca volume */
} lm_point;

typedef struct {
    int point_a, point_b;   /* point indices; node 0 is at point_a */
    int segments;           /* N >= 1 */
    double length;          /* m, unstretched */
    double diameter;        /* m, volume-equivalent */
    double mass_per_length; /* kg/m, in air */
    double ea;              /* N, axial stiffness (with a table: the secant of its last point) */
    double damping;         /* BA in N s; negative: a damping ratio -BA of the segment's critical damping */
    double cd, ca;          /* transverse drag and added-mass coefficients */
    double cd_axial, ca_axial;
    const double* strain;  /* optional tension-strain table (copied): strain >= 0, increasing, */
    const double* tension; /* tension in N; linear between points and beyond the last; NULL: EA */
    int table_points;      /* 0 for a constant EA, else >= 2 */
} lm_line;

typedef enum {
    LM_WINCH_FIXED = 0,   /* a constant unstretched length */
    LM_WINCH_PAYOUT = 1,  /* the unstretched length grows at a constant rate */
    LM_WINCH_TENSION = 2  /* a constant tension, whatever the length */
} lm_winch_mode;

/* An opaque mooring system. */
typedef struct lm_system lm_system;

/* A new system, or NULL with the reason in `error` (error_size bytes). */
lm_system* lm_create(const lm_environment* environment, const lm_point* points, int point_count,
                     const lm_line* lines, int line_count, char* error, int error_size);
void lm_destroy(lm_system* system);
const char* lm_last_error(const lm_system* system);

/* A winch wire: massless, elastic (EA, damping in N s), from path[0] (the drum) over the frictionless
 * pulleys path[1..count-2] to path[count-1]; the same tension on every part, each pulley loaded
 * along the bisector of its two parts. `length` is the unstretched length at t = 0, `value` the
 * payout rate (m/s) or the tension (N) by mode. Add winches before the first statics or step.
 * Returns the winch's index through `index`. */
int lm_add_winch(lm_system* system, const int* path, int count, int mode, double ea, double damping, double length,
                 double value, int* index);
/* Tension (N), unstretched length and geometric length (m) of a winch wire at the last step's end. */
int lm_winch_state(const lm_system* system, int winch, double* tension, double* unstretched, double* length);

/* Airy waves acting on the lines and points (drag on the relative velocity, and the fluid's
 * acceleration through Froude-Krylov and added mass), from `count` components: elevation at the
 * origin Re sum a e^{i (omega t + phase)}, travelling towards `direction` (rad about z), in water
 * of the system's depth. The kinematics are taken at the nodes' positions at the start of each step
 * (and above the still-water level at z = 0). count = 0 removes them. */
int lm_set_waves(lm_system* system, int count, const double* omega, const double* amplitude, const double* phase,
                 double direction);

/* Time integration: the scheme, generalized-alpha's spectral radius (implicit) or the largest
 * sub-step in s (explicit), and the implicit scheme's Newton position tolerance in m. */
int lm_set_scheme(lm_system* system, int scheme, double parameter, double tolerance);

/* Implicit scheme: do every step in `pieces` implicit pieces (a power of 2; 1, the default, is the whole
 * step: more resolve fast events such as a clump's snatch), and where Newton does not converge in a
 * step (a clump weight lifting off, a wire or a line going slack inside it) do it again in twice as
 * many, up to `max_pieces` (a power of 2 >= pieces, at most 64; 1 never splits). A split is a discrete
 * decision, so results then depend on it; the host's later trials of the same step keep the split. */
int lm_set_splitting(lm_system* system, int pieces, int max_pieces);

/* Positions and velocities of the coupled points (3 each, in point order) at the end of the next
 * step; the step moves them on the cubic Hermite path from the committed ones. The first call also
 * places the committed ones (the start); statics holds them where they were last set. */
int lm_set_coupled(lm_system* system, const double* positions, const double* velocities);
int lm_coupled_count(const lm_system* system);

/* Static equilibrium of every free node (line nodes and free points) for the coupled points where
 * they are; the largest remaining force, in N, goes to `residual`. Velocities become zero. */
int lm_statics(lm_system* system, double tolerance, int max_iterations, double* residual);

/* Advance from the committed state by h seconds. commit = 0: a trial (the next call starts again
 * from the committed state); commit = 1: the result becomes the committed state. */
int lm_step(lm_system* system, double h, int commit);
/* Keep the last trial step as the committed state (no new computation). */
int lm_commit(lm_system* system);

/* Force of the mooring on each coupled point (3 each, N, global) in the last step's end state. */
int lm_coupled_forces(const lm_system* system, double* forces);

/* d(force on the coupled points) / d(their positions), negated: (3 n) x (3 n) row-major, with the
 * free nodes in equilibrium (dynamic = 0) or responding within one step of h (dynamic = 1). */
int lm_coupled_stiffness(lm_system* system, int dynamic, double h, double* stiffness);

/* Node positions (3 (N + 1)), segment tensions (N) of a line; a point's position and velocity. */
int lm_line_nodes(const lm_system* system, int line, double* positions);
int lm_line_tensions(const lm_system* system, int line, double* tensions);
/* The force a line exerts on its end points (3 each, N, global): end tension, and the weight, drag,
 * seabed reaction and inertia of the half segment lumped there (OpenFAST's FAIRTEN / ANCHTEN are
 * their magnitudes). */
int lm_line_end_forces(const lm_system* system, int line, double* end_a, double* end_b);
int lm_point_state(const lm_system* system, int point, double* position, double* velocity);

/* Kinetic energy of the free nodes (their mass matrices, added mass included) and potential energy of
 * the whole system (weight less buoyancy about z = 0, axial strain, seabed springs), in J, at the last
 * step's end state: with drag and damping off their sum is conserved. */
int lm_energy(const lm_system* system, double* kinetic, double* potential);

/* Newton iterations of the last step, or iterations of the last statics. */
int lm_iterations(const lm_system* system);

/* Checkpoints: the committed state (node positions, velocities and accelerations, the implicit
 * scheme's history, the coupled points, the committed loads) as `size` doubles, between steps.
 * lm_save_state with a null state sets *size to the count needed; with a state of *size doubles it
 * writes them (LM_ERR_ARGUMENT, *size set to the count, if that is too few). lm_restore_state takes a state of a system created with the same points,
 * lines and winches; another one is refused (LM_ERR_ARGUMENT) and may leave this one unusable. */
int lm_save_state(const lm_system* system, double* state, int* size);
int lm_restore_state(lm_system* system, const double* state, int size);
/* The system riding on a host's rigid bodies, as a native load kernel for libhost (its lh_kernel_fn and
 * lh_kernel_error_fn, libhost.h): each coupled point, in order, fixed to body `body[i]` (0 to bodies - 1)
 * at `local[3 i]` (body frame, from the body's reference point). At each trial time t past the step's
 * start t0 the kernel places the coupled points, takes a trial step of t - t0 and adds the points' forces
 * to their bodies' loads; at t = t0 it adds the committed state's. The system must outlive the coupling. */
typedef struct lm_coupling lm_coupling;
lm_coupling* lm_coupling_create(lm_system* system, int bodies, const int* body, const double* local, char* error,
                                int error_size);
void lm_coupling_destroy(lm_coupling* coupling);
int lm_coupling_loads(void* coupling, double t0, double t, const double* q, const double* position,
                      const double* rotation, const double* velocity, const double* angular_velocity,
                      double* forces);
const char* lm_coupling_error(void* coupling);
/* Its last trial step: the time (NaN: none yet) and the coupled points' positions and velocities (3 each). */
int lm_coupling_last(const lm_coupling* coupling, double* t, double* positions, double* velocities);
/* cffi-end */

#ifdef __cplusplus
}
#endif

#endif
