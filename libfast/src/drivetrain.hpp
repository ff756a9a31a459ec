// Rotor-speed dynamics: rotor, hub and generator inertia between the
// aerodynamic and the generator torque; optionally a torsionally flexible
// shaft (ElastoDyn's DrTrDOF), integrated implicitly (trapezoidal rule) so the
// stiff shaft mode does not limit the step.
//
// The spinning parts follow only the torques: their speeds are integrated
// absolute (about the shaft, in the inertial frame). What a generator measures,
// and where the blades are on the nacelle, is relative to the nacelle, whose
// own turn about the shaft (the platform's roll, the tower top's side-to-side
// slope) each step passes in: rotor_speed(), generator_speed() and azimuth()
// are relative, spin_momentum() is absolute.
#pragma once

#include <Eigen/Dense>
#include <cmath>

#include "model.hpp"
#include "state_io.hpp"

namespace lf {

class Drivetrain {
  public:
    explicit Drivetrain(const TurbineModel &m)
        : ratio_(m.gearbox_ratio),
          gearbox_eff_(m.gearbox_efficiency),
          rotor_inertia_(m.num_blades * m.blade_inertia + m.hub_inertia),
          generator_inertia_(m.generator_inertia * m.gearbox_ratio * m.gearbox_ratio),
          stiffness_(m.drivetrain_stiffness),
          damping_(m.drivetrain_damping),
          flexible_(m.drivetrain_dof) {}

    // At the relative speed omega on a nacelle that does not turn.
    void reset(double azimuth, double omega) {
        azimuth_ = azimuth;
        rotor_speed_ = generator_speed_ = omega;
        twist_ = nacelle_rate_ = 0.0;
    }

    // Advance by h with the aerodynamic torque (low-speed shaft) and the
    // generator torque (high-speed shaft) held over the step; nacelle_rate is
    // the nacelle's angular velocity about the shaft at the step's end.
    void step(double h, double aero_torque, double generator_torque, double nacelle_rate) {
        const double lss_generator = ratio_ * generator_torque / gearbox_eff_;
        const double w0 = rotor_speed();
        if (!flexible_) {
            rotor_speed_ += h * (aero_torque - lss_generator) / inertia();
            generator_speed_ = rotor_speed_;
        } else {
            // x = (rotor speed, generator speed, twist): M x' = A x + b, trapezoidal rule.
            Eigen::Matrix3d a;
            a << -damping_, damping_, -stiffness_, damping_, -damping_, stiffness_, 1.0, -1.0, 0.0;
            const Eigen::Vector3d inv_m(1.0 / rotor_inertia_, 1.0 / generator_inertia_, 1.0);
            const Eigen::Matrix3d ma = inv_m.asDiagonal() * a;
            const Eigen::Vector3d b = inv_m.cwiseProduct(Eigen::Vector3d(aero_torque, -lss_generator, 0.0));
            const Eigen::Vector3d x(rotor_speed_, generator_speed_, twist_);
            const Eigen::Matrix3d lhs = Eigen::Matrix3d::Identity() - 0.5 * h * ma;
            const Eigen::Vector3d rhs = x + 0.5 * h * (ma * x) + h * b;
            const Eigen::Vector3d next = lhs.partialPivLu().solve(rhs);
            rotor_speed_ = next[0];
            generator_speed_ = next[1];
            twist_ = next[2];
        }
        advance_azimuth_(h, w0, nacelle_rate);
    }

    // The rigid drivetrain in a solve coupled with the blades (structure.hpp): its inertia about the
    // shaft (the blades as rigid), the net torque on it, and the step taken with the solved spin
    // acceleration: the same explicit update as step()'s, whose acceleration is the net torque / J.
    bool flexible() const { return flexible_; }
    double inertia() const { return rotor_inertia_ + generator_inertia_; }
    double net_torque(double aero_torque, double generator_torque) const {
        return aero_torque - ratio_ * generator_torque / gearbox_eff_;
    }
    void accept(double h, double acceleration, double nacelle_rate) {
        const double w0 = rotor_speed();
        rotor_speed_ += h * acceleration;
        generator_speed_ = rotor_speed_;
        advance_azimuth_(h, w0, nacelle_rate);
    }

    double azimuth() const { return azimuth_; }
    double rotor_speed() const { return rotor_speed_ - nacelle_rate_; }
    double generator_speed() const { return ratio_ * (generator_speed_ - nacelle_rate_); }  // high-speed shaft
    double shaft_torque() const { return stiffness_ * twist_; }
    // Angular momentum of the spinning parts about the shaft (the generator spins at ratio x its
    // low-speed-equivalent speed).
    double spin_momentum() const { return rotor_inertia_ * rotor_speed_ + generator_inertia_ * generator_speed_; }

    void save(StateWriter &w) const {
        w.put(azimuth_), w.put(rotor_speed_), w.put(generator_speed_), w.put(twist_), w.put(nacelle_rate_);
    }
    void restore(StateReader &r) {
        r.get(azimuth_), r.get(rotor_speed_), r.get(generator_speed_), r.get(twist_), r.get(nacelle_rate_);
    }

  private:
    void advance_azimuth_(double h, double relative_speed_before, double nacelle_rate) {
        nacelle_rate_ = nacelle_rate;
        azimuth_ = std::fmod(azimuth_ + 0.5 * h * (relative_speed_before + rotor_speed()), 2.0 * 3.14159265358979323846);
    }

    double ratio_, gearbox_eff_, rotor_inertia_, generator_inertia_, stiffness_, damping_;
    bool flexible_;
    double azimuth_ = 0.0, rotor_speed_ = 0.0, generator_speed_ = 0.0, twist_ = 0.0;  // speeds absolute
    double nacelle_rate_ = 0.0;  // the nacelle's angular velocity about the shaft at the last step's end
};

}  // namespace lf
