#include "structure.hpp"

namespace lf {
namespace {

constexpr int kTower = 4, kModes = Blades::kModes, kSpin = kTower + Blades::kMaxBlades * kModes, kSize = kSpin + 1;
using MatS = Eigen::Matrix<double, kSize, kSize>;
using VecS = Eigen::Matrix<double, kSize, 1>;
using Coupling = Eigen::Matrix<double, kModes, kTower>;

const std::array<Vec3, 4> kNone{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};

// The undeflected tower top, global: the pivot of the blades' coupling with the tower modes.
Vec3 tower_top(const Tower &tower, const Kinematics &k) {
    return k.position + k.orientation * Vec3(0.0, 0.0, tower.length());
}

// The coupled system A x = b, x = (tower; blade 1; blade 2; blade 3; spin acceleration); h = 0: the
// start's system in the accelerations (c0 = 1, no history). With G_k blade k's mass coupling with the
// tower modes, g_k with the spin, H the Newmark histories (q'' = c0 q - H) and J the rotor's inertia:
//   tower:  A_t q_t + c0 sum G_k^T q_k         = b_t + sum G_k^T H_k
//   blade:  A_k q_k + c0 G_k q_t + g_k alpha   = b_k + G_k H_t
//   spin:   J alpha + c0 sum g_k^T q_k         = torque + sum g_k^T H_k
void assemble(const Tower &tower, const Blades &blades, double h, const Kinematics &k, const Vec3 &top,
              const Tower::Forcing &f, const FreeSpin &spin, MatS &a, VecS &b) {
    a.setZero(), b.setZero();
    const bool flex = tower.active();
    const double c0 = h > 0.0 ? 4.0 / (h * h) : 1.0;
    Vec4 ht = Vec4::Zero();
    std::array<Vec3, 4> translation = kNone, rotation = kNone;
    if (flex) {
        Mat4 at;
        Vec4 bt;
        tower.newmark_system(h, k, f, at, bt);
        a.topLeftCorner<kTower, kTower>() = at;
        b.head<kTower>() = bt;
        tower.rotor_modes(k, translation, rotation);
        if (h > 0.0) ht = tower.history(h);
    }
    std::array<Vec3, 4> turn = kNone;
    turn[0] = spin.axis;
    if (spin.drivetrain) {
        a(kSpin, kSpin) = spin.drivetrain->inertia();
        b[kSpin] = spin.torque;
    }
    for (int j = 0; j < blades.count(); ++j) {
        const int o = kTower + kModes * j;
        Mat3 ab;
        Vec3 bb;
        blades.newmark_system(j, h, ab, bb);
        const Vec3 hb = h > 0.0 ? blades.history(j, h) : Vec3::Zero();
        a.block<3, 3>(o, o) = ab;
        b.segment<3>(o) = bb;
        if (flex) {
            const Coupling g = blades.coupling(j, translation, rotation, top);
            a.block<3, kTower>(o, 0) = c0 * g;
            a.block<kTower, 3>(0, o) = c0 * g.transpose();
            b.segment<3>(o) += g * ht;
            b.head<kTower>() += g.transpose() * hb;
        }
        if (spin.drivetrain) {
            const Vec3 g = blades.coupling(j, kNone, turn, blades.frame(j).apex).col(0);
            a.block<3, 1>(o, kSpin) = g;
            a.block<1, 3>(kSpin, o) = c0 * g.transpose();
            b[kSpin] += g.dot(hb);
        }
    }
    // Coordinates that are off (and missing blades, a rigid tower, a rotor not free) are held at zero.
    auto hold = [&](int i) {
        a.row(i).setZero(), a.col(i).setZero();
        a(i, i) = 1.0, b[i] = 0.0;
    };
    for (int i = 0; i < kTower; ++i)
        if (!flex || !tower.dof()[i]) hold(i);
    for (int j = 0; j < Blades::kMaxBlades; ++j)
        for (int i = 0; i < kModes; ++i)
            if (j >= blades.count() || !blades.dof()[i]) hold(kTower + kModes * j + i);
    if (!spin.drivetrain) hold(kSpin);
}

// What the blades' frames leave out, for their outputs: the tower top's elastic acceleration at the
// apex and its angular acceleration, with the rotor's spin acceleration.
void pass_base_acceleration(const Tower &tower, Blades &blades, const Kinematics &k, const Vec3 &top,
                            const FreeSpin &spin, double spin_acceleration) {
    Vec3 acceleration = Vec3::Zero(), alpha = spin_acceleration * spin.axis;
    if (tower.active()) {
        std::array<Vec3, 4> translation, rotation;
        tower.rotor_modes(k, translation, rotation);
        const Vec3 arm = blades.frame(0).apex - top;
        for (int m = 0; m < 4; ++m) {
            acceleration += tower.qdd()[m] * (translation[m] + rotation[m].cross(arm));
            alpha += tower.qdd()[m] * rotation[m];
        }
    }
    blades.set_base_acceleration(acceleration, alpha);
}

}  // namespace

void start_structure(Tower &tower, Blades &blades, const Kinematics &k, const Tower::Forcing &f,
                     const FreeSpin &spin) {
    MatS a;
    VecS b;
    const Vec3 top = tower_top(tower, k);
    assemble(tower, blades, 0.0, k, top, f, spin, a, b);
    const VecS x = a.partialPivLu().solve(b);
    if (tower.active()) tower.accept_start(x.head<kTower>());
    for (int j = 0; j < blades.count(); ++j) blades.accept_start(j, x.segment<3>(kTower + kModes * j));
    pass_base_acceleration(tower, blades, k, top, spin, x[kSpin]);
}

void step_structure(Tower &tower, Blades &blades, double h, const Kinematics &k, const Tower::Forcing &f,
                    double weight, const FreeSpin &spin) {
    MatS a;
    VecS b;
    const Vec3 top = tower_top(tower, k);
    assemble(tower, blades, h, k, top, f, spin, a, b);
    const VecS x = a.partialPivLu().solve(b);
    if (tower.active()) tower.accept(h, k, x.head<kTower>(), weight);
    for (int j = 0; j < blades.count(); ++j) blades.accept(j, h, x.segment<3>(kTower + kModes * j));
    if (spin.drivetrain) {
        Vec3 nacelle = k.angular_velocity;
        if (tower.active()) nacelle += k.orientation * tower.top_angular_velocity();
        spin.drivetrain->accept(h, x[kSpin], spin.axis.dot(nacelle));
    }
    pass_base_acceleration(tower, blades, k, top, spin, x[kSpin]);
}

}  // namespace lf
