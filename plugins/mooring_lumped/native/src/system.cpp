// Building the system and evaluating its loads (the lumped-mass model of MoorDyn, Hall & Goupee 2015).
#include "system.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lumped {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string where(const char* what, int i) { return std::string(what) + " " + std::to_string(i + 1); }

// Morison drag on a node with tangent q, and its derivative with respect to the node's velocity
// (symmetric: an iteration matrix does not need more).
void add_drag(const Vec3& relative, const Vec3& q, double transverse, double axial, Vec3& force, Mat3& damping) {
    const double along = relative.dot(q);
    const Vec3 vp = along * q;
    const Vec3 vq = relative - vp;
    const double sq = vq.norm(), sp = std::abs(along);
    force += transverse * sq * vq + axial * sp * vp;
    const Mat3 qq = q * q.transpose();
    damping += transverse * 2.0 * sq * (Mat3::Identity() - qq) + axial * 2.0 * sp * qq;
}

}  // namespace

void Loads::resize(std::size_t nodes, std::size_t segments) {
    force.assign(nodes, Vec3::Zero());
    mass.assign(nodes, Mat3::Zero());
    stiffness.assign(nodes, Mat3::Zero());
    damping.assign(nodes, Mat3::Zero());
    nonpotential.assign(nodes, Vec3::Zero());
    segment_stiffness.assign(segments, Mat3::Zero());
    segment_damping.assign(segments, Mat3::Zero());
    segment_slack_stiffness.assign(segments, Mat3::Zero());
    tension.assign(segments, 0.0);
}

void Loads::resize_winches(const std::vector<Winch>& winches) {
    const std::size_t n = winches.size();
    winch_tension.assign(n, 0.0);
    winch_unstretched.assign(n, 0.0);
    winch_length.assign(n, 0.0);
    winch_axial_stiffness.assign(n, 0.0);
    winch_axial_damping.assign(n, 0.0);
    winch_gradient.resize(n);
    winch_geometric.resize(n);
    for (std::size_t w = 0; w < n; ++w) {
        winch_gradient[w].assign(winches[w].path.size(), Vec3::Zero());
        winch_geometric[w].assign(winches[w].path.size() - 1, Mat3::Zero());
    }
}

void Loads::resize_ends(std::size_t lines) {
    end_force.assign(2 * lines, Vec3::Zero());
    end_mass.assign(2 * lines, Mat3::Zero());
}

System::System(const lm_environment& env, const lm_point* points, int point_count, const lm_line* lines,
               int line_count)
    : env_(env), points_(points, points + point_count) {
    if (point_count < 1 || line_count < 0) throw std::invalid_argument("a mooring needs points (and lines or winches)");
    if (!(env.gravity >= 0) || !(env.water_density > 0) || !(env.depth > 0) || !(env.seabed_stiffness >= 0) ||
        !(env.seabed_damping >= 0))
        throw std::invalid_argument("environment: gravity >= 0, density > 0, depth > 0, seabed terms >= 0 expected");
    if (!std::isfinite(env.seabed_slope[0]) || !std::isfinite(env.seabed_slope[1]) || !(env.friction[0] >= 0) ||
        !(env.friction[1] >= 0) || !(env.slip_velocity > 0 || (env.friction[0] == 0 && env.friction[1] == 0)))
        throw std::invalid_argument("environment: finite slopes, friction >= 0 and a slip velocity > 0 expected");
    normal_ = Vec3(-env.seabed_slope[0], -env.seabed_slope[1], 1.0).normalized();
    for (int i = 0; i < point_count; ++i) {
        const lm_point& p = points[i];
        if (p.kind < LM_POINT_FIXED || p.kind > LM_POINT_FREE)
            throw std::invalid_argument(where("point", i) + ": kind must be fixed, coupled or free");
        for (double c : p.position)
            if (!std::isfinite(c)) throw std::invalid_argument(where("point", i) + ": non-finite position");
        if (!(p.mass >= 0) || !(p.volume >= 0) || !(p.drag_area >= 0) || !(p.added_mass >= 0))
            throw std::invalid_argument(where("point", i) + ": mass, volume, CdA and Ca must be >= 0");
        x_.emplace_back(p.position[0], p.position[1], p.position[2]);
        if (p.kind == LM_POINT_COUPLED) coupled_.push_back(i);
    }
    for (int i = 0; i < line_count; ++i) {
        const lm_line& s = lines[i];
        const auto bad = [&](const std::string& m) { return std::invalid_argument(where("line", i) + ": " + m); };
        if (s.point_a < 0 || s.point_a >= point_count || s.point_b < 0 || s.point_b >= point_count)
            throw bad("its end points must be among the " + std::to_string(point_count) + " points");
        if (s.point_a == s.point_b) throw bad("both ends on the same point");
        if (s.segments < 1 || s.segments > 100000) throw bad("segments must be 1..100000");
        if (!(s.length > 0) || !(s.diameter > 0) || !(s.mass_per_length > 0) || !(s.ea > 0))
            throw bad("length, diameter, mass per length and EA must be > 0");
        if (!std::isfinite(s.damping) || !(s.cd >= 0) || !(s.ca >= 0) || !(s.cd_axial >= 0) || !(s.ca_axial >= 0))
            throw bad("damping must be finite and the hydrodynamic coefficients >= 0");
        if (s.table_points != 0 && (s.table_points < 2 || !s.strain || !s.tension))
            throw bad("a tension-strain table needs at least two points");
        for (int k = 0; k < s.table_points; ++k) {
            if (!(s.strain[k] >= 0) || !(s.tension[k] >= 0) || !std::isfinite(s.strain[k]) || !std::isfinite(s.tension[k]))
                throw bad("tension-strain table: strain and tension must be finite and >= 0");
            if (k > 0 && !(s.strain[k] > s.strain[k - 1]))
                throw bad("tension-strain table: strains must increase");
        }
        Line line{s,           static_cast<int>(x_.size()), static_cast<int>(segments_.size()),
                  0.25 * kPi * s.diameter * s.diameter, s.length / s.segments, s.damping, 0.0, {}, {}};
        line.strain.assign(s.strain, s.strain + s.table_points);
        line.tension.assign(s.tension, s.tension + s.table_points);
        line.spec.strain = line.spec.tension = nullptr;  // the caller's arrays are not kept
        // A negative BA is a damping ratio zeta: BA = zeta l0 sqrt(EA w), MoorDyn's convention (its
        // "critical" damping of a segment, without the factor 2).
        if (s.damping < 0) line.damping = -s.damping * line.l0 * std::sqrt(s.ea * s.mass_per_length);
        const double wet = (s.mass_per_length - env.water_density * line.area) * env.gravity;
        line.contact_softening =
            env.seabed_stiffness > 0 ? 0.5 * std::abs(wet) / (env.seabed_stiffness * s.diameter) : 0.0;
        const Vec3 a = x_[s.point_a], b = x_[s.point_b];
        for (int k = 1; k < s.segments; ++k) x_.push_back(a + (b - a) * (double(k) / s.segments));
        for (int k = 0; k < s.segments; ++k) {
            segments_.emplace_back(line.node(k), line.node(k + 1));
            segment_line_.push_back(i);
        }
        lines_.push_back(line);
    }
    // The lines' inner nodes first, each line's in order, then the free points: the iteration matrix is
    // then banded but for the free points' last rows, so it factorizes in its own order with little fill.
    unknown_.assign(x_.size(), -1);
    const auto add_unknown = [&](int n) {
        unknown_[n] = unknown_count();
        unknown_nodes_.push_back(n);
    };
    for (int n = point_count; n < node_count(); ++n) add_unknown(n);
    for (int n = 0; n < point_count; ++n)
        if (points_[n].kind == LM_POINT_FREE) add_unknown(n);
    v_.assign(x_.size(), Vec3::Zero());
    a_ = v_;
    xt_ = x_, vt_ = v_, at_ = a_;
    for (int c : coupled_) {
        coupled_x0_.push_back(x_[c]);
        coupled_v0_.push_back(Vec3::Zero());
    }
    coupled_x1_ = coupled_x0_, coupled_v1_ = coupled_v0_;
    inertia_n_.assign(x_.size(), Vec3::Zero());
    force_n_ = inertia_n_;
    loads_.resize(x_.size(), segments_.size());
    loads_.resize_ends(lines_.size());
    trial_loads_ = loads_;
    rhs_.setZero(3 * unknown_count());
    delta_ = rhs_;
    initial_shape();
    build_pattern();
    set_scheme(LM_IMPLICIT, 0.8, 1e-6);
}

void System::set_waves(int count, const double* omega, const double* amplitude, const double* phase,
                       double direction) {
    if (count < 0 || (count > 0 && (!omega || !amplitude || !phase)) || !std::isfinite(direction))
        throw std::invalid_argument("waves: a count >= 0, its arrays and a finite direction expected");
    waves_.clear();
    for (int j = 0; j < count; ++j) {
        if (!(omega[j] > 0) || !(amplitude[j] >= 0) || !std::isfinite(phase[j]))
            throw std::invalid_argument("waves: component " + std::to_string(j + 1) + ": omega > 0, amplitude >= 0");
        // the dispersion relation omega^2 = g k tanh(k d), by Newton from the deep-water k
        const double g = env_.gravity, d = env_.depth, w2 = omega[j] * omega[j];
        double k = w2 / g;
        for (int it = 0; it < 50; ++it) {
            const double t = std::tanh(k * d), f = g * k * t - w2;
            const double df = g * t + g * k * d * (1 - t * t);
            const double step = f / df;
            k -= step;
            if (std::abs(step) < 1e-14 * k) break;
        }
        waves_.push_back({omega[j], k, amplitude[j], phase[j]});
    }
    wave_direction_ = Vec3(std::cos(direction), std::sin(direction), 0.0);
    flow_velocity_.assign(x_.size(), Vec3::Zero());
    flow_acceleration_.assign(x_.size(), Vec3::Zero());
    flow_time_ = -1e300;
}

// Airy kinematics at the nodes (linear theory, no stretching: above z = 0 the surface's values).
void System::update_flow(const std::vector<Vec3>& x) const {
    if (waves_.empty() || flow_time_ == evaluation_time_) return;
    const double d = env_.depth, t = evaluation_time_;
    for (std::size_t n = 0; n < x.size(); ++n) {
        const double z = std::min(x[n].z(), 0.0), along = x[n].dot(wave_direction_);
        double u = 0, w = 0, du = 0, dw = 0;
        for (const Wave& wave : waves_) {
            const double theta = wave.omega * t - wave.k * along + wave.phase;
            const double c = std::cos(theta), s = std::sin(theta);
            const double kd = std::min(wave.k * d, 350.0), kz = std::min(wave.k * (z + d), 350.0);
            const double horizontal = std::cosh(kz) / std::sinh(kd), vertical = std::sinh(kz) / std::sinh(kd);
            const double aw = wave.amplitude * wave.omega, aw2 = aw * wave.omega;
            u += aw * horizontal * c;
            w += aw * vertical * s;
            du -= aw2 * horizontal * s;
            dw += aw2 * vertical * c;
        }
        flow_velocity_[n] = u * wave_direction_ + Vec3(0, 0, w);
        flow_acceleration_[n] = du * wave_direction_ + Vec3(0, 0, dw);
    }
    flow_time_ = t;
}

void System::set_splitting(int pieces, int max_pieces) {
    const auto power = [](int n) { return n >= 1 && n <= 64 && !(n & (n - 1)); };
    if (!power(pieces) || !power(max_pieces) || pieces > max_pieces)
        throw std::invalid_argument("pieces and max_pieces must be 1, 2, 4, ... or 64, pieces <= max_pieces, got " +
                                    std::to_string(pieces) + " and " + std::to_string(max_pieces));
    min_pieces_ = pieces_ = pieces, max_pieces_ = max_pieces;
    piece_inertia_.resize(x_.size());  // a split step's start (the other piece_ vectors are copies)
}

void System::set_scheme(int scheme, double parameter, double tolerance) {
    if (scheme != LM_IMPLICIT && scheme != LM_EXPLICIT) throw std::invalid_argument("scheme must be 0 or 1");
    if (!(tolerance > 0)) throw std::invalid_argument("the tolerance must be > 0");
    if (scheme == LM_IMPLICIT && !(parameter >= 0 && parameter <= 1))
        throw std::invalid_argument("the spectral radius must be in [0, 1]");
    if (scheme == LM_EXPLICIT && !(parameter > 0)) throw std::invalid_argument("the sub-step must be > 0");
    scheme_ = scheme, tolerance_ = tolerance;
    if (scheme == LM_IMPLICIT) {
        rho_inf_ = parameter;
        am_ = (2 * rho_inf_ - 1) / (rho_inf_ + 1);
        af_ = rho_inf_ / (rho_inf_ + 1);
        gamma_ = 0.5 - am_ + af_;
        beta_ = 0.25 * (1 - am_ + af_) * (1 - am_ + af_);
    } else {
        max_substep_ = parameter;
    }
}

int System::add_winch(const int* path, int count, int mode, double ea, double damping, double length, double value) {
    const std::string what = "winch " + std::to_string(winches_.size() + 1) + ": ";
    if (started_) throw std::invalid_argument(what + "add winches before the first step");
    if (!path || count < 2) throw std::invalid_argument(what + "a path of at least two points (drum and end) expected");
    std::vector<int> points(path, path + count);
    for (int k = 0; k < count; ++k) {
        if (points[k] < 0 || points[k] >= point_count())
            throw std::invalid_argument(what + "path point " + std::to_string(points[k]) + " is not one of the " +
                                        std::to_string(point_count()) + " points");
        for (int j = 0; j < k; ++j)
            if (points[j] == points[k]) throw std::invalid_argument(what + "a point appears twice in its path");
    }
    if (mode < LM_WINCH_FIXED || mode > LM_WINCH_TENSION)
        throw std::invalid_argument(what + "mode must be fixed, payout or tension");
    if (mode == LM_WINCH_TENSION ? !(value >= 0) : !(ea > 0 && length > 0 && damping >= 0 && std::isfinite(value)))
        throw std::invalid_argument(what + (mode == LM_WINCH_TENSION ? "the tension must be >= 0"
                                                                      : "EA and length > 0, damping >= 0 expected"));
    winches_.push_back({points, mode, ea, damping, length, value});
    loads_.resize_winches(winches_);
    trial_loads_.resize_winches(winches_);
    build_pattern();
    return static_cast<int>(winches_.size()) - 1;
}

void System::winch_state(int winch, double* tension, double* unstretched, double* length) const {
    const std::size_t w = static_cast<std::size_t>(winch);
    if (winch < 0 || w >= winches_.size()) throw std::out_of_range("winch " + std::to_string(winch));
    *tension = trial_loads_.winch_tension[w];
    *unstretched = trial_loads_.winch_unstretched[w];
    *length = trial_loads_.winch_length[w];
}

// Inner nodes where statics can start from anywhere: a line with an end on the seabed lies along it
// towards the other end, then rises straight to it (the path of its own length); any other line
// sags in a parabola of its length below the chord, kept above the seabed.
void System::initial_shape() {
    for (const Line& line : lines_) {
        const int n = line.spec.segments;
        Vec3 a = x_[line.spec.point_a], b = x_[line.spec.point_b];
        const double length = line.spec.length;
        const bool a_low = a.z() <= seabed_height(a) + 1e-3, b_low = b.z() <= seabed_height(b) + 1e-3;
        const bool reversed = b_low && !a_low;
        if (reversed) std::swap(a, b);
        const Vec3 d = b - a;
        const double span = std::hypot(d.x(), d.y()), height = d.z(), chord = d.norm();
        const double grounded = (length * length - span * span - height * height) / (2 * (length - span));
        const bool lay = (a_low || b_low) && length > chord && grounded >= 0 && grounded <= span && span > 0;
        const double slack = std::max(0.0, length - chord);
        const double sag = std::sqrt(3.0 * chord * slack / 8.0);  // a parabola's length ~ chord + 8 s^2 / (3 chord)
        for (int k = 1; k < n; ++k) {
            const double f = double(k) / n;
            Vec3 p;
            if (lay) {
                const double s = f * length;
                const Vec3 along(d.x() / span, d.y() / span, 0.0);
                const Vec3 touchdown = a + grounded * along;
                p = s <= grounded ? Vec3(a + s * along) : Vec3(touchdown + (b - touchdown) * ((s - grounded) / (length - grounded)));
            } else {
                p = a + d * f;
                p.z() -= 4.0 * sag * f * (1 - f);
            }
            p.z() = std::max(p.z(), seabed_height(p));
            x_[line.node(reversed ? n - k : k)] = p;
        }
    }
    xt_ = x_;
}

void System::evaluate(const std::vector<Vec3>& x, const std::vector<Vec3>& v, Loads& out) const {
    const double rho = env_.water_density, g = env_.gravity;
    const Vec3 current(env_.current[0], env_.current[1], env_.current[2]);
    const bool waves = !waves_.empty() && !in_statics_;  // statics is in still water
    if (waves) update_flow(x_);  // waves at the step's start positions
    for (std::size_t n = 0; n < x.size(); ++n) {
        out.force[n].setZero();
        out.mass[n].setZero();
        out.stiffness[n].setZero();
        out.damping[n].setZero();
        out.nonpotential[n].setZero();
    }
    for (const Line& line : lines_) {
        const lm_line& s = line.spec;
        const int nseg = s.segments;
        // segments: tension, internal damping, and their tangents
        for (int k = 0; k < nseg; ++k) {
            const int j = line.first_segment + k;
            const int na = segments_[j].first, nb = segments_[j].second;
            const Vec3 d = x[nb] - x[na];
            const double l = d.norm();
            const Vec3 t = l > 0 ? Vec3(d / l) : Vec3(0, 0, 1);
            const double strain_rate = t.dot(v[nb] - v[na]) / line.l0;
            const auto [elastic, modulus] = l > line.l0 ? line.elastic((l - line.l0) / line.l0) : std::pair{0.0, 0.0};
            const double tension = elastic + line.damping * strain_rate;
            out.tension[j] = tension;
            out.force[na] += tension * t;
            out.force[nb] -= tension * t;
            out.nonpotential[na] += line.damping * strain_rate * t;
            out.nonpotential[nb] -= line.damping * strain_rate * t;
            const Mat3 tt = t * t.transpose();
            out.segment_stiffness[j] =
                l > line.l0 ? Mat3(modulus / line.l0 * tt + elastic / l * (Mat3::Identity() - tt)) : Mat3::Zero();
            out.segment_slack_stiffness[j] = l > line.l0 ? Mat3::Zero() : Mat3(line.elastic(0.0).second / line.l0 * tt);
            out.segment_damping[j] = line.damping / line.l0 * tt;
        }
        // nodes: mass, added mass, weight and buoyancy, drag, seabed
        const double wet_weight = (s.mass_per_length - rho * line.area) * g;
        const double transverse = 0.5 * rho * s.cd * s.diameter, axial = 0.5 * rho * s.cd_axial * kPi * s.diameter;
        for (int k = 0; k <= nseg; ++k) {
            const int n = line.node(k);
            const double share = (k == 0 || k == nseg) ? 0.5 * line.l0 : line.l0;
            Vec3 q;
            if (k == 0)
                q = x[line.node(1)] - x[n];
            else if (k == nseg)
                q = x[n] - x[line.node(k - 1)];
            else
                q = x[line.node(k + 1)] - x[line.node(k - 1)];
            const double ql = q.norm();
            q = ql > 0 ? Vec3(q / ql) : Vec3(0, 0, 1);
            const Mat3 qq = q * q.transpose();
            const Mat3 mass = s.mass_per_length * share * Mat3::Identity() +
                              rho * line.area * share * (s.ca * (Mat3::Identity() - qq) + s.ca_axial * qq);
            const Vec3 flow = waves ? Vec3(current + flow_velocity_[n]) : current;
            Vec3 drag = Vec3::Zero();
            add_drag(flow - v[n], q, transverse * share, axial * share, drag, out.damping[n]);
            out.nonpotential[n] += drag;
            Vec3 force = drag + Vec3(0, 0, -wet_weight * share);
            if (waves) {  // Froude-Krylov and added mass of the accelerating water, across and along
                const Vec3 a = flow_acceleration_[n];
                const Vec3 along = a.dot(q) * q;
                const Vec3 pressure = rho * line.area * share * ((1 + s.ca) * (a - along) + (1 + s.ca_axial) * along);
                force += pressure;
                out.nonpotential[n] += pressure;
            }
            add_seabed(x[n], v[n], q, s.diameter * share, line.contact_softening, force, out.nonpotential[n],
                       out.stiffness[n], out.damping[n]);
            out.mass[n] += mass;
            out.force[n] += force;
            if (k == 0 || k == nseg) {  // what this line alone does to its end point
                const int j = line.first_segment + (k == 0 ? 0 : nseg - 1);
                const Vec3 d = x[segments_[j].second] - x[segments_[j].first];
                const Vec3 t = d.norm() > 0 ? Vec3(d.normalized()) : Vec3(0, 0, 1);
                const int end = 2 * (&line - lines_.data()) + (k == 0 ? 0 : 1);
                out.end_force[end] = force + (k == 0 ? 1.0 : -1.0) * out.tension[j] * t;
                out.end_mass[end] = mass;
            }
        }
    }
    for (int p = 0; p < point_count(); ++p) {
        const lm_point& pt = points_[p];
        out.mass[p] += (pt.mass + rho * pt.added_mass * pt.volume) * Mat3::Identity();
        out.force[p].z() += (rho * pt.volume - pt.mass) * g;
        const Vec3 relative = (waves ? Vec3(current + flow_velocity_[p]) : current) - v[p];
        if (waves) {
            const Vec3 pressure = rho * pt.volume * (1 + pt.added_mass) * flow_acceleration_[p];
            out.force[p] += pressure;
            out.nonpotential[p] += pressure;
        }
        const double drag = 0.5 * rho * pt.drag_area;
        const Vec3 pull = drag * relative.norm() * relative;
        out.nonpotential[p] += pull;
        out.force[p] += pull;
        out.damping[p] += drag * 2.0 * relative.norm() * Mat3::Identity();
    }
    // winch wires: F_i = -T dL/dx_i over the path, L the wire's geometric length
    for (std::size_t w = 0; w < winches_.size(); ++w) {
        const Winch& winch = winches_[w];
        const std::size_t m = winch.path.size();
        std::vector<Vec3>& gradient = out.winch_gradient[w];
        for (Vec3& g : gradient) g.setZero();
        double length = 0, rate = 0;
        for (std::size_t k = 0; k + 1 < m; ++k) {
            const int a = winch.path[k], b = winch.path[k + 1];
            const Vec3 d = x[b] - x[a];
            const double l = std::max(d.norm(), 1e-9);
            const Vec3 e = d / l;
            length += l;
            rate += e.dot(v[b] - v[a]);
            gradient[k] -= e;
            gradient[k + 1] += e;
            out.winch_geometric[w][k] = (Mat3::Identity() - e * e.transpose()) / l;
        }
        const double unstretched =
            winch.mode == LM_WINCH_PAYOUT ? winch.length + winch.value * evaluation_time_ : winch.length;
        double tension = 0, elastic = 0, dt_dl = 0, dt_drate = 0;
        if (winch.mode == LM_WINCH_TENSION) {
            tension = elastic = winch.value;
        } else if (length > unstretched && unstretched > 0) {
            // The damping's force is bounded by the stretch's: the wire cannot push, and as it snaps taut
            // its tension grows from zero instead of jumping by the damping's force at first contact (a
            // jump in the step's end loads that the host's Newton iterations could not straddle).
            elastic = winch.ea * (length - unstretched) / unstretched;
            const double viscous = winch.damping * rate / unstretched;
            dt_dl = winch.ea / unstretched;
            if (std::abs(viscous) < elastic) {
                tension = elastic + viscous;
                dt_drate = winch.damping / unstretched;
            } else {
                tension = viscous > 0 ? 2.0 * elastic : 0.0;
                dt_dl = viscous > 0 ? 2.0 * dt_dl : 0.0;
            }
        }
        out.winch_tension[w] = tension;
        out.winch_unstretched[w] = winch.mode == LM_WINCH_TENSION ? length : unstretched;
        out.winch_length[w] = length;
        out.winch_axial_stiffness[w] = dt_dl;
        out.winch_axial_damping[w] = dt_drate;
        for (std::size_t k = 0; k < m; ++k) {
            out.force[winch.path[k]] -= tension * gradient[k];
            out.nonpotential[winch.path[k]] -= (tension - elastic) * gradient[k];
        }
        for (Mat3& g : out.winch_geometric[w]) g *= tension;
    }
}

double System::seabed_height(const Vec3& p) const {
    return -env_.depth + env_.seabed_slope[0] * p.x() + env_.seabed_slope[1] * p.y();
}

// The seabed under a node of contact area d l: a spring-damper along the plane's normal (kbot, cbot per
// area), its onset smoothed over `soft` (a fraction of the line's resting penetration) so that
// touch-downs do not stall Newton's iterations, and Coulomb friction in the plane, across and along
// the line's tangent q, regularised as mu N tanh(|v| / v_slip) (a smooth stick-slip).
void System::add_seabed(const Vec3& x, const Vec3& v, const Vec3& q, double area, double soft, Vec3& force,
                        Vec3& nonpotential, Mat3& stiffness, Mat3& damping) const {
    const double below = (seabed_height(x) - x.z()) * normal_.z();  // distance under the plane
    if (!(soft > 0 || below > 0)) return;
    const double root = std::sqrt(below * below + soft * soft);
    // 0.5 (below + root), without cancelling far above the plane (as the energy's integral of it)
    const double depth = below >= 0 ? 0.5 * (below + root) : 0.5 * soft * soft / (root - below);
    const double slope = 0.5 * (1 + below / root);
    const double curvature = 0.5 * soft * soft / (root * root * root);  // d slope / d below
    const double vn = v.dot(normal_);
    const Mat3 nn = normal_ * normal_.transpose();
    const double normal_force = env_.seabed_stiffness * depth * area;
    force += (normal_force - env_.seabed_damping * slope * vn * area) * normal_;
    nonpotential -= env_.seabed_damping * slope * vn * area * normal_;
    // the damping's change with depth only while the sum stays a spring: rising fast out of the contact it
    // would outweigh the spring and leave the implicit step's Newton matrix indefinite (no descent)
    stiffness += std::max(0.0, env_.seabed_stiffness * slope - env_.seabed_damping * curvature * vn) * area * nn;
    damping += env_.seabed_damping * slope * area * nn;
    if (env_.friction[0] <= 0 && env_.friction[1] <= 0) return;
    const Vec3 in_plane = v - vn * normal_;
    const Vec3 tangent = q - q.dot(normal_) * normal_;  // the line's direction in the plane
    const Vec3 along_dir = tangent.norm() > 1e-9 ? Vec3(tangent.normalized()) : Vec3::Zero();
    const double along = in_plane.dot(along_dir);
    const Vec3 across = in_plane - along * along_dir;
    const double vs = env_.slip_velocity;
    // f = -mu N tanh(|u| / vs) u / |u| for u the in-plane velocity across (2-D) or along (1-D) the line;
    // df/du = -mu N [sech^2 / vs on u's direction, tanh(|u| / vs) / |u| across it, inside its space]
    const auto coulomb = [&](double mu, const Vec3& u, const Mat3& space) {
        if (mu <= 0) return;
        const double speed = u.norm(), ratio = speed / vs;
        const double scale = mu * normal_force;
        const double sech2 = 1.0 / (std::cosh(std::min(ratio, 30.0)) * std::cosh(std::min(ratio, 30.0)));
        if (speed < 1e-12 * vs) {
            damping += scale / vs * space;
            return;
        }
        const Vec3 e = u / speed;
        force -= scale * std::tanh(ratio) * e;
        nonpotential -= scale * std::tanh(ratio) * e;
        const Mat3 ee = e * e.transpose();
        damping += scale * (sech2 / vs * ee + std::tanh(ratio) / speed * (space - ee));
    };
    const Mat3 plane = Mat3::Identity() - nn, along_space = along_dir * along_dir.transpose();
    coulomb(env_.friction[0], across, plane - along_space);
    coulomb(env_.friction[1], along * along_dir, along_space);
}

void System::build_pattern() {
    // Which blocks of unknowns (u, w) the loads couple: the nodes themselves, the segments' ends, every
    // pair of points on a winch's wire. Each row's envelope reaches back to its first coupled block.
    const int n = 3 * unknown_count();
    std::vector<int> first(n);
    for (int r = 0; r < n; ++r) first[r] = 3 * (r / 3);
    const auto couple = [&](int ua, int ub) {
        if (ua < 0 || ub < 0) return;
        const int row = std::max(ua, ub), column = std::min(ua, ub);
        for (int i = 0; i < 3; ++i) first[3 * row + i] = std::min(first[3 * row + i], 3 * column);
    };
    for (const auto& [na, nb] : segments_) couple(unknown_[na], unknown_[nb]);
    for (const Winch& winch : winches_)
        for (int p : winch.path)
            for (int q : winch.path) couple(unknown_[p], unknown_[q]);
    envelope_.set_pattern(first);
    // Where each block's entries go: the lower triangle's into the envelope, the upper's (the same
    // numbers, J being symmetric) into a sink, so that the assembly need not tell them apart.
    const auto block = [&](int ua, int ub) {
        std::array<double*, 9> out{};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                const int r = 3 * ua + i, c = 3 * ub + j;
                out[3 * i + j] = r >= c ? &envelope_.at(r, c) : &upper_sink_;
            }
        return out;
    };
    diagonal_entries_.resize(unknown_count());
    for (int u = 0; u < unknown_count(); ++u) diagonal_entries_[u] = block(u, u);
    segment_entries_.assign(segments_.size(), {});
    for (std::size_t s = 0; s < segments_.size(); ++s) {  // a segment's block is symmetric: the lower one
        const int ua = unknown_[segments_[s].first], ub = unknown_[segments_[s].second];
        if (ua >= 0 && ub >= 0) segment_entries_[s] = block(std::max(ua, ub), std::min(ua, ub));
    }
    winch_entries_.assign(winches_.size(), {});
    for (std::size_t w = 0; w < winches_.size(); ++w) {
        const std::vector<int>& path = winches_[w].path;
        winch_entries_[w].assign(path.size() * path.size(), {});
        for (std::size_t a = 0; a < path.size(); ++a)
            for (std::size_t b = 0; b < path.size(); ++b) {
                const int ua = unknown_[path[a]], ub = unknown_[path[b]];
                if (ua >= 0 && ub >= 0) winch_entries_[w][a * path.size() + b] = block(ua, ub);
            }
    }
}

Mat3 System::winch_block(const Loads& loads, std::size_t w, std::size_t a, std::size_t b, double damping_weight,
                         double stiffness_weight) const {
    // K_ab = dT/dL g_a g_b^T + T d2L/dx_a dx_b, C_ab = dT/d(dL/dt) g_a g_b^T
    const std::vector<Vec3>& g = loads.winch_gradient[w];
    Mat3 block = (stiffness_weight * loads.winch_axial_stiffness[w] + damping_weight * loads.winch_axial_damping[w]) *
                 g[a] * g[b].transpose();
    const std::vector<Mat3>& geometric = loads.winch_geometric[w];
    if (a == b) {
        if (a > 0) block += stiffness_weight * geometric[a - 1];
        if (a < geometric.size()) block += stiffness_weight * geometric[a];
    } else if (b == a + 1) {
        block -= stiffness_weight * geometric[a];
    } else if (a == b + 1) {
        block -= stiffness_weight * geometric[b];
    }
    return block;
}

void System::factorize(const Loads& loads, double mass_weight, double damping_weight, double stiffness_weight,
                       bool taut) {
    envelope_.zero();
    for (int u = 0; u < unknown_count(); ++u) {
        const int n = unknown_nodes_[u];
        const Mat3 block =
            mass_weight * loads.mass[n] + damping_weight * loads.damping[n] + stiffness_weight * loads.stiffness[n];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) *diagonal_entries_[u][3 * i + j] += block(i, j);
    }
    for (std::size_t s = 0; s < segments_.size(); ++s) {
        Mat3 block = damping_weight * loads.segment_damping[s] + stiffness_weight * loads.segment_stiffness[s];
        if (taut) block += stiffness_weight * loads.segment_slack_stiffness[s];
        const int ua = unknown_[segments_[s].first], ub = unknown_[segments_[s].second];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                if (ua >= 0) *diagonal_entries_[ua][3 * i + j] += block(i, j);
                if (ub >= 0) *diagonal_entries_[ub][3 * i + j] += block(i, j);
                if (ua >= 0 && ub >= 0) *segment_entries_[s][3 * i + j] -= block(i, j);
            }
    }
    for (std::size_t w = 0; w < winches_.size(); ++w) {
        const std::size_t m = winches_[w].path.size();
        for (std::size_t a = 0; a < m; ++a)
            for (std::size_t b = 0; b < m; ++b) {
                const std::array<double*, 9>& entry = winch_entries_[w][a * m + b];
                if (!entry[0]) continue;
                const Mat3 block = winch_block(loads, w, a, b, damping_weight, stiffness_weight);
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < 3; ++j) *entry[3 * i + j] += block(i, j);
            }
    }
    if (!envelope_.factorize()) throw std::runtime_error("the iteration matrix is singular");
}

}  // namespace lumped
