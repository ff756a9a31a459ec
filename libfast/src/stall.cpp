#include "stall.hpp"

#include <algorithm>
#include <cmath>

namespace lf {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTableStep = 0.25 * kPi / 180.0;
constexpr double kMinSpeed = 1.0;             // m/s: below it the section is taken as static (AeroDyn's UA_u_min)
constexpr double kCutoutBlend = 5.0 * kPi / 180.0;  // static and dynamic blended over this much below the cut-out

double wrap(double a) { return a - 2.0 * kPi * std::floor((a + kPi) / (2.0 * kPi)); }

double decay(double x) { return std::exp(-x); }

// Kirchhoff's square-root separation point for a force coefficient c on the attached slope.
double kirchhoff_sqrt_f(double c, double slope, double alpha, double alpha0) {
    const double attached = slope * (alpha - alpha0);
    if (std::fabs(attached) < 1e-12) return 1.0;
    const double ratio = c / attached;
    return std::clamp(2.0 * std::sqrt(std::max(ratio, 0.0)) - 1.0, 0.0, 1.0);
}

// Once the separation point reaches zero on either side of alpha0 it stays there (deep stall), so
// that the post-stall table does not re-attach the flow.
void hold_zero_beyond_stall(std::vector<double> &f, size_t zero_lift) {
    for (size_t j = zero_lift + 1; j < f.size(); ++j)
        if (f[j - 1] == 0.0) f[j] = 0.0;
    for (size_t j = zero_lift; j-- > 0;)
        if (f[j + 1] == 0.0) f[j] = 0.0;
}

}  // namespace

DynamicStall::DynamicStall(const Polar &polar, const UnsteadyConstants &constants)
    : polar_(&polar), u_(constants), first_(-kPi), inv_step_(1.0 / kTableStep),
      ab_(constants.a1 * constants.b1 + constants.a2 * constants.b2), inv_t_p_(1.0 / constants.t_p),
      inv_t_f0_(1.0 / constants.t_f0), inv_t_v0_(1.0 / constants.t_v0), inv_t_vl_(1.0 / constants.t_vl),
      inv_cn_alpha_(1.0 / constants.cn_alpha), shedding_(2.0 / constants.st_sh) {
    const size_t n = static_cast<size_t>(std::lround(2.0 * kPi / kTableStep)) + 1;
    std::vector<double> sf(n), fl(n);
    for (size_t j = 0; j < n; ++j) {
        const double a = first_ + static_cast<double>(j) * kTableStep;
        const Coefficients k = polar(a);
        const double cn = k.cl * std::cos(a) + (k.cd - u_.cd0) * std::sin(a);
        sf[j] = kirchhoff_sqrt_f(cn, u_.cn_alpha, a, u_.alpha0);
        const double s = kirchhoff_sqrt_f(k.cl, u_.cn_alpha, a, u_.alpha0);
        fl[j] = s * s;
    }
    const size_t zero_lift = std::min(n - 1, static_cast<size_t>(std::lround((u_.alpha0 - first_) * inv_step_)));
    hold_zero_beyond_stall(sf, zero_lift);
    hold_zero_beyond_stall(fl, zero_lift);
    rows_.resize(n);
    for (size_t j = 0; j < n; ++j) {
        const double a = first_ + static_cast<double>(j) * kTableStep;
        const double cl = (*polar_)(a).cl, attached = u_.cn_alpha * (a - u_.alpha0);
        const double cl_fs = fl[j] < 1.0 ? (cl - attached * fl[j]) / (1.0 - fl[j]) : 0.5 * cl;
        rows_[j] = {sf[j], fl[j], cl_fs};
    }
}

DynamicStall::Row DynamicStall::row(double alpha) const {
    if (!std::isfinite(alpha)) return {std::nan(""), std::nan(""), std::nan("")};
    if (alpha < -kPi || alpha >= kPi) alpha = wrap(alpha);
    const double x = std::clamp((alpha - first_) * inv_step_, 0.0, static_cast<double>(rows_.size() - 1));
    const size_t i = std::min(static_cast<size_t>(x), rows_.size() - 2);
    const double f = x - static_cast<double>(i);
    const Row &a = rows_[i], &b = rows_[i + 1];
    return {a.sqrt_f + f * (b.sqrt_f - a.sqrt_f), a.f_l + f * (b.f_l - a.f_l), a.cl_fs + f * (b.cl_fs - a.cl_fs)};
}

Coefficients DynamicStall::start(StallState &s, double alpha) const {
    s = StallState{};
    s.started = true;
    s.alpha = alpha;
    s.cn_p = u_.cn_alpha * (alpha - u_.alpha0);
    const Row r = row(alpha);
    s.f_prime = r.sqrt_f * r.sqrt_f;
    s.c_v = s.cn_p * (1.0 - 0.25 * (1.0 + r.sqrt_f) * (1.0 + r.sqrt_f));
    s.fs = r.f_l;
    s.last = (*polar_)(alpha);
    return s.last;
}

Coefficients DynamicStall::step(StallState &s, int mode, const Angle &angle_of_attack, double speed, double chord,
                                double h, double speed_of_sound) const {
    const double alpha = angle_of_attack.value;
    if (!s.started || speed < kMinSpeed) return start(s, alpha);
    Coefficients k = mode == 6 ? oye(s, alpha, speed, chord, h)
                               : beddoes_leishman(s, angle_of_attack, speed, chord, h, speed_of_sound);
    // Beyond the cut-out the static polar holds, blended in over the last degrees before it.
    const double beyond = std::fabs(wrap(alpha)) - (u_.cutout - kCutoutBlend);
    if (beyond > 0.0) {
        const double w = beyond >= kCutoutBlend ? 0.0 : 0.5 * (1.0 + std::cos(kPi * beyond / kCutoutBlend));
        const Coefficients st = (*polar_)(alpha);
        k = {w * k.cl + (1.0 - w) * st.cl, w * k.cd + (1.0 - w) * st.cd, w * k.cm + (1.0 - w) * st.cm};
    }
    s.last = k;
    return k;
}

Coefficients DynamicStall::beddoes_leishman(StallState &s, const Angle &angle_of_attack, double speed, double chord,
                                            double h, double speed_of_sound) const {
    const double alpha_in = angle_of_attack.value;
    const UnsteadyConstants &u = u_;
    // The angle of attack through a first-order low-pass at the reduced frequency filter_cutoff (AeroDyn's
    // filtCutOff, v3 on): at f = k U / (pi c) Hz, so exp(-2 pi f h) = exp(-2 k U h / c).
    const double lp = decay(2.0 * u.filter_cutoff * speed * h / chord);
    const double alpha = lp * s.alpha + (1.0 - lp) * alpha_in;
    const double inv_h = 1.0 / h, inv_speed = 1.0 / speed, inv_chord = 1.0 / chord;  // the divisions, once
    const double mach = std::min(speed / speed_of_sound, 0.9), beta2 = 1.0 - mach * mach;
    const double ds = 2.0 * speed * h * inv_chord;  // semi-chords travelled
    const double dalpha = alpha - s.alpha;
    const double q = dalpha * inv_h * chord * inv_speed;
    const double dq = q - s.q;

    // Attached flow, circulatory: the effective angle lags through Wagner's two exponentials.
    // Each lag: state * e + increment * sqrt(e), e = exp(-rate), from the half-step factor.
    const double h1 = decay(0.5 * u.b1 * beta2 * ds), h2 = decay(0.5 * u.b2 * beta2 * ds);
    s.x1 = s.x1 * h1 * h1 + u.a1 * dalpha * h1;
    s.x2 = s.x2 * h2 * h2 + u.a2 * dalpha * h2;
    const double alpha_e = alpha - s.x1 - s.x2;
    const double cn_c = u.cn_alpha * (alpha_e - u.alpha0);

    // Impulsive (apparent-mass) loads of the angle-of-attack and pitch rates, decaying over the
    // acoustic time c / a.
    // K_alpha = 0.75 / den_alpha, K_q = 0.75 / den_q; the decays exp(-h / (K T_I)), T_I = c / a.
    const double compressible = kPi * beta2 * mach * mach * ab_;
    const double den_alpha = (1.0 - mach) + compressible, den_q = (1.0 - mach) + 2.0 * compressible;
    const double acoustic = 0.5 / 0.75 * h * speed_of_sound * inv_chord;  // h / (2 T_I) / 0.75
    const double ha = decay(acoustic * den_alpha), hq = decay(acoustic * den_q);
    s.d_alpha = s.d_alpha * ha * ha + (dalpha - s.dalpha) * inv_h * ha;
    s.d_q = s.d_q * hq * hq + (dq - s.dq) * inv_h * hq;
    const double ti_m = chord * inv_speed;  // T_I / M
    const double cn_i_alpha = 3.0 / den_alpha * ti_m * (dalpha * inv_h - s.d_alpha);  // 4 K_alpha T_I / M
    const double cn_i = cn_i_alpha - 0.75 / den_q * ti_m * (dq * inv_h - s.d_q);
    const double cn_p = cn_c + cn_i;

    // Trailing-edge separation: the pressure lag gives the angle the boundary layer responds to,
    // the separation point there lags again by the boundary-layer time.
    const double hp = decay(0.5 * ds * inv_t_p_);
    s.d_p = s.d_p * hp * hp + (cn_p - s.cn_p) * hp;
    const double cn_prime = cn_p - s.d_p;
    const double alpha_f = cn_prime * inv_cn_alpha_ + u.alpha0;
    const double sqrt_fp = row(alpha_f).sqrt_f;
    const double f_prime = sqrt_fp * sqrt_fp;

    // Leading-edge separation: a vortex forms once cn' passes the critical Cn1 (Cn2 below alpha0),
    // feeds lift while it crosses the chord (tau_v up to T_VL) and sheds at the Strouhal period;
    // after it has passed, the separation point and the vortex lift relax twice as fast.
    const bool separated = cn_prime > u.cn1 || cn_prime < u.cn2;
    if (separated) {
        s.tau_v += ds;
        const double previous_f = std::clamp(s.f_prime - s.d_f, 0.0, 1.0);
        if (s.tau_v > u.t_vl + (1.0 - previous_f) * shedding_) s.tau_v = 0.0;  // a new vortex
    } else {
        s.tau_v = 0.0;
    }
    const bool passed = separated && s.tau_v > u.t_vl;
    const double rate = passed ? ds : 0.5 * ds;  // half the time constants once the vortex has passed
    const double hf = decay(rate * inv_t_f0_);
    s.d_f = s.d_f * hf * hf + (f_prime - s.f_prime) * hf;
    const double sqrt_f2 = std::sqrt(std::clamp(f_prime - s.d_f, 0.0, 1.0));
    const double k_n = 0.25 * (1.0 + sqrt_f2) * (1.0 + sqrt_f2);
    const double c_v = cn_c * (1.0 - k_n);
    const double hv = decay(rate * inv_t_v0_);
    const bool feeding = separated && s.tau_v <= u.t_vl;
    s.cn_v = s.cn_v * hv * hv + (feeding ? (c_v - s.c_v) * hv : 0.0);

    // Kirchhoff's normal and chordwise forces of the lagged separation, as differences from the
    // static state at the effective angle, so that a steady section returns the table.
    const Coefficients st = (*polar_)(alpha_e);
    const double sqrt_fe = row(alpha_e).sqrt_f;
    const double k_ne = 0.25 * (1.0 + sqrt_fe) * (1.0 + sqrt_fe);
    const double attached = u.cn_alpha * (alpha_e - u.alpha0);
    const double dcn = attached * (k_n - k_ne) + cn_i + s.cn_v;  // beyond the static forces at alpha_e
    const double dcc = u.eta_e * attached * (alpha_e - u.alpha0) * (sqrt_f2 - sqrt_fe);
    const double x_cp =
        s.tau_v > 0.0 ? u.x_cp_bar * (1.0 - std::cos(kPi * std::min(s.tau_v * inv_t_vl_, 1.0))) : 0.0;
    const double cm = st.cm - 0.25 * cn_i_alpha - x_cp * s.cn_v;

    s.alpha = alpha;
    s.dalpha = dalpha;
    s.q = q;
    s.dq = dq;
    s.cn_p = cn_p;
    s.f_prime = f_prime;
    s.c_v = c_v;
    // Lift and drag on the flow direction: the static forces at alpha_e turned by the lag
    // delta = alpha - alpha_e (the induced drag of the lag), plus the increments on the chord axes.
    const Angle lag = turned(Angle{}, alpha_in - alpha_e);
    const double cd_ = lag.cos, sd_ = lag.sin, ca = angle_of_attack.cos, sa = angle_of_attack.sin;
    const double d = st.cd - u.cd0;
    return {st.cl * cd_ - d * sd_ + dcn * ca + dcc * sa, st.cl * sd_ + d * cd_ + dcn * sa - dcc * ca + u.cd0, cm};
}

Coefficients DynamicStall::oye(StallState &s, double alpha, double speed, double chord, double h) const {
    const Row r = row(alpha);
    const double t_f = u_.t_f0 * chord / (2.0 * speed);
    s.fs = r.f_l + (s.fs - r.f_l) * decay(h / t_f);
    // Lift between the attached and the fully separated curves, as the difference from the static
    // separation point so that a steady section returns the table.
    const Coefficients st = (*polar_)(alpha);
    const double attached = u_.cn_alpha * (alpha - u_.alpha0);
    return {st.cl + (s.fs - r.f_l) * (attached - r.cl_fs), st.cd, st.cm};
}

}  // namespace lf
