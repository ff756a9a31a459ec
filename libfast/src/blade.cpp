#include "blade.hpp"

#include <algorithm>
#include <cmath>

namespace lf {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr int kGrid = 2000;  // intervals of the fine grid on which the curvatures are integrated

// phi''(x) (in x = r / L) of phi = sum c_k x^k, k = 2..6.
double curvature(const std::array<double, 5> &c, double x) {
    double out = 0.0, xk = 1.0;
    for (int i = 0; i < 5; ++i) {
        const int k = i + 2;
        out += k * (k - 1) * c[i] * xk;
        xk *= x;
    }
    return out;
}

// A station property at fraction x, linear between the stations.
template <class Get>
double station(const std::vector<TurbineModel::BladeStation> &st, double x, Get get) {
    size_t i = 1;
    while (i + 1 < st.size() && st[i].fraction < x) ++i;
    const auto &a = st[i - 1], &b = st[i];
    const double f = std::min(1.0, std::max(0.0, (x - a.fraction) / (b.fraction - a.fraction)));
    return get(a) + f * (get(b) - get(a));
}
}  // namespace

Blades::Blades(const TurbineModel &m)
    : active_(m.blade_flexible()),
      blades_(std::min(m.num_blades, kMaxBlades)),
      dof_(m.blade_dof),
      root_(m.hub_radius),
      gravity_(0.0, 0.0, -m.gravity) {
    node_shape_.assign(m.nodes.size(), Shapes{Vec2::Zero(), Vec2::Zero(), Vec2::Zero()});
    node_slope_ = node_shape_;
    node_shortening_.assign(m.nodes.size(), Mat3::Zero());
    tip_shape_.fill(Vec2::Zero());
    first_.fill(Vec2::Zero());
    second_.fill(Vec2::Zero());
    for (auto &row : tensor_) row.fill(Mat2::Zero());
    for (int k = 0; k < kMaxBlades; ++k) {
        q_[k] = qd_[k] = qdd_[k] = aero_force_[k] = aero_root_moment_[k] = Vec3::Zero();
        aero_stiffness_[k].setZero();
    }
    const auto &st = m.blade_stations;
    const double L = m.tip_radius - m.hub_radius;
    if (st.size() < 2 || !(L > 0.0)) return;

    // Twisted shapes: each mode's curvature about the local principal axes, turned by the structural
    // twist into the pitched blade frame, integrated twice from the clamped root (trapezoidal rule).
    // Flap modes bend along (cos t, -sin t), the edge mode along (sin t, cos t).
    const double dx = 1.0 / kGrid;
    std::vector<Shapes> shape(kGrid + 1), slope(kGrid + 1), bend(kGrid + 1);
    for (int g = 0; g <= kGrid; ++g) {
        const double x = g * dx;
        const double t = station(st, x, [](const auto &s) { return s.twist; });
        const Vec2 flap(std::cos(t), -std::sin(t)), edge(std::sin(t), std::cos(t));
        for (int i = 0; i < kModes; ++i) bend[g][i] = curvature(m.blade_modes[i], x) / (L * L) * (i < 2 ? flap : edge);
    }
    shape[0].fill(Vec2::Zero());
    slope[0].fill(Vec2::Zero());
    for (int g = 1; g <= kGrid; ++g)
        for (int i = 0; i < kModes; ++i) {
            slope[g][i] = slope[g - 1][i] + 0.5 * dx * L * (bend[g - 1][i] + bend[g][i]);
            shape[g][i] = shape[g - 1][i] + 0.5 * dx * L * (slope[g - 1][i] + slope[g][i]);
        }
    auto at = [&](const std::vector<Shapes> &table, double x) {
        x = std::min(1.0, std::max(0.0, x));
        const int g = std::min(kGrid - 1, static_cast<int>(x / dx));
        const double f = x / dx - g;
        Shapes out;
        for (int i = 0; i < kModes; ++i) out[i] = (1.0 - f) * table[g][i] + f * table[g + 1][i];
        return out;
    };
    // The foreshortening per pair of modes from the root to x, A_ij(x) = int_0^x phi_i' . phi_j' dr: a
    // node's axial force F does the work -F/2 q' A q as the bent blade pulls the node in.
    std::vector<Mat3> shortening(kGrid + 1, Mat3::Zero());
    for (int g = 1; g <= kGrid; ++g)
        for (int i = 0; i < kModes; ++i)
            for (int j = 0; j < kModes; ++j)
                shortening[g](i, j) = shortening[g - 1](i, j) + 0.5 * dx * L *
                                                                    (slope[g - 1][i].dot(slope[g - 1][j]) +
                                                                     slope[g][i].dot(slope[g][j]));
    for (size_t j = 0; j < m.nodes.size(); ++j) {
        const double x = std::min(1.0, std::max(0.0, m.nodes[j].span / L));
        node_shape_[j] = at(shape, x);
        node_slope_[j] = at(slope, x);
        const int g = std::min(kGrid - 1, static_cast<int>(x / dx));
        const double f = x / dx - g;
        node_shortening_[j] = (1.0 - f) * shortening[g] + f * shortening[g + 1];
    }
    tip_shape_ = shape[kGrid];

    // Elements as ElastoDyn's: BldNodes equal lengths, properties at their midpoints.
    const int ne = m.blade_elements;
    const double dr = L / ne;
    element_radius_.resize(ne);
    element_mass_.resize(ne);
    element_shape_.resize(ne);
    std::vector<Shapes> element_slope(ne);
    std::vector<double> ei_flap(ne), ei_edge(ne);
    for (int e = 0; e < ne; ++e) {
        const double x = (e + 0.5) / ne;
        element_radius_[e] = m.hub_radius + x * L;
        element_mass_[e] = station(st, x, [](const auto &s) { return s.mass_density; }) * dr;
        ei_flap[e] = station(st, x, [](const auto &s) { return s.flap_stiffness; });
        ei_edge[e] = station(st, x, [](const auto &s) { return s.edge_stiffness; });
        element_shape_[e] = at(shape, x);
        element_slope[e] = at(slope, x);
    }
    // Mass and its first moment about the apex outboard of each element's midpoint: the axial
    // tension per unit apparent gravity along the blade and per unit squared spin.
    std::vector<double> mass_out(ne), moment_out(ne);
    double ms = 0.0, mr = 0.0;
    for (int e = ne - 1; e >= 0; --e) {
        mass_out[e] = ms + 0.5 * element_mass_[e];
        moment_out[e] = mr + 0.5 * element_mass_[e] * element_radius_[e];
        ms += element_mass_[e];
        mr += element_mass_[e] * element_radius_[e];
    }
    for (int e = 0; e < ne; ++e) {
        const double me = element_mass_[e], r = element_radius_[e];
        const Shapes &s = element_shape_[e], &d = element_slope[e];
        for (int i = 0; i < kModes; ++i) {
            first_[i] += me * s[i];
            second_[i] += me * r * s[i];
            for (int j = 0; j < kModes; ++j) {
                tensor_[i][j] += me * s[i] * s[j].transpose();
                k_centrifugal_(i, j) += moment_out[e] * d[i].dot(d[j]) * dr;
                k_axial_(i, j) += mass_out[e] * d[i].dot(d[j]) * dr;
            }
        }
        // Elastic stiffness in each principal plane, from the untwisted curvatures.
        const double x = (e + 0.5) / ne, scale = dr / (L * L * L * L);
        const double c[kModes] = {curvature(m.blade_modes[0], x), curvature(m.blade_modes[1], x),
                                  curvature(m.blade_modes[2], x)};
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j) k_elastic_(i, j) += ei_flap[e] * c[i] * c[j] * scale;
        k_elastic_(2, 2) += ei_edge[e] * c[2] * c[2] * scale;
    }
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) k_elastic_(i, j) *= std::sqrt(m.blade_flap_tuner[i] * m.blade_flap_tuner[j]);
    for (int i = 0; i < kModes; ++i)
        for (int j = 0; j < kModes; ++j) {
            mass_(i, j) = tensor_[i][j].trace();
            skew_(i, j) = tensor_[i][j](1, 0) - tensor_[i][j](0, 1);
        }
    // Damping as ElastoDyn's: C(i, j) = (zeta_j / 100) K(i, j) / (pi f_j), f_j mode j's frequency at rest.
    for (int j = 0; j < kModes; ++j) {
        const double f = mass_(j, j) > 0.0 ? std::sqrt(k_elastic_(j, j) / mass_(j, j)) / (2.0 * kPi) : 0.0;
        for (int i = 0; i < kModes; ++i)
            damping_(i, j) = f > 0.0 ? 0.01 * m.blade_damping[j] * k_elastic_(i, j) / (kPi * f) : 0.0;
    }
}

void Blades::set_frame(int blade, const Frame &f) {
    frames_[blade] = f;
    aero_force_[blade].setZero();
    aero_root_moment_[blade].setZero();
    aero_stiffness_[blade].setZero();
}

void Blades::add_node_load(int blade, int node, const Vec3 &position, const Vec3 &force, const Vec3 &moment) {
    const Frame &f = frames_[blade];
    const Vec3 local = f.axes.transpose() * force;
    const Vec2 across(local.x(), local.y());
    for (int i = 0; i < kModes; ++i) aero_force_[blade][i] += node_shape_[node][i].dot(across);
    // the force along the blade (rootward where the deflection's slope tilts the normal) stiffens or
    // softens the modes as an axial load does, as in ElastoDyn's partial velocities
    aero_stiffness_[blade] += local.z() * node_shortening_[node];
    aero_root_moment_[blade] += (position - f.apex - root_ * f.axes.col(2)).cross(force) + moment;
}

// Stiffness, damping (structural and gyroscopic) and forcing of one blade in its frame's motion.
void Blades::operators_(int blade, Mat3 &stiffness, Mat3 &damping, Vec3 &forcing) const {
    const Frame &f = frames_[blade];
    const Mat3 rt = f.axes.transpose();
    const Vec3 w = rt * f.angular_velocity, alpha = rt * f.angular_acceleration;
    const Vec3 g = rt * (gravity_ - f.acceleration);  // apparent gravity
    const Vec2 w_across(w.x(), w.y());
    const double across2 = w_across.squaredNorm(), w2 = w.squaredNorm();
    stiffness = k_elastic_ + across2 * k_centrifugal_ + g.z() * k_axial_ - w2 * mass_ + alpha.z() * skew_ +
                aero_stiffness_[blade];
    for (int i = 0; i < kModes; ++i)
        for (int j = 0; j < kModes; ++j) stiffness(i, j) += w_across.dot(tensor_[i][j] * w_across);
    damping = damping_ + 2.0 * w.z() * skew_;
    for (int i = 0; i < kModes; ++i) {
        const Vec2 &p = first_[i], &d = second_[i];
        forcing[i] = aero_force_[blade][i] + p.x() * g.x() + p.y() * g.y() - (alpha.y() * d.x() - alpha.x() * d.y()) -
                     w.z() * (w.x() * d.x() + w.y() * d.y());
    }
}

void Blades::mask_(Mat3 &a, Vec3 &b) const {
    for (int i = 0; i < kModes; ++i)
        if (!dof_[i]) {
            a.row(i).setZero();
            a.col(i).setZero();
            a(i, i) = 1.0;
            b[i] = 0.0;
        }
}

void Blades::start() {
    for (int k = 0; k < kMaxBlades; ++k) q_[k] = qd_[k] = qdd_[k] = Vec3::Zero();
    if (!active_) return;
    for (int k = 0; k < blades_; ++k) {
        Mat3 stiffness, damping, a = mass_;
        Vec3 b;
        operators_(k, stiffness, damping, b);
        mask_(a, b);
        qdd_[k] = a.partialPivLu().solve(b);
    }
}

void Blades::newmark_system(int blade, double h, Mat3 &a, Vec3 &b) const {
    Mat3 stiffness, damping;
    operators_(blade, stiffness, damping, b);
    if (!(h > 0.0)) {
        a = mass_;
        return;
    }
    // Newmark, beta = 1/4, gamma = 1/2 (trapezoidal in the accelerations).
    const double c2 = 2.0 / h;
    a = stiffness + c2 * damping + (4.0 / (h * h)) * mass_;
    b += mass_ * history(blade, h) + damping * (c2 * q_[blade] + qd_[blade]);
}

void Blades::accept(int blade, double h, const Vec3 &q) {
    const Vec3 qdd = (4.0 / (h * h)) * (q - q_[blade]) - (4.0 / h) * qd_[blade] - qdd_[blade];
    qd_[blade] += 0.5 * h * (qdd_[blade] + qdd);
    qdd_[blade] = qdd;
    q_[blade] = q;
}

Eigen::Matrix<double, 3, 4> Blades::coupling(int blade, const std::array<Vec3, 4> &translation,
                                             const std::array<Vec3, 4> &rotation, const Vec3 &pivot) const {
    const Frame &f = frames_[blade];
    const Vec3 arm = f.apex - pivot, axis = f.axes.col(2);
    Eigen::Matrix<double, 3, 4> out;
    for (int i = 0; i < kModes; ++i) {
        const Vec3 p = global_(blade, first_[i]), d = global_(blade, second_[i]);  // sum m phi, sum m r phi
        const Vec3 turn = arm.cross(p) + axis.cross(d);
        for (int m = 0; m < 4; ++m) out(i, m) = dof_[i] ? translation[m].dot(p) + rotation[m].dot(turn) : 0.0;
    }
    return out;
}

void Blades::elastic_loads(const Vec3 &about, Loads &total, Loads &relative) const {
    total = relative = Loads{};
    if (!active_) return;
    for (int k = 0; k < blades_; ++k) {
        const Frame &f = frames_[k];
        const Vec3 w = f.angular_velocity, alpha = f.angular_acceleration;  // the rigid motion's
        const Vec3 g = gravity_ - f.acceleration - base_acceleration_;        // apparent gravity at the apex
        const Vec3 arm = f.apex - about, z = f.axes.col(2);
        // The mass-weighted deflection (sum m u) and its moment along the blade (sum m r u), with the
        // relative rates of both.
        const Vec3 s = global_(k, combine_(q_[k], first_)), d = global_(k, combine_(q_[k], second_));
        const Vec3 sd = global_(k, combine_(qd_[k], first_)), dd = global_(k, combine_(qd_[k], second_));
        const Vec3 sr = global_(k, combine_(qdd_[k], first_)), dr = global_(k, combine_(qdd_[k], second_));
        // Their accelerations in the inertial frame.
        const Vec3 as = sr + 2.0 * w.cross(sd) + alpha.cross(s) + w.cross(w.cross(s));
        const Vec3 ad = dr + 2.0 * w.cross(dd) + alpha.cross(d) + w.cross(w.cross(d));
        total.force -= as;
        total.moment += s.cross(g) - d.cross(alpha.cross(z)) - d.cross(w.cross(w.cross(z))) - arm.cross(as) -
                        z.cross(ad);
        relative.force -= sr;
        relative.moment -= arm.cross(sr) + z.cross(dr);
    }
}

Vec3 Blades::root_moment(int blade) const {
    const Frame &f = frames_[blade];
    const Mat3 rt = f.axes.transpose();
    const Vec3 w = rt * f.angular_velocity, alpha = rt * (f.angular_acceleration + base_angular_acceleration_);
    const Vec3 g = rt * (gravity_ - f.acceleration - base_acceleration_);
    Vec3 moment = Vec3::Zero();  // blade frame
    for (size_t e = 0; e < element_mass_.size(); ++e) {
        const Shapes &s = element_shape_[e];
        const Vec2 u = combine_(q_[blade], s), v = combine_(qd_[blade], s), a = combine_(qdd_[blade], s);
        const Vec3 rho(u.x(), u.y(), element_radius_[e]);
        const Vec3 rate(v.x(), v.y(), 0.0), accel(a.x(), a.y(), 0.0);
        const Vec3 inertial = alpha.cross(rho) + w.cross(w.cross(rho)) + 2.0 * w.cross(rate) + accel;
        moment += (rho - Vec3(0.0, 0.0, root_)).cross(element_mass_[e] * (g - inertial));
    }
    return aero_root_moment_[blade] + f.axes * moment;
}

}  // namespace lf
