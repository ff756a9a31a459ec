#include "rotor.hpp"

#include <algorithm>
#include <cmath>

namespace lf {

const char *const kChannelNames[kChannelCount] = {
    "Azimuth",   "RotSpeed",  "BldPitch1", "BldPitch2", "BldPitch3", "Wind1VelX", "Wind1VelY", "Wind1VelZ",
    "RtAeroFxh", "RtAeroFyh", "RtAeroFzh", "RtAeroMxh", "RtAeroMyh", "RtAeroMzh", "RtAeroPwr", "RtAeroCp",
    "RtAeroCt",  "RtAeroCq",  "RtTSR",     "RtVAvgxh",  "RtSkew",    "RtArea",    "AeroFxi",   "AeroFyi",
    "AeroFzi",   "AeroMxi",   "AeroMyi",   "AeroMzi",   "BEMIter",   "GenSpeed",  "GenTq",     "GenPwr",    "DBEMTau1",
    "TwrBsFxt",  "TwrBsFyt",  "TwrBsFzt",  "TwrBsMxt",  "TwrBsMyt",  "TwrBsMzt",  "YawBrTDxp", "YawBrTDyp", "TTDspFA",
    "TTDspSS",   "OoPDefl1",  "IPDefl1",   "TipDxc1",   "TipDyc1",   "RootMxc1",  "RootMyc1",  "YawBrFxp",
    "YawBrFyp",  "YawBrFzp",  "YawBrMxp",  "YawBrMyp",  "YawBrMzp"};
const char *const kChannelUnits[kChannelCount] = {
    "deg", "rpm", "deg", "deg", "deg", "m/s", "m/s", "m/s", "N",   "N",   "N", "N-m", "N-m", "N-m", "W",
    "-",   "-",   "-",   "-",   "m/s", "deg", "m^2", "N",   "N",   "N",   "N-m", "N-m", "N-m", "-",
    "rpm", "kN-m", "kW", "s", "kN", "kN", "kN", "kN-m", "kN-m", "kN-m", "m", "m", "m", "m",
    "m", "m", "m", "m", "kN-m", "kN-m", "kN", "kN", "kN", "kN-m", "kN-m", "kN-m"};

namespace {
constexpr double kPi = 3.14159265358979323846;

// Diameter and drag coefficient at a height above the tower base, or false off the tower.
bool tower_section(const std::vector<TurbineModel::TowerNode> &tower, double h, double &diameter, double &cd) {
    if (tower.size() < 2 || h < tower.front().height || h > tower.back().height) return false;
    size_t i = 1;
    while (i + 1 < tower.size() && tower[i].height < h) ++i;
    const auto &a = tower[i - 1], &b = tower[i];
    const double f = (h - a.height) / (b.height - a.height);
    diameter = a.diameter + f * (b.diameter - a.diameter);
    cd = a.cd + f * (b.cd - a.cd);
    return true;
}

// The tower's influence on the wind at offset `d` from its axis `axis`, for the undisturbed wind `u`,
// around a cylinder of the given diameter and drag coefficient, as AeroDyn's: potential flow
// (TwrPotent 1), u_x = W (1 + (y^2 - x^2) / r^4), u_y = -2 W x y / r^4, and Powles's shadow
// (TwrShadow 1) downstream, u_x += -W cd / sqrt(r) cos^2(pi y / (2 sqrt(r))) for |y| < sqrt(r), at
// least -W / 2, none beyond 20 diameters of clearance; x downstream and y across, in tower radii, W
// the wind across the tower.
Vec3 tower_influence(const Vec3 &u, const Vec3 &axis, const Vec3 &d, double diameter, double cd, bool potential,
                     bool shadow) {
    const Vec3 along = u.dot(axis) * axis;
    const Vec3 across = u - along;
    const double speed = across.norm();
    if (speed < 1e-9) return u;
    const Vec3 ex = across / speed, ey = axis.cross(ex);
    const double r = 0.5 * diameter;
    const double x = d.dot(ex) / r, y = d.dot(ey) / r, rr = x * x + y * y;
    if (rr < 1.0) return along;  // inside the tower
    double ux = 1.0, uy = 0.0;
    if (potential) {
        ux -= (x * x - y * y) / (rr * rr);
        uy = -2.0 * x * y / (rr * rr);
    }
    const double root = std::sqrt(std::sqrt(rr));  // sqrt of the distance in radii
    if (shadow && x > 0.0 && std::fabs(y) < root && rr < 41.0 * 41.0) {
        const double c = std::cos(0.5 * kPi * y / root);
        ux += std::max(-cd / root * c * c, -0.5);
    }
    return along + speed * (ux * ex + uy * ey);
}
}  // namespace

// The section coefficients through dynamic stall (AeroDyn applies it after the BEM solve, which keeps
// the static polar): advanced by h, held at the last step's values for a re-evaluation (h = 0).
void Rotor::apply_dynamic_stall(const DynamicStall &stall, double chord, double h, Element &el) const {
    ElementSolution &s = el.solution;
    const Angle &theta = el.inflow.theta;
    const Angle alpha{s.alpha, s.sin_phi * theta.cos - s.cos_phi * theta.sin,
                      s.cos_phi * theta.cos + s.sin_phi * theta.sin};  // phi - theta
    const Coefficients k = !el.stall.started ? stall.start(el.stall, s.alpha)
                           : h > 0.0        ? stall.step(el.stall, model_.bem.ua_mode, alpha, s.w, chord, h,
                                                         model_.bem.speed_of_sound)
                                            : el.stall.last;
    s.cn = k.cl * s.cos_phi + k.cd * s.sin_phi;
    s.ct = k.cl * s.sin_phi - k.cd * s.cos_phi;
    s.cm = k.cm;
}

// An element's momentum balance, its induction filtered by the dynamic wake (Oye) and redistributed by
// the skewed wake (Pitt/Peters); sets its solution and returns the quasi-steady axial induction.
double Rotor::balance(Element &el, const Polar &polar, const Wake &wake, double downwind, long &iterations) const {
    const Induction ind =
        solve_induction(el.inflow, polar, model_.bem, have_guess_ ? &el.phi_guess : nullptr, el.slope);
    el.phi_guess = ind.phi;
    iterations += ind.evaluations;
    double a = ind.a, ap = ind.ap;
    if (wake.dbemt > 0) {
        const double vx = el.inflow.vx, vy = el.inflow.vy;
        const double qs[2] = {-a * vx, ap * vy};
        if (!wake.started) {
            for (int c = 0; c < 2; ++c) el.w_qs[c] = el.w_int[c] = el.w[c] = qs[c];
        } else if (wake.filter) {
            const double x = el.radius / swept_radius_;
            const double tau2 = (0.39 - 0.26 * x * x) * wake.tau1;
            const double d1 = wake.decay1, d2 = std::exp(-wake.h / tau2);
            for (int c = 0; c < 2; ++c) {
                const double input = qs[c] + 0.6 * wake.tau1 * (qs[c] - el.w_qs[c]) / wake.h;  // Wqs + k tau1 dWqs/dt
                el.w_int[c] = input + (el.w_int[c] - input) * d1;
                el.w[c] = el.w_int[c] + (el.w[c] - el.w_int[c]) * d2;
                el.w_qs[c] = qs[c];
            }
        }
        const bool flow = std::fabs(vx) > 1e-6 && std::fabs(vy) > 1e-6;
        if (flow) a = -el.w[0] / vx, ap = el.w[1] / vy;
        a = std::clamp(a, -1.0, 1.5), ap = std::clamp(ap, -1.0, 1.0);  // AeroDyn's induction limits
    }
    // Pitt/Peters: more induction on the downwind side of the disc, applied (as AeroDyn does) after
    // the dynamic-wake filter: the skewed wake's pattern is fixed in the disc, and the elements'
    // filters, turning through it, would wash it out.
    if (wake.skewed) {
        const double chi = (0.6 * a + 1.0) * wake.skew;  // beyond 90 deg its tan(chi / 2) stays at 1, as AeroDyn's
        const double tan_half = std::fabs(chi) > 0.5 * kPi ? std::copysign(1.0, chi) : std::tan(0.5 * chi);
        a *= 1.0 + model_.bem.skew_factor * el.radius / swept_radius_ * tan_half * downwind;
    }
    el.solution = a == ind.a && ap == ind.ap ? element_solution(el.inflow, polar, ind)
                                             : solution_for_induction(el.inflow, polar, a, ap);
    return ind.a;
}

Rotor::Rotor(const TurbineModel &model) : model_(model) {
    polars_.reserve(model.airfoils.size());
    for (const auto &table : model.airfoils) polars_.emplace_back(table);
    std::vector<int> stall_of_polar(model.airfoils.size(), -1);
    for (size_t i = 0; model.bem.ua_mode != 0 && i < model.airfoils.size(); ++i)
        if (model.airfoils[i].has_unsteady) {
            stall_of_polar[i] = static_cast<int>(stall_.size());
            stall_.emplace_back(polars_[i], model.airfoils[i].unsteady);
        }

    const double b = model.num_blades;
    const auto &mn = model.nodes;
    const size_t n = mn.size();
    const bool curved = model.bem.curvature;
    // As AeroDyn's blade mesh: element lengths and the loss functions' distances along the (prebent,
    // swept) line of aerodynamic centres, from the hub centre.
    std::vector<double> along(n, model.hub_radius);
    for (size_t j = 1; j < n; ++j) {
        const Vec3 d(mn[j].span - mn[j - 1].span, curved ? mn[j].curve_ac - mn[j - 1].curve_ac : 0.0,
                     curved ? mn[j].sweep_ac - mn[j - 1].sweep_ac : 0.0);
        along[j] = along[j - 1] + d.norm();
    }
    const double tip = along[n - 1], hub = model.hub_radius;
    nodes_.resize(n);
    for (size_t j = 0; j < n; ++j) {
        Node &nd = nodes_[j];
        nd.radius = model.hub_radius + mn[j].span;
        nd.curve = curved ? mn[j].curve_ac : 0.0;
        nd.sweep = curved ? mn[j].sweep_ac : 0.0;
        nd.cos_k = curved ? std::cos(mn[j].curve_ang) : 1.0;
        nd.sin_k = curved ? std::sin(mn[j].curve_ang) : 0.0;
        nd.twist = angle(mn[j].twist);
        nd.chord = mn[j].chord;
        const double left = j > 0 ? along[j] - along[j - 1] : 0.0;
        const double right = j + 1 < n ? along[j + 1] - along[j] : 0.0;
        nd.weight = 0.5 * (left + right);
        const double z = along[j];
        nd.tip_const = model.bem.tip_loss ? std::max(0.0, b * (tip - z) / (2.0 * z)) : -1.0;
        nd.hub_const = model.bem.hub_loss && hub > 0.0 ? std::max(0.0, b * (z - hub) / (2.0 * hub)) : -1.0;
        // Where a loss factor is zero (the tip node, a root node at the hub radius) AeroDyn takes no
        // momentum balance: it holds a = 1, a' = 0 there, and neither the dynamic wake nor the skewed
        // wake touches them.
        nd.fixed = nd.tip_const == 0.0 || nd.hub_const == 0.0;
        nd.polar = mn[j].airfoil;
        const double fraction = nd.radius / model.tip_radius;
        const bool in_range = fraction >= model.bem.ua_start_rad && fraction <= model.bem.ua_end_rad;
        nd.stall = in_range ? stall_of_polar[nd.polar] : -1;
    }
    // DBEMT's disk-averaged induction, as AeroDyn (v4 on) forms it (BEMT.f90, BEMT_SetParameters): a
    // triweight kernel about 0.7 of the largest radius (undeflected, projected on the rotor plane), 0.1 of
    // it wide, over the nodes, summed to one over the rotor.
    std::vector<double> projected(n);
    const double cone_c = std::cos(model.precone), cone_s = std::sin(model.precone);
    for (size_t j = 0; j < n; ++j)
        projected[j] = std::hypot(nodes_[j].radius * cone_c - nodes_[j].curve * cone_s, nodes_[j].sweep);
    const double largest = *std::max_element(projected.begin(), projected.end());
    double kernel_sum = 0.0;
    for (size_t j = 0; j < n; ++j) {
        const double u = std::clamp((projected[j] / largest - 0.7) / 0.1, -1.0, 1.0), v = 1.0 - u * u;
        nodes_[j].disk_weight = 35.0 / 32.0 * v * v * v;
        kernel_sum += nodes_[j].disk_weight;
    }
    for (Node &nd : nodes_) nd.disk_weight /= kernel_sum * b;
    elements_.resize(n * static_cast<size_t>(model.num_blades));
    tower_forces_.assign(model.tower.size(), Vec3::Zero());

    const double ct = std::cos(model.shaft_tilt), st = std::sin(model.shaft_tilt);
    shaft_axis_ = Vec3(ct, 0.0, st);
    hub_ = Vec3(0.0, 0.0, model.tower_length + model.twr2shft) + model.overhang * shaft_axis_;

}

void Rotor::evaluate(const Kinematics &base, const SteadyWind &wind, double time, double h, const RotorInputs &in,
                     double *loads, double *ch, const Tower *tower, Blades *structure) {
    const SteadyWind::Instant now = wind.instant(time);
    const Mat3 &rot = base.orientation;
    // On a flexible tower the nacelle turns with the top slope and moves with the top.
    const bool flex = tower != nullptr && tower->active();
    Mat3 nacelle = rot;
    Vec3 top = Vec3::Zero(), top_velocity = Vec3::Zero(), top_spin = Vec3::Zero();
    if (flex) {
        const Vec3 theta = tower->top_rotation();
        const double angle = theta.norm();
        if (angle > 0.0) nacelle = rot * Eigen::AngleAxisd(angle, theta / angle).toRotationMatrix();
        top = base.position + rot * (Vec3(0.0, 0.0, tower->length()) + tower->top_displacement());
        top_velocity = rot * tower->top_velocity();
        top_spin = rot * tower->top_angular_velocity();
    }
    const Vec3 xs = nacelle * shaft_axis_;
    const Vec3 ys = nacelle * Vec3(0.0, 1.0, 0.0);
    const Vec3 zs = xs.cross(ys);
    const Vec3 hub = flex ? Vec3(top + nacelle * (hub_ - Vec3(0.0, 0.0, tower->length()))) : Vec3(base.position + rot * hub_);
    const Vec3 tower_axis = rot.col(2);
    const Vec3 spin = in.omega * xs;
    const double cc = std::cos(model_.precone), sc = std::sin(model_.precone);
    const int blades = model_.num_blades;
    const size_t n = nodes_.size();
    const bool elastic = structure != nullptr && structure->active();
    Blades::Frame frame;  // the blades' frames: the hub's motion with the spin about the shaft
    if (structure) {
        const Vec3 r = hub - base.position, w = base.angular_velocity;
        frame.angular_velocity = w + top_spin + spin;
        frame.angular_acceleration = base.angular_acceleration + (w + top_spin).cross(spin);
        // The tower top's elastic acceleration is not in the frame: the blades and the tower are
        // solved together with it (structure.hpp).
        frame.acceleration = base.acceleration + base.angular_acceleration.cross(r) + w.cross(w.cross(r));
        frame.apex = hub;
    }

    // Pass 1: element positions, frames and relative inflow.
    Vec3 v_sum = Vec3::Zero();
    for (int k = 0; k < blades; ++k) {
        const double psi = in.azimuth + 2.0 * kPi * k / blades;
        const Vec3 radial = std::cos(psi) * zs - std::sin(psi) * ys;
        const Vec3 et = xs.cross(radial);
        const Vec3 ez0 = cc * radial + sc * xs;
        const Vec3 en0 = cc * xs - sc * radial;
        const Angle pitch = angle(in.pitch[k]);
        if (structure) {
            const double cp = pitch.cos, sp = pitch.sin;
            frame.axes.col(0) = cp * en0 + sp * et;
            frame.axes.col(1) = sp * en0 - cp * et;
            frame.axes.col(2) = ez0;
            frame.out_of_plane = en0;
            frame.in_plane = -et;
            structure->set_frame(k, frame);
        }
        for (size_t j = 0; j < n; ++j) {
            const Node &nd = nodes_[j];
            Element &el = elements_[k * n + j];
            Vec3 arm = nd.radius * ez0 + nd.curve * en0 - nd.sweep * et;
            if (elastic) arm += structure->displacement(k, static_cast<int>(j));
            el.position = hub + arm;
            el.radius = (arm - arm.dot(xs) * xs).norm();
            Vec3 v_struct =
                base.velocity + base.angular_velocity.cross(el.position - base.position) + spin.cross(arm);
            if (flex) v_struct += top_velocity + top_spin.cross(el.position - top);
            el.normal = nd.cos_k * en0 - nd.sin_k * ez0;
            if (elastic) {  // the node's deflection rate, and its normal turned by the out-of-plane slope b
                v_struct += structure->velocity(k, static_cast<int>(j));
                const double b = structure->slope(k, static_cast<int>(j)).dot(en0), b2 = b * b;
                const double cb = 1.0 - b2 * (0.5 - b2 / 24.0), sb = b * (1.0 - b2 * (1.0 / 6.0 - b2 / 120.0));
                el.normal = (nd.cos_k * cb - nd.sin_k * sb) * en0 - (nd.sin_k * cb + nd.cos_k * sb) * ez0;
            }
            el.tangential = et;
            Vec3 u = wind.at(el.position, now);
            if (model_.bem.tower_potential || model_.bem.tower_shadow) {
                Vec3 offset = el.position - base.position;
                const double height = offset.dot(tower_axis);
                double diameter = 0.0, cd = 0.0;
                if (tower_section(model_.tower, height, diameter, cd)) {
                    if (flex) offset -= rot * tower->displacement(height);  // from the deflected tower axis
                    u = tower_influence(u, tower_axis, offset - height * tower_axis, diameter, cd,
                                        model_.bem.tower_potential, model_.bem.tower_shadow);
                }
            }
            const Vec3 v_rel = u - v_struct;
            v_sum += v_rel;  // the rotor averages (RtVAvgxh, skew, tau1) see the tower, as AeroDyn's
            el.inflow.vx = v_rel.dot(el.normal);
            el.inflow.vy = -v_rel.dot(et);
            const Angle &twist = nd.twist;
            el.inflow.theta = {twist.value + pitch.value, twist.sin * pitch.cos + twist.cos * pitch.sin,
                               twist.cos * pitch.cos - twist.sin * pitch.sin};
            el.inflow.solidity = blades * nd.chord / (2.0 * kPi * el.radius);
            el.inflow.tip_const = nd.tip_const;
            el.inflow.hub_const = nd.hub_const;
        }
    }
    swept_radius_ = 0.0;
    for (const Element &el : elements_) swept_radius_ = std::max(swept_radius_, el.radius);
    const Vec3 v_avg = v_sum / static_cast<double>(blades * n);
    const double v_axial = v_avg.dot(xs);
    const Vec3 v_plane = v_avg - v_axial * xs;
    const double skew = std::atan2(v_plane.norm(), v_axial);
    const bool skewed = model_.bem.skew_model && v_plane.norm() > 1e-9 && std::fabs(v_axial) > 1e-9;
    const Vec3 skew_dir = skewed ? Vec3(v_plane.normalized()) : Vec3::Zero();

    // Dynamic BEM (Oye's two-time-constant filter, as AeroDyn's DBEMT): tau1 from the disk-averaged
    // induction (disk_weight) and inflow over the swept radius (mode 2; as AeroDyn, the inflow at least
    // 0.1 m/s and tau1 at most 100 s) or given (mode 1), tau2 = (0.39 - 0.26 (r/R)^2) tau1, k = 0.6.
    const int dbemt = model_.bem.dbemt_mode;
    double tau1 = model_.bem.tau1_const;
    if (dbemt == 2)
        tau1 = std::min(1.1 / (1.0 - 1.3 * std::min(mean_induction_, 0.5)) * swept_radius_ / std::max(v_axial, 0.1),
                        100.0);
    const bool filter = dbemt > 0 && dbemt_started_ && h > 0.0 && tau1 > 0.0;
    const Wake wake{dbemt, dbemt_started_, filter, tau1, h, filter ? std::exp(-h / tau1) : 0.0, skewed, skew};
    double induction_sum = 0.0;

    // Pass 2: BEM per element, loads integrated along the span.
    const double rho = model_.air_density;
    Vec3 force = Vec3::Zero(), moment = Vec3::Zero();
    long iterations = 0;
    for (int k = 0; k < blades; ++k) {
        const double psi = in.azimuth + 2.0 * kPi * k / blades;
        const Vec3 radial = std::cos(psi) * zs - std::sin(psi) * ys;
        const double downwind = skewed ? radial.dot(skew_dir) : 0.0;
        for (size_t j = 0; j < n; ++j) {
            const Node &nd = nodes_[j];
            Element &el = elements_[k * n + j];
            const Polar &polar = polars_[nd.polar];
            if (nd.fixed) {
                induction_sum += nd.disk_weight;
                el.solution = solution_for_induction(el.inflow, polar, 1.0, 0.0);
            } else {
                induction_sum += nd.disk_weight * balance(el, polar, wake, downwind, iterations);
            }
            if (nd.stall >= 0) apply_dynamic_stall(stall_[nd.stall], nd.chord, h, el);
            const ElementSolution &s = el.solution;
            const double q = 0.5 * rho * s.w * s.w * nd.chord * nd.weight;
            const Vec3 f = q * (s.cn * el.normal + s.ct * el.tangential);
            // the pitching moment, nose up about the element's span axis (normal x chord towards the
            // trailing edge): the coned and bent blade turns a part of it into shaft torque
            const Vec3 m = (q * nd.chord * s.cm) * el.tangential.cross(el.normal);
            force += f;
            moment += (el.position - base.position).cross(f) + m;
            if (structure) structure->add_node_load(k, static_cast<int>(j), el.position, f, m);
        }
    }
    // Tower drag (AeroDyn's TwrAero) on the rigid tower, trapezoidal between the tower nodes.
    Vec3 tower_force = Vec3::Zero(), tower_moment = Vec3::Zero();
    if (model_.bem.tower_drag) {
        const auto &tw = model_.tower;
        for (size_t i = 0; i < tw.size(); ++i) {
            const double below = i > 0 ? tw[i].height - tw[i - 1].height : 0.0;
            const double above = i + 1 < tw.size() ? tw[i + 1].height - tw[i].height : 0.0;
            Vec3 arm = tw[i].height * tower_axis;
            Vec3 v_node = base.velocity + base.angular_velocity.cross(arm);
            if (flex) {
                arm += rot * tower->displacement(tw[i].height);
                v_node = base.velocity + base.angular_velocity.cross(arm) + rot * tower->velocity(tw[i].height);
            }
            const Vec3 v = wind.at(base.position + arm, now) - v_node;
            const Vec3 across = v - v.dot(tower_axis) * tower_axis;
            const Vec3 f = 0.5 * rho * tw[i].cd * tw[i].diameter * across.norm() * across * 0.5 * (below + above);
            tower_forces_[i] = f;
            tower_force += f;
            tower_moment += arm.cross(f);
        }
    }
    have_guess_ = true;
    dbemt_started_ = dbemt > 0;
    mean_induction_ = induction_sum;

    rotor_force_ = force;
    rotor_moment_ = moment;
    for (int i = 0; i < 3; ++i) {
        loads[i] = force[i] + tower_force[i];
        loads[3 + i] = moment[i] + tower_moment[i];
    }
    const Vec3 m_hub = moment - (hub - base.position).cross(force);
    const Vec3 zh = std::cos(in.azimuth) * zs - std::sin(in.azimuth) * ys;
    const Vec3 yh = zh.cross(xs);
    hub_wind_ = wind.at(hub, now);
    const Vec3 sampled = has_probe_ ? wind.at(probe_, now) : hub_wind_;
    const double area = kPi * swept_radius_ * swept_radius_;
    const double qa = 0.5 * rho * area * v_axial * v_axial;
    const double power = m_hub.dot(xs) * in.omega;

    double az = std::fmod(in.azimuth, 2.0 * kPi);
    if (az < 0) az += 2.0 * kPi;
    ch[kAzimuth] = az * 180.0 / kPi;
    ch[kRotSpeed] = in.omega * 30.0 / kPi;
    for (int k = 0; k < 3; ++k) ch[kBldPitch1 + k] = k < blades ? in.pitch[k] * 180.0 / kPi : 0.0;
    ch[kWind1VelX] = sampled.x();
    ch[kWind1VelY] = sampled.y();
    ch[kWind1VelZ] = sampled.z();
    ch[kRtAeroFxh] = force.dot(xs);
    ch[kRtAeroFyh] = force.dot(yh);
    ch[kRtAeroFzh] = force.dot(zh);
    ch[kRtAeroMxh] = m_hub.dot(xs);
    ch[kRtAeroMyh] = m_hub.dot(yh);
    ch[kRtAeroMzh] = m_hub.dot(zh);
    ch[kRtAeroPwr] = power;
    const bool flow = std::fabs(v_axial) > 1e-6;
    ch[kRtAeroCp] = flow ? power / (qa * v_axial) : 0.0;
    ch[kRtAeroCt] = flow ? force.dot(xs) / qa : 0.0;
    ch[kRtAeroCq] = flow ? m_hub.dot(xs) / (qa * swept_radius_) : 0.0;
    ch[kRtTSR] = flow ? in.omega * swept_radius_ / v_axial : 0.0;
    ch[kRtVAvgxh] = v_axial;
    ch[kRtSkew] = skew * 180.0 / kPi;
    ch[kRtArea] = area;
    for (int i = 0; i < 6; ++i) ch[kAeroFxi + i] = loads[i];
    ch[kBEMIter] = static_cast<double>(iterations) / static_cast<double>(blades * n);
    ch[kDBEMTau1] = dbemt > 0 ? tau1 : 0.0;
}

}  // namespace lf
