#include "tower.hpp"

#include <cmath>

namespace lf {
namespace {
constexpr double kPi = 3.14159265358979323846;

// phi(x), phi'(x) and phi''(x) (derivatives in x = h / L) of phi = sum c_k x^k, k = 2..6.
void shape(const std::array<double, 5> &c, double x, double &p, double &d1, double &d2) {
    p = d1 = d2 = 0.0;
    double xk = 1.0;  // x^(k-2)
    for (int i = 0; i < 5; ++i) {
        const int k = i + 2;
        d2 += k * (k - 1) * c[i] * xk;
        d1 += k * c[i] * xk * x;
        p += c[i] * xk * x * x;
        xk *= x;
    }
}

Mat3 skew_outer(const Vec3 &c) { return c.squaredNorm() * Mat3::Identity() - c * c.transpose(); }

}  // namespace

Tower::Tower(const TurbineModel &m)
    : active_(m.tower_flexible()),
      inertial_loads_(m.tower_inertial_loads),
      dof_(m.tower_dof),
      length_(m.tower_length),
      gravity_(0.0, 0.0, -m.gravity),
      modes_(m.tower_modes) {
    const double L = length_;
    // The RNA's rigid parts, relative to the tower top (ElastoDyn's masses and inertias). The rotor's
    // inertia about the shaft is added only while the rotor is held (hold_rotor); its transverse inertia
    // (the blades as lines on the coned pitch axes, axisymmetric for 3 blades) is kept.
    const double ct = std::cos(m.shaft_tilt), st = std::sin(m.shaft_tilt);
    const Vec3 xs(ct, 0.0, st);
    shaft_ = xs;
    spin_inertia_ = m.num_blades * m.blade_inertia + m.hub_inertia + m.generator_inertia;
    const Vec3 apex = Vec3(0.0, 0.0, m.twr2shft) + m.overhang * xs;
    std::vector<Body> bodies;
    bodies.push_back({m.yaw_bearing_mass, Vec3::Zero(), Mat3::Zero()});
    {
        const Vec3 c(m.nacelle_cm[0], m.nacelle_cm[1], m.nacelle_cm[2]);
        Mat3 j = Mat3::Zero();
        j(2, 2) = std::max(0.0, m.nacelle_yaw_inertia - m.nacelle_mass * (c.x() * c.x() + c.y() * c.y()));
        bodies.push_back({m.nacelle_mass, c, j});
    }
    bodies.push_back({m.hub_mass, apex + m.hub_cm * xs, Mat3::Zero()});
    if (m.blade_mass > 0.0) {
        const double n = m.num_blades, cc = std::cos(m.precone), sc = std::sin(m.precone);
        const double mass = n * m.blade_mass, e = m.blade_first_moment / m.blade_mass * sc;
        const double transverse = n * m.blade_second_moment * (sc * sc + 0.5 * cc * cc) - mass * e * e;
        const Mat3 j = std::max(0.0, transverse) * (Mat3::Identity() - xs * xs.transpose());
        bodies.push_back({mass, apex + e * xs, j});
    }
    above_bearing_.assign(bodies.begin() + 1, bodies.end());
    double rna_mass = 0.0;
    for (const Body &b : bodies) {
        rna_mass += b.mass;
        rna_first_moment_ += b.mass * b.cm;
        inertia_cm_sum_ += b.inertia;
    }

    // Tower elements as ElastoDyn's: TwrNodes equal lengths, properties at their midpoints.
    const auto &stations = m.tower_stations;
    const int ne = stations.size() >= 2 && L > 0.0 ? m.tower_elements : 0;
    const double dh = ne > 0 ? L / ne : 0.0;
    std::vector<double> height(ne), mass(ne), ei_fa(ne), ei_ss(ne);
    for (int j = 0; j < ne; ++j) {
        const double x = (j + 0.5) / ne;
        size_t i = 1;
        while (i + 1 < stations.size() && stations[i].fraction < x) ++i;
        const auto &a = stations[i - 1], &b = stations[i];
        const double f = (x - a.fraction) / (b.fraction - a.fraction);
        height[j] = x * L;
        mass[j] = (a.mass_density + f * (b.mass_density - a.mass_density)) * dh;
        ei_fa[j] = a.fa_stiffness + f * (b.fa_stiffness - a.fa_stiffness);
        ei_ss[j] = a.ss_stiffness + f * (b.ss_stiffness - a.ss_stiffness);
    }
    // Mass above each element's midpoint (ElastoDyn's TMssAbvNd): the RNA, the elements above, half its own.
    std::vector<double> above(ne);
    double sum = rna_mass;
    for (int j = ne - 1; j >= 0; --j) {
        above[j] = sum + 0.5 * mass[j];
        sum += mass[j];
    }

    // Rigid turbine about the base.
    const Vec3 top(0.0, 0.0, L);
    for (int j = 0; j < ne; ++j) {
        const Vec3 x(0.0, 0.0, height[j]);
        total_mass_ += mass[j];
        first_moment_ += mass[j] * x;
        inertia_base_ += mass[j] * skew_outer(x);
    }
    for (const Body &b : bodies) {
        const Vec3 x = top + b.cm;
        total_mass_ += b.mass;
        first_moment_ += b.mass * x;
        inertia_base_ += b.mass * skew_outer(x) + b.inertia;
    }

    // Per mode: shapes at the elements, top translation and rotation, momentum vectors.
    const Vec3 ex(1.0, 0.0, 0.0), ey(0.0, 1.0, 0.0), ez(0.0, 0.0, 1.0);
    std::array<std::vector<double>, 4> phi, dphi, ddphi;
    Vec4 tower_mass = Vec4::Zero();  // generalized mass of the tower alone (ElastoDyn's MTFA - TwrTpMass)
    for (int i = 0; i < 4; ++i) {
        phi[i].resize(ne);
        dphi[i].resize(ne);
        ddphi[i].resize(ne);
        for (int j = 0; j < ne; ++j) {
            double p, d1, d2;
            shape(modes_[i], height[j] / L, p, d1, d2);
            phi[i][j] = p;
            dphi[i][j] = d1 / L;
            ddphi[i][j] = d2 / (L * L);
        }
        double p1 = 0.0, s1 = 0.0, unused = 0.0;
        if (L > 0.0) shape(modes_[i], 1.0, p1, s1, unused);
        s1 = L > 0.0 ? s1 / L : 0.0;
        const Vec3 dir = axis_[i] == 0 ? ex : ey;
        t_[i] = p1 * dir;
        w_[i] = axis_[i] == 0 ? Vec3(0.0, s1, 0.0) : Vec3(-s1, 0.0, 0.0);
        p_[i] = h_[i] = Vec3::Zero();
        d_[i] = Mat3::Zero();
        for (int j = 0; j < ne; ++j) {
            const Vec3 x = height[j] * ez, u = phi[i][j] * dir;
            p_[i] += mass[j] * u;
            h_[i] += mass[j] * x.cross(u);
            d_[i] += mass[j] * x * u.transpose();
            tower_mass[i] += mass[j] * phi[i][j] * phi[i][j];
        }
        for (const Body &b : bodies) {
            const Vec3 x = top + b.cm, u = t_[i] + w_[i].cross(b.cm);
            p_[i] += b.mass * u;
            h_[i] += b.mass * x.cross(u) + b.inertia * w_[i];
            d_[i] += b.mass * x * u.transpose();
        }
    }
    // Generalized mass, elastic and geometric stiffness (per unit downward apparent gravity).
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
            double mab = 0.0;
            for (const Body &body : bodies) {
                const Vec3 ua = t_[a] + w_[a].cross(body.cm), ub = t_[b] + w_[b].cross(body.cm);
                mab += body.mass * ua.dot(ub) + w_[a].dot(body.inertia * w_[b]);
            }
            if (axis_[a] == axis_[b]) {
                double kab = 0.0, gab = 0.0;
                const std::vector<double> &ei = axis_[a] == 0 ? ei_fa : ei_ss;
                for (int j = 0; j < ne; ++j) {
                    mab += mass[j] * phi[a][j] * phi[b][j];
                    kab += ei[j] * ddphi[a][j] * ddphi[b][j] * dh;
                    gab += above[j] * dphi[a][j] * dphi[b][j] * dh;
                }
                k_elastic_(a, b) = std::sqrt(m.tower_tuner[a] * m.tower_tuner[b]) * kab;
                k_geometric_(a, b) = gab;
            }
            mass_(a, b) = mab;
        }
    // Damping as ElastoDyn's: C(i, j) = (zeta_j / 100) K(i, j) / (pi f_j), f_j the natural frequency of
    // mode j of the tower alone (no top mass, no gravity).
    for (int b = 0; b < 4; ++b) {
        const double f = tower_mass[b] > 0.0 ? std::sqrt(k_elastic_(b, b) / tower_mass[b]) / (2.0 * kPi) : 0.0;
        for (int a = 0; a < 4; ++a)
            damping_(a, b) = f > 0.0 ? 0.01 * m.tower_damping[b] * k_elastic_(a, b) / (kPi * f) : 0.0;
    }
    // Mode shapes at the aerodynamic tower nodes, for their drag.
    drag_shape_.resize(m.tower.size());
    for (size_t n = 0; n < m.tower.size(); ++n)
        for (int i = 0; i < 4; ++i) {
            double p = 0.0, d1, d2;
            const double x = L > 0.0 ? m.tower[n].height / L : 0.0;
            if (x >= 0.0 && x <= 1.0) shape(modes_[i], x, p, d1, d2);
            drag_shape_[n][i] = p;
        }
    update_momenta_();
}

void Tower::update_momenta_() {
    for (int i = 0; i < 4; ++i) bt_.row(i) << p_[i].transpose(), h_[i].transpose();
}

void Tower::hold_rotor(bool held) {
    if (held == rotor_held_) return;
    rotor_held_ = held;
    const double sign = held ? 1.0 : -1.0;
    const Mat3 spin = spin_inertia_ * shaft_ * shaft_.transpose();
    for (int a = 0; a < 4; ++a) {
        h_[a] += sign * spin * w_[a];
        for (int b = 0; b < 4; ++b) mass_(a, b) += sign * w_[a].dot(spin * w_[b]);
    }
    inertia_cm_sum_ += sign * spin;
    inertia_base_ += sign * spin;
    update_momenta_();
}

Vec3 Tower::top_(const Vec4 &v) const {
    Vec3 out = Vec3::Zero();
    for (int i = 0; i < 4; ++i) out += v[i] * t_[i];
    return out;
}

Vec3 Tower::slope_(const Vec4 &v) const {
    Vec3 out = Vec3::Zero();
    for (int i = 0; i < 4; ++i) out += v[i] * w_[i];
    return out;
}

Vec3 Tower::at_height_(double height, const Vec4 &coordinates) const {
    Vec3 out = Vec3::Zero();
    if (!(length_ > 0.0)) return out;
    const double x = std::min(1.0, std::max(0.0, height / length_));
    for (int i = 0; i < 4; ++i) {
        double p, d1, d2;
        shape(modes_[i], x, p, d1, d2);
        out[axis_[i]] += p * coordinates[i];
    }
    return out;
}

Vec3 Tower::displacement(double height) const { return at_height_(height, q_); }

Vec3 Tower::velocity(double height) const { return at_height_(height, qd_); }

Mat4 Tower::stiffness_(const Kinematics &k) const {
    const Vec3 g = k.orientation.transpose() * (gravity_ - k.acceleration);  // apparent gravity, body frame
    // Weight above each station shortening the tower (downward g softens: g.z < 0), and the RNA's weight
    // turning with the top slope.
    Mat4 out = k_elastic_ + g.z() * k_geometric_;
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) out(a, b) -= w_[a].dot(w_[b].cross(rna_first_moment_).cross(g));
    return out;
}

Vec4 Tower::forcing_(const Kinematics &k, const Forcing &f) const {
    const Mat3 rt = k.orientation.transpose();
    const Vec3 g = rt * (gravity_ - k.acceleration);
    const Vec3 alpha = rt * k.angular_acceleration, w = rt * k.angular_velocity;
    const Vec3 force = rt * f.top_force, moment = rt * f.top_moment;
    const Vec3 gyro = w.cross(inertia_cm_sum_ * w);
    const double w2 = w.squaredNorm();
    Vec4 out;
    for (int i = 0; i < 4; ++i)
        out[i] = p_[i].dot(g) - h_[i].dot(alpha) + w2 * d_[i].trace() - w.dot(d_[i] * w) - w_[i].dot(gyro) +
                 t_[i].dot(force) + w_[i].dot(moment);
    if (f.drag)
        for (size_t n = 0; n < f.drag->size() && n < drag_shape_.size(); ++n) {
            const Vec3 fb = rt * (*f.drag)[n];
            for (int i = 0; i < 4; ++i) out[i] += drag_shape_[n][i] * fb[axis_[i]];
        }
    return out;
}

void Tower::mask_(Mat4 &a, Vec4 &b) const {
    for (int i = 0; i < 4; ++i)
        if (!dof_[i]) {
            a.row(i).setZero();
            a.col(i).setZero();
            a(i, i) = 1.0;
            b[i] = 0.0;
        }
}

void Tower::start(const Kinematics &k, const Forcing &f) {
    q_.setZero();
    qd_.setZero();
    qdd_.setZero();
    if (!active_) return;
    Mat4 a = mass_;
    Vec4 b = forcing_(k, f);
    mask_(a, b);
    qdd_ = a.partialPivLu().solve(b);
}

void Tower::newmark_system(double h, const Kinematics &k, const Forcing &f, Mat4 &a, Vec4 &b) const {
    if (!(h > 0.0)) {
        a = mass_;
        b = forcing_(k, f);
        return;
    }
    // Newmark, beta = 1/4, gamma = 1/2 (trapezoidal in the accelerations).
    a = newmark_matrix_(k, h);
    b = forcing_(k, f) + mass_ * history(h) + damping_ * ((2.0 / h) * q_ + qd_);
}

void Tower::step(double h, const Kinematics &k, const Forcing &f, double weight) {
    if (!active_ || !(h > 0.0)) return;
    Mat4 a;
    Vec4 b;
    newmark_system(h, k, f, a, b);
    mask_(a, b);
    accept(h, k, a.partialPivLu().solve(b), weight);
}

void Tower::accept(double h, const Kinematics &k, const Vec4 &q, double weight) {
    const double c0 = 4.0 / (h * h), c1 = 4.0 / h;
    const Vec4 qdd = c0 * (q - q_) - c1 * qd_ - qdd_;
    qd_ += 0.5 * h * (qdd_ + qdd);
    qdd_ = qdd;
    q_ = q;
    // The sensitivities to the host's target, of the tower alone: the blades' share of the RNA's
    // elastic response is left to the next step.
    Mat4 a = newmark_matrix_(k, h);
    Vec4 unused = Vec4::Zero();
    mask_(a, unused);
    propagate_(Eigen::PartialPivLU<Mat4>(a), h, weight, sq_, sqd_, sqdd_);
}

Mat4 Tower::newmark_matrix_(const Kinematics &k, double h) const {
    return stiffness_(k) + (2.0 / h) * damping_ + (4.0 / (h * h)) * mass_;
}

template <class Solver>
void Tower::propagate_(const Solver &lu, double h, double weight, Mat46 &sq, Mat46 &sqd, Mat46 &sqdd) const {
    const double c0 = 4.0 / (h * h), c1 = 4.0 / h, c2 = 2.0 / h;
    Mat46 rhs = -weight * bt_ + mass_ * (c0 * sq + c1 * sqd + sqdd) + damping_ * (c2 * sq + sqd);
    for (int i = 0; i < 4; ++i)
        if (!dof_[i]) rhs.row(i).setZero();
    const Mat46 next = lu.solve(rhs);
    const Mat46 accel = c0 * (next - sq) - c1 * sqd - sqdd;
    sqd += 0.5 * h * (sqdd + accel);
    sqdd = accel;
    sq = next;
}

void Tower::correct(const Vec6 &delta) {
    if (!active_) return;
    q_ += sq_ * delta;
    qd_ += sqd_ * delta;
    qdd_ += sqdd_ * delta;
    begin_step();
}

Mat6 Tower::load_sensitivity(double span, int count) const {
    if (!active_ || !inertial_loads_ || count < 1 || !(span > 0.0)) return Mat6::Zero();
    const double h = span / count;
    Mat4 a = newmark_matrix_(Kinematics{}, h);
    Vec4 unused = Vec4::Zero();
    mask_(a, unused);
    const Eigen::PartialPivLU<Mat4> lu(a);
    Mat46 sq = Mat46::Zero(), sqd = Mat46::Zero(), sqdd = Mat46::Zero();
    for (int i = 1; i <= count; ++i) propagate_(lu, h, double(i) / count, sq, sqd, sqdd);
    return -bt_.transpose() * sqdd;  // -B q''
}

Vec6 Tower::inertial_reaction(const Kinematics &k) const {
    Vec6 out = Vec6::Zero();
    if (!active_ || !inertial_loads_) return out;
    const Vec6 body = -bt_.transpose() * qdd_;
    out << k.orientation * body.head<3>(), k.orientation * body.tail<3>();
    return out;
}

void Tower::add_elastic_loads(const Kinematics &k, double *loads) const {
    if (!active_) return;
    const Mat3 &r = k.orientation;
    const Vec3 g = r.transpose() * (gravity_ - k.acceleration);
    Vec3 force = Vec3::Zero(), moment = Vec3::Zero(), shift = Vec3::Zero();
    for (int i = 0; i < 4; ++i) {
        if (inertial_loads_) {
            force -= qdd_[i] * p_[i];
            moment -= qdd_[i] * h_[i];
        }
        shift += q_[i] * p_[i];
    }
    moment += shift.cross(g);
    const Vec3 fg = r * force, mg = r * moment;
    for (int i = 0; i < 3; ++i) {
        loads[i] += fg[i];
        loads[3 + i] += mg[i];
    }
}

void Tower::base_loads(const Kinematics &k, const double *external, double *out) const {
    const Mat3 rt = k.orientation.transpose();
    const Vec3 g = rt * (gravity_ - k.acceleration);
    const Vec3 alpha = rt * k.angular_acceleration, w = rt * k.angular_velocity;
    const Vec3 s = first_moment_;
    Vec3 force = rt * Vec3(external[0], external[1], external[2]) + total_mass_ * g - alpha.cross(s) - w.cross(w.cross(s));
    Vec3 moment = rt * Vec3(external[3], external[4], external[5]) + s.cross(g) - inertia_base_ * alpha -
                  w.cross(inertia_base_ * w);
    if (active_) {
        Vec3 shift = Vec3::Zero();
        for (int i = 0; i < 4; ++i) {
            force -= qdd_[i] * p_[i];
            moment -= qdd_[i] * h_[i];
            shift += q_[i] * p_[i];
        }
        moment += shift.cross(g);
    }
    for (int i = 0; i < 3; ++i) {
        out[i] = force[i];
        out[3 + i] = moment[i];
    }
}

void Tower::top_loads(const Kinematics &k, const Vec3 &force, const Vec3 &moment, double *out) const {
    const Mat3 rt = k.orientation.transpose();
    const Vec3 g = rt * (gravity_ - k.acceleration);
    const Vec3 alpha = rt * k.angular_acceleration, w = rt * k.angular_velocity;
    const Vec3 top = Vec3(0.0, 0.0, length_) + top_(q_), theta = slope_(q_);
    const Vec3 top_v = top_(qd_), top_a = top_(qdd_), slope_v = slope_(qd_), slope_a = slope_(qdd_);
    const Vec3 spin = w + slope_v, turn = alpha + slope_a;  // the top's, tower-base frame
    Vec3 f = rt * force;
    Vec3 m = rt * moment - top.cross(f);
    for (const Body &b : above_bearing_) {
        const Vec3 c = b.cm + theta.cross(b.cm);  // turned with the top
        const Vec3 r = top + c;
        const Vec3 relative = top_v + slope_v.cross(c);
        const Vec3 acceleration = alpha.cross(r) + w.cross(w.cross(r)) + 2.0 * w.cross(relative) + top_a +
                                  slope_a.cross(c) + slope_v.cross(slope_v.cross(c));
        const Vec3 fb = b.mass * (g - acceleration);
        f += fb;
        m += c.cross(fb) - b.inertia * turn - spin.cross(b.inertia * spin);
    }
    if (rotor_held_) m -= spin_inertia_ * shaft_ * shaft_.dot(turn);  // the rotor turning with the nacelle
    f -= theta.cross(f), m -= theta.cross(m);
    for (int i = 0; i < 3; ++i) {
        out[i] = f[i];
        out[3 + i] = m[i];
    }
}

}  // namespace lf
