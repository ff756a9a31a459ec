// The flexible tower: ElastoDyn's four tower bending modes (fore-aft 1 and 2, side-to-side 1 and 2)
// as assumed modes on the tower base, which moves with the prescribed kinematics; the rotor-nacelle
// assembly (RNA) is a rigid body on the tower top. Generalized mass from the distributed mass and the
// RNA (its mass and rotational inertia through the top slope), stiffness from EI phi'' phi'' less the
// geometric softening of the (apparent) weight above each station, damping as ElastoDyn's. The four
// coordinates are integrated with Newmark's average-acceleration rule (implicit, unconditionally
// stable), with the loads of the previous rotor evaluation and the base motion of the new time.
//
// Frames: everything here is in the tower-base frame (the kinematics' body frame) unless named
// global. Linear in the deflection: the top displacement is (x, y) = (fore-aft, side-to-side), the
// top rotation the small rotation vector of the top slope.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Dense>

#include "kinematics.hpp"
#include "model.hpp"
#include "state_io.hpp"

namespace lf {

using Vec4 = Eigen::Matrix<double, 4, 1>;
using Mat4 = Eigen::Matrix<double, 4, 4>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat46 = Eigen::Matrix<double, 4, 6>;

class Tower {
  public:
    explicit Tower(const TurbineModel &m);

    bool active() const { return active_; }

    // Loads on the tower, global frame: the force on the RNA and its moment about the deflected tower
    // top, and the drag per aerodynamic tower node (AeroDyn's table; may be empty).
    struct Forcing {
        Vec3 top_force = Vec3::Zero(), top_moment = Vec3::Zero();
        const std::vector<Vec3> *drag = nullptr;
    };

    // At rest (q = q' = 0), the accelerations from the forcing at the start.
    void start(const Kinematics &k, const Forcing &f);
    // Advance by h to the base motion k, whose acceleration [a; alpha] (tower-base frame) moves by
    // `weight` times any change of the host step's target acceleration: the modes' sensitivity to that
    // target is carried along (from zero at begin_step), for correct().
    void step(double h, const Kinematics &k, const Forcing &f, double weight = 1.0);
    void begin_step() { sq_.setZero(), sqd_.setZero(), sqdd_.setZero(); }
    // The same step in parts, for a solve coupled with the blades (structure.hpp): Newmark's system
    // a q = b of the sub-step (unmasked; h = 0: the start, a = M, b the forcing), the history
    // c0 q + c1 q' + q'' that the coupling terms carry, and the solved coordinates accepted.
    void newmark_system(double h, const Kinematics &k, const Forcing &f, Mat4 &a, Vec4 &b) const;
    Vec4 history(double h) const { return (4.0 / (h * h)) * q_ + (4.0 / h) * qd_ + qdd_; }
    void accept(double h, const Kinematics &k, const Vec4 &q, double weight);
    void accept_start(const Vec4 &qdd) { q_.setZero(), qd_.setZero(), qdd_ = qdd; }
    const std::array<bool, 4> &dof() const { return dof_; }
    // Per mode, the top's translation and the small rotation the rotor turns with, for a unit
    // coordinate, global frame. A rotor free on its shaft does not follow the top's turn about the
    // shaft (its spin inertia is not in the modes either, hold_rotor).
    void rotor_modes(const Kinematics &k, std::array<Vec3, 4> &translation, std::array<Vec3, 4> &rotation) const {
        for (int i = 0; i < 4; ++i) {
            const Vec3 w = rotor_held_ ? w_[i] : Vec3(w_[i] - shaft_ * shaft_.dot(w_[i]));
            translation[i] = k.orientation * t_[i], rotation[i] = k.orientation * w;
        }
    }
    // The host's solution differs from the step's target by `delta` in base acceleration (tower-base
    // frame): move the modes to where that target would have taken them, to first order.
    void correct(const Vec6 &delta);
    // How the inertial reaction at the end of a host step of `count` sub-steps from rest (force; moment
    // about the base; tower-base frame) changes with its target base acceleration. A host that puts
    // minus this into its mass matrix couples the tower implicitly.
    Mat6 load_sensitivity(double span, int count) const;
    // The inertial reaction of the elastic motion alone (global frame, about the base), which
    // add_elastic_loads includes unless tower_inertial_loads is 0.
    Vec6 inertial_reaction(const Kinematics &k) const;

    // Deflection of the tower axis at a height above the base, and its rate (tower-base frame).
    Vec3 displacement(double height) const;
    Vec3 velocity(double height) const;
    Vec3 top_displacement() const { return top_(q_); }
    Vec3 top_velocity() const { return top_(qd_); }
    Vec3 top_acceleration() const { return top_(qdd_); }
    Vec3 top_rotation() const { return slope_(q_); }  // small rotation vector of the top
    Vec3 top_angular_velocity() const { return slope_(qd_); }
    Vec3 top_angular_acceleration() const { return slope_(qdd_); }
    double length() const { return length_; }

    // What the elastic tower adds, beyond the rigid turbine mass the host carries, to the loads on the
    // base (global frame, about the tower base): the inertial reaction of the elastic accelerations and
    // the moment of the apparent weight (gravity less the base acceleration) of the deflected masses.
    void add_elastic_loads(const Kinematics &k, double *loads) const;

    // A rotor turning at a prescribed speed (no controller) turns with the nacelle: its spin inertia
    // joins the RNA's rigid inertia in the modes. Free on its bearing (a controller), it does not.
    void hold_rotor(bool held);

    // Tower-base loads (TwrBs*t): the external loads (global frame, about the base) plus gravity and
    // inertia of the tower and RNA, rigid and elastic, in the tower-base frame.
    void base_loads(const Kinematics &k, const double *external, double *out) const;
    // Yaw-bearing loads (YawBr*p, as ElastoDyn's): the loads of the nacelle and rotor on the tower top,
    // from the external loads on them (force and moment about the base, global) plus their gravity and
    // inertia as rigid bodies riding on the (deflected) top; force, then moment about the top, in the
    // top's frame (the tower-base frame turned with the top's slope).
    void top_loads(const Kinematics &k, const Vec3 &force, const Vec3 &moment, double *out) const;

    const Vec4 &q() const { return q_; }
    const Vec4 &qdd() const { return qdd_; }
    // The modal coordinates, their rates and accelerations: all the tower carries between steps.
    void save(StateWriter &w) const { w.put_matrix(q_), w.put_matrix(qd_), w.put_matrix(qdd_); }
    void restore(StateReader &r) { r.get_matrix(q_), r.get_matrix(qd_), r.get_matrix(qdd_); }
    // Modal matrices at rest under plain gravity (for tests and the documentation).
    const Mat4 &mass() const { return mass_; }
    const Mat4 &elastic_stiffness() const { return k_elastic_; }

  private:
    struct Body {  // a rigid part of the RNA, relative to the tower top
        double mass;
        Vec3 cm;
        Mat3 inertia;  // about its centre of mass
    };
    Vec3 top_(const Vec4 &v) const;
    Vec3 slope_(const Vec4 &v) const;
    Vec4 forcing_(const Kinematics &k, const Forcing &f) const;
    Mat4 stiffness_(const Kinematics &k) const;  // elastic plus geometric, for the apparent gravity
    Mat4 newmark_matrix_(const Kinematics &k, double h) const;  // K + 2/h C + 4/h^2 M
    void mask_(Mat4 &a, Vec4 &b) const;  // inactive coordinates held at zero
    void update_momenta_();                // bt_ from p_ and h_
    // One Newmark sub-step of the sensitivities with the step's factorised matrix.
    template <class Solver>
    void propagate_(const Solver &lu, double h, double weight, Mat46 &sq, Mat46 &sqd, Mat46 &sqdd) const;
    Vec3 at_height_(double height, const Vec4 &coordinates) const;  // the modes' sum at a station

    bool active_ = false, inertial_loads_ = true, rotor_held_ = false;
    std::array<bool, 4> dof_{};
    double length_ = 0.0;
    Vec3 gravity_ = Vec3::Zero();  // global
    std::array<std::array<double, 5>, 4> modes_{};
    std::array<int, 4> axis_{0, 0, 1, 1};  // deflection axis of each mode (x fore-aft, y side-to-side)
    std::array<Vec3, 4> t_, w_;            // top translation and rotation per unit coordinate
    std::array<Vec3, 4> p_, h_;            // mass-weighted displacement (momentum) and its moment about the base
    std::array<Mat3, 4> d_;                // sum of m x (delta r)^T, for the centrifugal forcing
    Mat4 mass_ = Mat4::Zero(), k_elastic_ = Mat4::Zero(), k_geometric_ = Mat4::Zero(), damping_ = Mat4::Zero();
    std::vector<Body> above_bearing_;       // the RNA's parts on the yaw bearing: nacelle, hub, blades
    Vec3 rna_first_moment_ = Vec3::Zero();  // about the tower top
    Mat3 inertia_cm_sum_ = Mat3::Zero();    // sum of the RNA parts' own inertias
    // The rigid turbine (tower and RNA) about the base: mass, first moment, inertia.
    double total_mass_ = 0.0;
    Vec3 first_moment_ = Vec3::Zero();
    Mat3 inertia_base_ = Mat3::Zero();
    double spin_inertia_ = 0.0;                      // J, the rotor's about the shaft
    Vec3 shaft_ = Vec3::UnitX();                     // xs, tower-base frame
    Mat46 bt_ = Mat46::Zero();                       // B^T: rows [p_i; h_i], the forcing's gain on -[a; alpha]
    Mat46 sq_ = Mat46::Zero(), sqd_ = Mat46::Zero(), sqdd_ = Mat46::Zero();  // d(q, q', q'')/d target
    std::vector<std::array<double, 4>> drag_shape_;  // mode shapes at the aerodynamic tower nodes
    Vec4 q_ = Vec4::Zero(), qd_ = Vec4::Zero(), qdd_ = Vec4::Zero();
};

}  // namespace lf
