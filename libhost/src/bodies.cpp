// Free rigid bodies and their generalized-alpha step (see libhost.h).
#include "bodies.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace host {

namespace {

Mat3 skew(const Vec3& v) {
    Mat3 s;
    s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return s;
}

}  // namespace

Kinematics kinematics(const Vec6& q, const Vec6& qd) {
    const double cr = std::cos(q[3]), sr = std::sin(q[3]), cp = std::cos(q[4]), sp = std::sin(q[4]);
    const double cy = std::cos(q[5]), sy = std::sin(q[5]);
    Kinematics k;
    k.rotation << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, sy * cp, sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr, -sp, cp * sr, cp * cr;
    // columns: the roll axis (R's first column), the pitch axis after yaw, the yaw axis
    k.rates << cy * cp, -sy, 0, sy * cp, cy, 0, -sp, 0, 1;
    // d(e_roll)/dt = (yaw' e_z + pitch' e_pitch) x e_roll, d(e_pitch)/dt = yaw' e_z x e_pitch
    const double wy = qd[5], wp = qd[4];
    k.rates_dot << -wy * sy * cp - wp * cy * sp, -wy * cy, 0, wy * cy * cp - wp * sy * sp, -wy * sy, 0, -wp * cp, 0, 0;
    return k;
}

void Body::equations(const Vec6& qd, const Kinematics& k, const Vec6& force, Mat6& mt, Vec6& f) const {
    Mat6 rotation = Mat6::Zero();
    rotation.topLeftCorner<3, 3>() = k.rotation;
    rotation.bottomRightCorner<3, 3>() = k.rotation;
    const Mat6 big = rotation * spatial * rotation.transpose() + added;
    const Vec3 rates = qd.tail<3>();
    const Vec3 w = k.rates * rates;
    const Vec3 c = k.rotation * first_moment;
    const Vec3 iw = k.rotation * (inertia * (k.rotation.transpose() * w));
    Vec6 gyro;
    gyro << w.cross(w.cross(c)), w.cross(iw);
    mt.leftCols<3>() = big.leftCols<3>();
    mt.rightCols<3>() = big.rightCols<3>() * k.rates;
    f = force - gyro - big.rightCols<3>() * (k.rates_dot * rates);
}

Bodies::Bodies(int count, const double* origin, const double* mass, const double* cm, const double* inertia,
               const double* added)
    : n_(6 * count) {
    if (count < 1) throw std::invalid_argument("at least one body expected");
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> all(added, n_, n_);
    if (!all.allFinite()) throw std::invalid_argument("non-finite added mass");
    coupling_ = all;
    for (int b = 0; b < count; ++b) {
        const std::string what = "body " + std::to_string(b + 1) + ": ";
        if (!(mass[b] > 0)) throw std::invalid_argument(what + "the mass must be > 0");
        Body body;
        body.origin = Vec3(origin + 3 * b);
        const Vec3 c(cm + 3 * b);
        body.inertia = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(inertia + 9 * b);
        body.added = all.block<6, 6>(6 * b, 6 * b);
        coupling_.block<6, 6>(6 * b, 6 * b).setZero();
        if (!body.origin.allFinite() || !c.allFinite() || !body.inertia.allFinite())
            throw std::invalid_argument(what + "non-finite mass properties");
        body.first_moment = mass[b] * c;
        body.mass = mass[b], body.cm = c;
        body.spatial.setZero();
        body.spatial.topLeftCorner<3, 3>() = mass[b] * Mat3::Identity();
        body.spatial.topRightCorner<3, 3>() = -mass[b] * skew(c);
        body.spatial.bottomLeftCorner<3, 3>() = mass[b] * skew(c);
        body.spatial.bottomRightCorner<3, 3>() = body.inertia;
        bodies_.push_back(body);
    }
    coupled_ = !coupling_.isZero(0.0);
    kin_.resize(count);
    for (Eigen::MatrixXd* m : {&mt_, &mt0_, &jacobian_}) m->setZero(n_, n_);
    for (Eigen::VectorXd* v : {&f_, &f0_, &q0_, &qd0_, &a0_, &a_, &q_trial_, &qd_trial_, &q_known_, &qd_known_,
                               &history_, &delta_, &work_, &r_, &r0_})
        v->setZero(n_);
    lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(n_);
    set_scheme(0.8, 1e-4, 20);
}

void Bodies::bind(double* q, double* qd, double* qdd, double* position, double* rotation, double* velocity,
                  double* angular_velocity, double* angular_acceleration, double* forces) {
    if (!q || !qd || !qdd || !position || !rotation || !velocity || !angular_velocity || !angular_acceleration ||
        !forces)
        throw std::invalid_argument("lh_bind: null array");
    q_ = q, qd_ = qd, qdd_ = qdd, position_ = position, rotation_ = rotation, velocity_ = velocity;
    angular_velocity_ = angular_velocity, angular_acceleration_ = angular_acceleration, forces_ = forces;
}

void Bodies::set_scheme(double rho_inf, double tolerance, int max_iterations) {
    if (!(rho_inf >= 0 && rho_inf <= 1)) throw std::invalid_argument("the spectral radius must be in [0, 1]");
    if (!(tolerance > 0) || max_iterations < 1) throw std::invalid_argument("tolerance > 0, iterations >= 1");
    am_ = (2 * rho_inf - 1) / (rho_inf + 1);
    af_ = rho_inf / (rho_inf + 1);
    gamma_ = 0.5 - am_ + af_;
    beta_ = 0.25 * (1 - am_ + af_) * (1 - am_ + af_);
    tolerance_ = tolerance, max_iterations_ = max_iterations;
}

void Bodies::place(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    if (!q_) throw std::invalid_argument("arrays not bound (lh_bind)");
    // the bound q and qd show the trial state too (a step keeps its start state apart)
    if (q.data() != q_) Eigen::Map<Eigen::VectorXd>(q_, n_) = q;
    if (qd.data() != qd_) Eigen::Map<Eigen::VectorXd>(qd_, n_) = qd;
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
        const Vec6 qb = q.segment<6>(6 * b), qdb = qd.segment<6>(6 * b);
        kin_[b] = kinematics(qb, qdb);
        Eigen::Map<Vec3>(position_ + 3 * b) = bodies_[b].origin + qb.head<3>();
        Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotation_ + 9 * b) = kin_[b].rotation;
        Eigen::Map<Vec3>(velocity_ + 3 * b) = qdb.head<3>();
        Eigen::Map<Vec3>(angular_velocity_ + 3 * b) = kin_[b].rates * qdb.tail<3>();
    }
}

void Bodies::place_bound() {
    if (!q_) throw std::invalid_argument("arrays not bound (lh_bind)");
    q0_ = Eigen::Map<Eigen::VectorXd>(q_, n_);
    qd0_ = Eigen::Map<Eigen::VectorXd>(qd_, n_);
    place(q0_, qd0_);
}

void Bodies::set_gravity(double g) {
    if (!std::isfinite(g)) throw std::invalid_argument("lh_set_gravity: non-finite g");
    gravity_ = g;
}

void Bodies::add_kernel(lh_kernel_fn kernel, lh_kernel_error_fn error, void* user) {
    if (!kernel) throw std::invalid_argument("lh_add_kernel: null kernel");
    kernels_.push_back({kernel, error, user});
}

void Bodies::add_loads(double t0, double t) {
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
        double* f = forces_ + 6 * b;
        if (applied_)
            for (int i = 0; i < 6; ++i) f[i] += applied_[6 * b + i];
        if (gravity_ != 0) {  // the weight at the centre of mass
            const double weight = bodies_[b].mass * gravity_;
            const Vec3 arm = kin_[b].rotation * bodies_[b].cm;
            f[2] -= weight, f[3] -= weight * arm.y(), f[4] += weight * arm.x();
        }
    }
    for (const Kernel& k : kernels_)
        if (k.loads(k.user, t0, t, q_, position_, rotation_, velocity_, angular_velocity_, forces_) != 0)
            throw KernelFailure(k.error ? k.error(k.user) : "a native load kernel failed");
}

void Bodies::evaluate(double t0, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, lh_forces_fn fn,
                      void* user) {
    place(q, qd);
    if (fn) {
        if (fn(user, t) != 0) throw std::runtime_error("callback: the loads could not be evaluated");
    } else {
        std::fill(forces_, forces_ + n_, 0.0);
    }
    add_loads(t0, t);
    mt_.setZero();
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
        Mat6 mt;
        Vec6 f;
        bodies_[b].equations(qd.segment<6>(6 * b), kin_[b], Vec6(Eigen::Map<Vec6>(forces_ + 6 * b)), mt, f);
        mt_.block<6, 6>(6 * b, 6 * b) = mt;
        f_.segment<6>(6 * b) = f;
    }
    if (!coupled_) return;
    // body j's acceleration in body i's equations: a_j and its angular acceleration E_j qdd + dE_j/dt qd
    for (std::size_t i = 0; i < bodies_.size(); ++i)
        for (std::size_t j = 0; j < bodies_.size(); ++j) {
            if (i == j) continue;
            const Mat6 a = coupling_.block<6, 6>(6 * i, 6 * j);
            mt_.block<6, 3>(6 * i, 6 * j) = a.leftCols<3>();
            mt_.block<6, 3>(6 * i, 6 * j + 3) = a.rightCols<3>() * kin_[j].rates;
            f_.segment<6>(6 * i) -= a.rightCols<3>() * (kin_[j].rates_dot * qd.segment<3>(6 * j + 3));
        }
}

void Bodies::write_angular_acceleration(const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) {
    for (std::size_t b = 0; b < bodies_.size(); ++b)
        Eigen::Map<Vec3>(angular_acceleration_ + 3 * b) =
            kin_[b].rates * qdd.segment<3>(6 * b + 3) + kin_[b].rates_dot * qd.segment<3>(6 * b + 3);
}

void Bodies::read_reactions() {
    if (reactions_) r_ = Eigen::Map<const Eigen::VectorXd>(reactions_, n_);
    else r_.setZero();
    if (!r_.allFinite()) throw std::invalid_argument("non-finite reactions");
}

void Bodies::accelerations(double t0, double t, lh_forces_fn fn, void* user) {
    if (!q_) throw std::invalid_argument("arrays not bound (lh_bind)");
    q0_ = Eigen::Map<Eigen::VectorXd>(q_, n_);
    qd0_ = Eigen::Map<Eigen::VectorXd>(qd_, n_);
    read_reactions();
    evaluate(t0, t, q0_, qd0_, fn, user);
    lu_.compute(mt_);
    a0_ = lu_.solve(f_ + r_);
    Eigen::Map<Eigen::VectorXd>(qdd_, n_) = a0_;
    write_angular_acceleration(qd0_, a0_);
}

void Bodies::start(double t, lh_forces_fn fn, void* user) {
    accelerations(t, t, fn, user);
    mt0_ = mt_, f0_ = f_, r0_ = r_;
    started_ = true;
}

void Bodies::step(double t, double h, const double* stiffness, const double* damping, lh_forces_fn fn, void* user) {
    if (!started_) throw std::invalid_argument("lh_step before lh_start");
    if (!(h > 0) || !stiffness || !damping) throw std::invalid_argument("lh_step: h > 0 and the matrices expected");
    const double am = am_, af = af_, g = gamma_, b = beta_;
    q0_ = Eigen::Map<Eigen::VectorXd>(q_, n_);
    qd0_ = Eigen::Map<Eigen::VectorXd>(qd_, n_);
    a0_ = Eigen::Map<Eigen::VectorXd>(qdd_, n_);
    q_known_ = q0_ + h * qd0_ + (h * h * (0.5 - b)) * a0_;
    qd_known_ = qd0_ + (h * (1 - g)) * a0_;
    // The reactions balance the bodies' inertia: weighted as it is (alpha_m), not as the loads.
    read_reactions();
    history_ = am * (mt0_ * a0_ - r0_) - af * f0_;
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> k(stiffness, n_, n_);
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> c(damping, n_, n_);
    jacobian_ = (1 - am) * mt0_ + (1 - af) * (b * h * h * k + g * h * c);
    lu_.compute(jacobian_);
    a_ = a0_;
    if (load_change_) {
        // the root of the step's equations with the loads f0 + change, the mass matrix held
        const Eigen::Map<const Eigen::VectorXd> change(load_change_, n_);
        if (!change.allFinite()) throw std::invalid_argument("non-finite load change");
        work_ = mt0_ * a0_ - r0_ - f0_ - (1 - am) * (r_ - r0_) - (1 - af) * change;
        a_ -= lu_.solve(work_);
    }
    iterations_ = 0;
    for (;;) {
        ++iterations_;
        q_trial_ = q_known_ + (h * h * b) * a_;
        qd_trial_ = qd_known_ + (h * g) * a_;
        evaluate(t, t + h, q_trial_, qd_trial_, fn, user);
        work_ = (1 - am) * (mt_ * a_ - r_) - (1 - af) * f_ + history_;
        delta_ = lu_.solve(work_);
        if (delta_.squaredNorm() <= tolerance_ * tolerance_ * std::max(a_.squaredNorm(), 1e-6)) break;
        if (iterations_ == max_iterations_)
            throw std::runtime_error("generalized-alpha: no convergence in " + std::to_string(max_iterations_) +
                                     " Newton iterations at t = " + std::to_string(t + h) +
                                     " s; try a smaller dt_global");
        a_ -= delta_;
    }
    Eigen::Map<Eigen::VectorXd>(q_, n_) = q_trial_;  // the evaluated state, within tolerance, is the end
    Eigen::Map<Eigen::VectorXd>(qd_, n_) = qd_trial_;
    Eigen::Map<Eigen::VectorXd>(qdd_, n_) = a_;
    write_angular_acceleration(qd_trial_, a_);
    mt0_ = mt_, f0_ = f_, r0_ = r_;
}

void Bodies::save(double* state) const {
    if (!started_) throw std::invalid_argument("lh_save_state before lh_start");
    Eigen::Map<Eigen::MatrixXd>(state, n_, n_) = mt0_;
    Eigen::Map<Eigen::VectorXd>(state + n_ * n_, n_) = f0_;
    Eigen::Map<Eigen::VectorXd>(state + n_ * n_ + n_, n_) = r0_;
    state[n_ * n_ + 2 * n_] = 1.0;
}

void Bodies::restore(const double* state) {
    if (state[n_ * n_ + 2 * n_] != 1.0)
        throw std::invalid_argument("lh_restore_state: not a saved state of a started system");
    mt0_ = Eigen::Map<const Eigen::MatrixXd>(state, n_, n_);
    f0_ = Eigen::Map<const Eigen::VectorXd>(state + n_ * n_, n_);
    r0_ = Eigen::Map<const Eigen::VectorXd>(state + n_ * n_ + n_, n_);
    started_ = true;
}

}  // namespace host
