// The flexible blades: ElastoDyn's three blade modes (flapwise 1 and 2, edgewise 1) per blade, as
// assumed modes on a blade frame that moves with the hub: rotating, pitched, coned, on the (moving,
// possibly deflected) tower top. The mode shapes follow the principal axes of bending, turned by the
// structural twist: the deflection of each mode in the pitched blade frame is the double integral of
// its curvature about the local principal axes ("twisted shape functions"). Generalized mass from the
// distributed mass and the twisted shapes, elastic stiffness from EI phi'' phi'' in each principal
// plane (FlStTunr applied), damping as ElastoDyn's (a % of critical per mode, proportional to the
// stiffness). The motion of the blade frame adds, to first order in the deflection, the stiffening of
// the axial tension from the centrifugal and apparent-gravity loads, the spin softening of the
// deflection across the spin axis, the gyroscopic coupling of the spin about the blade axis, and the
// forcing of the apparent gravity, the angular acceleration and the centrifugal load of a coned blade.
// The aerodynamic forces of the rotor's nodes are the generalized forces; their component along the
// blade (the normal force of a bent blade has one) stiffens or softens it as an axial load. The
// blades' coordinates are integrated with Newmark's average-acceleration rule (implicit,
// unconditionally stable), with the frame and the aerodynamic forces of the last rotor evaluation, in
// one system with the tower and the rotor's spin (structure.hpp).
//
// Frames: a blade frame has x along the flapwise principal direction at zero structural twist (the
// coned out-of-plane direction turned by the pitch), y the edgewise one (towards the trailing edge),
// z along the pitch axis; its origin is the rotor apex. Vectors are global unless named otherwise.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Dense>

#include "kinematics.hpp"
#include "model.hpp"
#include "state_io.hpp"

namespace lf {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

class Blades {
  public:
    static constexpr int kMaxBlades = 3, kModes = 3;  // modes: flap 1, flap 2, edge 1

    explicit Blades(const TurbineModel &m);

    bool active() const { return active_; }

    // The motion of one blade's frame, written by the rotor at each evaluation.
    struct Frame {
        Vec3 apex = Vec3::Zero();
        Mat3 axes = Mat3::Identity();  // columns: the blade frame's x (flap), y (edge), z (pitch axis)
        Vec3 out_of_plane = Vec3::UnitX(), in_plane = Vec3::UnitY();  // OpenFAST's xc, yc (coned)
        Vec3 angular_velocity = Vec3::Zero(), angular_acceleration = Vec3::Zero();
        Vec3 acceleration = Vec3::Zero();  // of the apex
    };

    // The rotor's side, per evaluation: the frame (which clears the blade's aerodynamic sums), then
    // per aerodynamic node its deflection, deflection rate and slope, and its force and moment (the
    // pitching moment: in the root moment; the modes take the force).
    void set_frame(int blade, const Frame &f);
    Vec3 displacement(int blade, int node) const { return global_(blade, combine_(q_[blade], node_shape_[node])); }
    Vec3 velocity(int blade, int node) const { return global_(blade, combine_(qd_[blade], node_shape_[node])); }
    Vec3 slope(int blade, int node) const { return global_(blade, combine_(q_[blade], node_slope_[node])); }
    void add_node_load(int blade, int node, const Vec3 &position, const Vec3 &force, const Vec3 &moment);

    // At rest (q = q' = 0), the accelerations from the forcing of the evaluation at the start.
    void start();

    // A step, solved with the tower and the rotor's spin (structure.hpp), with the frames and forces of
    // the last evaluation. The frames hold the rigid motion of the hub only; the tower top's elastic
    // acceleration and the spin acceleration enter through coupling(). Newmark's system a q = b of one
    // blade (unmasked; h = 0: the start, a = M, b the forcing), its history c0 q + c1 q' + q'', and the
    // solved coordinates accepted.
    void newmark_system(int blade, double h, Mat3 &a, Vec3 &b) const;
    Vec3 history(int blade, double h) const { return (4.0 / (h * h)) * q_[blade] + (4.0 / h) * qd_[blade] + qdd_[blade]; }
    void accept(int blade, double h, const Vec3 &q);
    void accept_start(int blade, const Vec3 &qdd) { q_[blade].setZero(), qd_[blade].setZero(), qdd_[blade] = qdd; }
    const std::array<bool, kModes> &dof() const { return dof_; }
    int count() const { return blades_; }
    // The mass coupling with a rigid motion of the blade's frame: column m is the generalized mass of
    // the blade's modes against a translation translation[m] with a small rotation rotation[m] about
    // `pivot` (global), that is sum over the elements of m phi_i . (t + w x (x - pivot)).
    Eigen::Matrix<double, 3, 4> coupling(int blade, const std::array<Vec3, 4> &translation,
                                         const std::array<Vec3, 4> &rotation, const Vec3 &pivot) const;
    // The tower top's elastic acceleration at the apex and its angular acceleration (global), which the
    // frames leave out in a coupled solve: for the root moments and the apparent weight.
    void set_base_acceleration(const Vec3 &acceleration, const Vec3 &angular_acceleration) {
        base_acceleration_ = acceleration, base_angular_acceleration_ = angular_acceleration;
    }
    // What the blades' elastic deflection adds to the loads on the hub beyond the rigid rotor, to first
    // order in the deflection (force, and moment about `about`; global): the inertial reaction of the
    // deflection's motion in the inertial frame (its rate of change relative to the blade, Coriolis,
    // angular-acceleration and centripetal parts), and the apparent weight and the rigid motion's
    // inertial load on the deflected masses. `relative` takes the part of the relative accelerations
    // alone (what a coupled tower takes in the structure's solve).
    struct Loads {
        Vec3 force = Vec3::Zero(), moment = Vec3::Zero();
    };
    void elastic_loads(const Vec3 &about, Loads &total, Loads &relative) const;

    // Outputs of one blade: tip deflection (global), and the moment about the blade root of the
    // aerodynamic forces, gravity and inertia (rigid and elastic motion) of the blade outboard of it.
    Vec3 tip_displacement(int blade) const { return global_(blade, combine_(q_[blade], tip_shape_)); }
    Vec3 root_moment(int blade) const;
    const Frame &frame(int blade) const { return frames_[blade]; }

    // The evolving state for a checkpoint: the coordinates, and the frames and generalized aerodynamic
    // loads of the last rotor evaluation, which the next step integrates with.
    void save(StateWriter &w) const {
        for (int b = 0; b < kMaxBlades; ++b) {
            w.put_matrix(q_[b]), w.put_matrix(qd_[b]), w.put_matrix(qdd_[b]);
            w.put_matrix(aero_force_[b]), w.put_matrix(aero_root_moment_[b]), w.put_matrix(aero_stiffness_[b]);
            const Frame &f = frames_[b];
            for (const Vec3 *v : {&f.apex, &f.out_of_plane, &f.in_plane, &f.angular_velocity, &f.angular_acceleration,
                                  &f.acceleration})
                w.put_matrix(*v);
            w.put_matrix(f.axes);
        }
        w.put_matrix(base_acceleration_), w.put_matrix(base_angular_acceleration_);
    }
    void restore(StateReader &r) {
        for (int b = 0; b < kMaxBlades; ++b) {
            r.get_matrix(q_[b]), r.get_matrix(qd_[b]), r.get_matrix(qdd_[b]);
            r.get_matrix(aero_force_[b]), r.get_matrix(aero_root_moment_[b]), r.get_matrix(aero_stiffness_[b]);
            Frame &f = frames_[b];
            for (Vec3 *v : {&f.apex, &f.out_of_plane, &f.in_plane, &f.angular_velocity, &f.angular_acceleration,
                            &f.acceleration})
                r.get_matrix(*v);
            r.get_matrix(f.axes);
        }
        r.get_matrix(base_acceleration_), r.get_matrix(base_angular_acceleration_);
    }

  private:
    using Shapes = std::array<Vec2, kModes>;  // per mode, the deflection in the blade frame's x, y
    static Vec2 combine_(const Vec3 &coordinates, const Shapes &s) {
        return coordinates[0] * s[0] + coordinates[1] * s[1] + coordinates[2] * s[2];
    }
    Vec3 global_(int blade, const Vec2 &v) const {
        return v.x() * frames_[blade].axes.col(0) + v.y() * frames_[blade].axes.col(1);
    }
    void operators_(int blade, Mat3 &stiffness, Mat3 &damping, Vec3 &forcing) const;
    void mask_(Mat3 &a, Vec3 &b) const;  // inactive coordinates held at zero

    bool active_ = false;
    int blades_ = 3;
    std::array<bool, kModes> dof_{};
    double root_ = 0.0;  // hub radius: the root's distance from the apex along the pitch axis
    Vec3 gravity_ = Vec3::Zero();
    // Structural elements (ElastoDyn's BldNodes): distance from the apex, mass, twisted shapes.
    std::vector<double> element_radius_, element_mass_;
    std::vector<Shapes> element_shape_;
    std::vector<Shapes> node_shape_, node_slope_;  // at the rotor's aerodynamic nodes
    std::vector<Mat3> node_shortening_;            // A_ij at those nodes: int phi_i' . phi_j' dr from the root
    Shapes tip_shape_{};
    // Modal integrals: mass, the 2x2 mass tensors J_ij = sum m Phi_i Phi_j^T, first moments p_i and
    // d_i (sum m Phi_i, sum m r Phi_i), tension stiffness per unit centrifugal (G) and axial (H) load.
    Mat3 mass_ = Mat3::Zero(), k_elastic_ = Mat3::Zero(), damping_ = Mat3::Zero();
    Mat3 k_centrifugal_ = Mat3::Zero(), k_axial_ = Mat3::Zero(), skew_ = Mat3::Zero();
    std::array<std::array<Mat2, kModes>, kModes> tensor_{};
    Shapes first_{}, second_{};
    std::array<Frame, kMaxBlades> frames_{};
    std::array<Vec3, kMaxBlades> aero_force_{}, aero_root_moment_{};  // generalized; about the root
    std::array<Mat3, kMaxBlades> aero_stiffness_{};  // of the aerodynamic forces along the blade: sum F_z A
    std::array<Vec3, kMaxBlades> q_{}, qd_{}, qdd_{};
    Vec3 base_acceleration_ = Vec3::Zero(), base_angular_acceleration_ = Vec3::Zero();
};

}  // namespace lf
