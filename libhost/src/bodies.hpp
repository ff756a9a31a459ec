// Free rigid bodies: kinematics of roll-pitch-yaw coordinates, Newton-Euler equations, generalized-alpha.
#pragma once

#include <Eigen/Dense>
#include <stdexcept>
#include <string>
#include <vector>

#include "libhost.h"

namespace host {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// A native load kernel's refusal: its own message, reported as LH_ERR_CALLBACK.
struct KernelFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Kinematics {
    Mat3 rotation, rates, rates_dot;  // R = Rz Ry Rx; w = E (roll', pitch', yaw'); dE/dt
};

Kinematics kinematics(const Vec6& q, const Vec6& qd);

struct Body {
    Vec3 origin;
    Mat6 spatial;       // rigid-body mass matrix about the reference point, body frame
    Vec3 first_moment;  // m c, body frame
    double mass;
    Vec3 cm;            // body frame
    Mat3 inertia;       // about the reference point, body frame
    Mat6 added;         // its own block of the added mass: global, constant
    // (Mt, f) with Mt qdd = f for the loads `force` about the reference point
    void equations(const Vec6& qd, const Kinematics& k, const Vec6& force, Mat6& mt, Vec6& f) const;
};

class Bodies {
public:
    Bodies(int count, const double* origin, const double* mass, const double* cm, const double* inertia,
           const double* added);
    void bind(double* q, double* qd, double* qdd, double* position, double* rotation, double* velocity,
              double* angular_velocity, double* angular_acceleration, double* forces);
    void bind_reactions(double* reactions) { reactions_ = reactions; }
    void bind_load_change(double* change) { load_change_ = change; }
    void bind_applied(double* applied) { applied_ = applied; }
    void set_gravity(double g);
    void add_kernel(lh_kernel_fn kernel, lh_kernel_error_fn error, void* user);
    void clear_kernels() { kernels_.clear(); }
    void set_scheme(double rho_inf, double tolerance, int max_iterations);
    void place(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
    void place_bound();
    void accelerations(double t0, double t, lh_forces_fn fn, void* user);
    void start(double t, lh_forces_fn fn, void* user);
    void step(double t, double h, const double* stiffness, const double* damping, lh_forces_fn fn, void* user);
    int iterations() const { return iterations_; }
    int state_size() const { return n_ * n_ + 2 * n_ + 1; }
    void save(double* state) const;
    void restore(const double* state);
    std::string error;

private:
    // the trial state (q, qd) into the bound arrays, the loads (callback, applied, weight, kernels), (Mt, f)
    void evaluate(double t0, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, lh_forces_fn fn,
                  void* user);
    void add_loads(double t0, double t);
    void write_angular_acceleration(const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd);
    void read_reactions();  // r_ from the bound array (zero when none is bound)

    std::vector<Body> bodies_;
    int n_;  // 6 per body
    double *q_ = nullptr, *qd_ = nullptr, *qdd_ = nullptr, *position_ = nullptr, *rotation_ = nullptr;
    double *velocity_ = nullptr, *angular_velocity_ = nullptr, *angular_acceleration_ = nullptr, *forces_ = nullptr;
    double* reactions_ = nullptr;
    double* load_change_ = nullptr;
    double* applied_ = nullptr;
    double gravity_ = 0;
    struct Kernel {
        lh_kernel_fn loads;
        lh_kernel_error_fn error;
        void* user;
    };
    std::vector<Kernel> kernels_;
    double am_ = 0, af_ = 0, gamma_ = 0, beta_ = 0, tolerance_ = 1e-4;
    int max_iterations_ = 20, iterations_ = 0;
    bool started_ = false;
    std::vector<Kinematics> kin_;
    Eigen::MatrixXd coupling_;  // the added mass between bodies: lh_create's matrix off its diagonal blocks
    bool coupled_ = false;      // any of it non-zero
    Eigen::MatrixXd mt_, mt0_, jacobian_;
    Eigen::VectorXd f_, f0_, q0_, qd0_, a0_, a_, q_trial_, qd_trial_, q_known_, qd_known_, history_, delta_, work_;
    Eigen::VectorXd r_, r0_;  // the held reactions of this step and the last
    Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

}  // namespace host
