// The mooring system: nodes, segments and the loads on them (see lumped.h for the model).
#pragma once

#include <array>
#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "envelope.hpp"
#include "lumped.h"

namespace lumped {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct Line {
    lm_line spec;
    int first_inner;    // node index of the first inner node
    int first_segment;  // segment index of segment 0
    double area;        // pi d^2 / 4
    double l0;          // unstretched segment length
    double damping;     // BA in N s, a ratio already converted
    double contact_softening;  // m, half the resting penetration into the seabed
    std::vector<double> strain, tension;  // a tension-strain table, or empty for a constant EA

    // tension and dT/d(strain) at a strain > 0
    std::pair<double, double> elastic(double e) const {
        if (strain.empty()) return {spec.ea * e, spec.ea};
        std::size_t k = 1;
        while (k + 1 < strain.size() && strain[k] < e) ++k;
        const double slope = (tension[k] - tension[k - 1]) / (strain[k] - strain[k - 1]);
        const double t = tension[k - 1] + slope * (e - strain[k - 1]);
        return {std::max(0.0, t), t > 0 ? slope : 0.0};  // where the table gives no pull, no stiffness
    }

    int node(int k) const {
        return k == 0 ? spec.point_a : (k == spec.segments ? spec.point_b : first_inner + k - 1);
    }
};

struct Winch {
    std::vector<int> path;  // point indices: the drum, the pulleys, the end
    int mode;
    double ea, damping, length, value;  // value: payout rate or tension, by mode
};

// Loads and their derivatives at one state.
struct Loads {
    std::vector<Vec3> force;      // per node
    std::vector<Mat3> mass;       // per node, with added mass
    std::vector<Mat3> stiffness;  // per node: seabed (segments apart)
    std::vector<Mat3> damping;    // per node: drag, seabed
    // per node: the loads in `force` with no potential (drag, damping, friction, the waves' pressure), which
    // the merits of statics and of the implicit step take as work along a correction
    std::vector<Vec3> nonpotential;
    std::vector<Mat3> segment_stiffness, segment_damping;
    std::vector<Mat3> segment_slack_stiffness;  // EA / l0 t t^T of a slack segment (its taut branch)
    std::vector<double> tension;  // per segment, elastic + internal damping
    std::vector<Vec3> end_force;  // per line end (2 l: end A, 2 l + 1: end B): the line's load on its point
    std::vector<Mat3> end_mass;   // the line's mass lumped at that end
    // per winch: tension, unstretched and geometric length, dL/dx of each path point, dT/dL and
    // dT/d(dL/dt), and T (I - e e^T) / l of each part (the geometric stiffness)
    std::vector<double> winch_tension, winch_unstretched, winch_length, winch_axial_stiffness, winch_axial_damping;
    std::vector<std::vector<Vec3>> winch_gradient;
    std::vector<std::vector<Mat3>> winch_geometric;
    void resize(std::size_t nodes, std::size_t segments);
    void resize_ends(std::size_t lines);
    void resize_winches(const std::vector<Winch>& winches);
};

class System {
public:
    System(const lm_environment& env, const lm_point* points, int point_count, const lm_line* lines,
           int line_count);

    int node_count() const { return static_cast<int>(x_.size()); }
    int unknown_count() const { return static_cast<int>(unknown_nodes_.size()); }
    int coupled_count() const { return static_cast<int>(coupled_.size()); }
    int line_count() const { return static_cast<int>(lines_.size()); }
    int point_count() const { return static_cast<int>(points_.size()); }

    void set_scheme(int scheme, double parameter, double tolerance);
    void set_splitting(int pieces, int max_pieces);
    void set_waves(int count, const double* omega, const double* amplitude, const double* phase, double direction);
    int add_winch(const int* path, int count, int mode, double ea, double damping, double length, double value);
    void winch_state(int winch, double* tension, double* unstretched, double* length) const;
    void set_coupled(const double* positions, const double* velocities);
    // Returns the largest residual force; throws on failure.
    double statics(double tolerance, int max_iterations);
    void step(double h, bool commit);
    void commit();
    void coupled_forces(double* out) const;
    void coupled_stiffness(bool dynamic, double h, double* out);
    void line_nodes(int line, double* out) const;
    void line_tensions(int line, double* out) const;
    void line_end_forces(int line, double* end_a, double* end_b) const;
    void point_state(int point, double* position, double* velocity) const;
    int iterations() const { return iterations_; }
    void energy(double& kinetic, double& potential) const;
    // The committed state as doubles (state.cpp), and back; between steps only.
    void save(std::vector<double>& out) const;
    void restore(const double* state, std::size_t size);

    std::string error;

private:
    void evaluate(const std::vector<Vec3>& x, const std::vector<Vec3>& v, Loads& out) const;
    // Potential energy at x (loads: evaluated at x, for the winches), and the sum of its terms' magnitudes
    // (what its rounding error scales with)
    double potential(const std::vector<Vec3>& x, const Loads& loads, double& magnitude) const;
    void build_pattern();
    // J = mass_weight M + damping_weight C + stiffness_weight K over the unknowns, factorized
    // taut: slack segments count with their taut stiffness, which a time step's Newton iterations need
    // (a chain at rest on the seabed sits at the slack-taut kink)
    void factorize(const Loads& loads, double mass_weight, double damping_weight, double stiffness_weight,
                   bool taut = false);
    Mat3 winch_block(const Loads& loads, std::size_t winch, std::size_t a, std::size_t b, double damping_weight,
                     double stiffness_weight) const;
    void implicit_step(double h, bool warm);
    // One generalized-alpha step of `h` from (x0, v0, a0) with M a0 = inertia0 and F0 = force0, the
    // coupled points at `fraction` of the host step `whole` at its end; false if Newton does not converge.
    bool implicit_piece(double h, double fraction, double whole, const std::vector<Vec3>& x0,
                        const std::vector<Vec3>& v0, const std::vector<Vec3>& a0, const std::vector<Vec3>& inertia0,
                        const std::vector<Vec3>& force0, bool warm);
    void explicit_step(double h);
    void accelerations(const std::vector<Vec3>& x, const std::vector<Vec3>& v, std::vector<Vec3>& a, Loads& work);
    void place_coupled(double fraction, double h, std::vector<Vec3>& x, std::vector<Vec3>& v) const;
    void place_committed();
    void initial_shape();
    double seabed_height(const Vec3& p) const;
    void add_seabed(const Vec3& x, const Vec3& v, const Vec3& q, double area, double soft, Vec3& force,
                    Vec3& nonpotential, Mat3& stiffness, Mat3& damping) const;

    // waves: per component omega, wave number, amplitude, phase; the flow at each node, and when
    struct Wave {
        double omega, k, amplitude, phase;
    };
    std::vector<Wave> waves_;
    Vec3 wave_direction_ = Vec3::UnitX();
    mutable std::vector<Vec3> flow_velocity_, flow_acceleration_;
    mutable double flow_time_ = -1e300;
    bool in_statics_ = false;
    void update_flow(const std::vector<Vec3>& x) const;

    lm_environment env_;
    Vec3 normal_;  // of the seabed plane, upwards
    std::vector<lm_point> points_;
    std::vector<Line> lines_;
    std::vector<std::pair<int, int>> segments_;  // node pairs
    std::vector<int> segment_line_;
    std::vector<int> unknown_;                   // per node: unknown index, or -1
    std::vector<int> unknown_nodes_;             // per unknown: node
    std::vector<int> coupled_;                   // coupled point (node) indices in order
    std::vector<Winch> winches_;
    double time_ = 0, evaluation_time_ = 0;      // committed time; the time `evaluate` works at
    double step_ = 0;                            // of the waiting trial

    // committed state and the step's result
    std::vector<Vec3> x_, v_, a_;
    std::vector<Vec3> xt_, vt_, at_;
    std::vector<Vec3> scratch_x_, scratch_v_, scratch_a_;  // the explicit scheme's midpoint; statics' trial
    std::vector<Vec3> coupled_x0_, coupled_v0_, coupled_x1_, coupled_v1_;
    std::vector<Vec3> inertia_n_, force_n_;  // M a and F at the committed state (generalized-alpha)
    std::vector<Vec3> piece_x_, piece_v_, piece_a_, piece_inertia_, piece_force_;  // a split step's start
    double last_correction_ = 0;             // of the last Newton iteration, for messages
    int pieces_ = 1;                         // the current step's split (kept over the host's trials)
    int min_pieces_ = 1, max_pieces_ = 1;    // each step's first split and its largest (1, 1: whole steps)
    Loads loads_, trial_loads_;
    bool started_ = false;  // the committed accelerations and loads are known
    bool fresh_ = true;     // the first set_coupled also places the committed state
    bool trial_ = false;  // a step's result waits in xt_, vt_, at_, trial_loads_

    int scheme_ = LM_IMPLICIT;
    double rho_inf_ = 0.8, max_substep_ = 1e-3, tolerance_ = 1e-6;
    double am_ = 0, af_ = 0, gamma_ = 0, beta_ = 0;
    int iterations_ = 0;

    EnvelopeLdlt envelope_;  // the iteration matrix J, then its factors
    double upper_sink_ = 0;  // where J's upper triangle is assembled to, unread
    std::vector<std::array<double*, 9>> diagonal_entries_;  // per unknown
    std::vector<std::array<double*, 9>> segment_entries_;  // per segment joining two unknowns
    std::vector<std::vector<std::array<double*, 9>>> winch_entries_;     // per winch, per pair of path points
    Eigen::VectorXd rhs_, delta_;
};

}  // namespace lumped
