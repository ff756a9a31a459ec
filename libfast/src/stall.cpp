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

// AeroDyn's chordwise separation point (FLookup): the one that returns the tabulated chord force
// Cc = C_nalpha (alpha - alpha0) tan(alpha) (sqrt(f_c) - 0.2), square root, limited to 1.2. The 0.2
// (Gonzalez's offset) lets a negative chord force come out of a square root.
double chordwise_sqrt_f(const Coefficients &k, double slope, double alpha, double alpha0, double cd0) {
    constexpr double kOffset = 0.2;
    const double s = std::sin(alpha), c = std::cos(alpha);
    const double denominator = slope * (alpha - alpha0) * s;
    if (std::fabs(alpha) < 1e-6 || std::fabs(alpha - alpha0) < 1e-6 || denominator == 0.0) return 1.0 + kOffset;
    const double cc = k.cl * s - (k.cd - cd0) * c;
    return std::min(1.0 + kOffset, std::fabs(cc * c / denominator + kOffset));
}

}  // namespace

DynamicStall::DynamicStall(const Polar &polar, const UnsteadyConstants &constants)
    : polar_(&polar), u_(constants), first_(-kPi), inv_step_(1.0 / kTableStep),
      ab_(constants.a1 * constants.b1 + constants.a2 * constants.b2), inv_t_p_(1.0 / constants.t_p),
      inv_t_f0_(1.0 / constants.t_f0), inv_t_v0_(1.0 / constants.t_v0), inv_t_vl_(1.0 / constants.t_vl),
      inv_cn_alpha_(1.0 / constants.cn_alpha), shedding_(2.0 / constants.st_sh) {
    const size_t n = static_cast<size_t>(std::lround(2.0 * kPi / kTableStep)) + 1;
    std::vector<double> sf(n), fl(n), sfc(n), cn(n);
    for (size_t j = 0; j < n; ++j) {
        const double a = first_ + static_cast<double>(j) * kTableStep;
        const Coefficients k = polar(a);
        cn[j] = k.cl * std::cos(a) + (k.cd - u_.cd0) * std::sin(a);
        sf[j] = kirchhoff_sqrt_f(cn[j], u_.cn_alpha, a, u_.alpha0);
        const double s = kirchhoff_sqrt_f(k.cl, u_.cn_alpha, a, u_.alpha0);
        fl[j] = s * s;
        sfc[j] = chordwise_sqrt_f(k, u_.cn_alpha, a, u_.alpha0, u_.cd0);
    }
    const size_t zero_lift = std::min(n - 1, static_cast<size_t>(std::lround((u_.alpha0 - first_) * inv_step_)));
    hold_zero_beyond_stall(sf, zero_lift);
    hold_zero_beyond_stall(fl, zero_lift);
    rows_.resize(n);
    for (size_t j = 0; j < n; ++j) {
        const double a = first_ + static_cast<double>(j) * kTableStep;
        const double cl = (*polar_)(a).cl, attached = u_.cn_alpha * (a - u_.alpha0);
        const double cl_fs = fl[j] < 1.0 ? (cl - attached * fl[j]) / (1.0 - fl[j]) : 0.5 * cl;
        // AeroDyn's fully separated normal force: zero where the flow is attached (f = 1).
        const double f = sf[j] * sf[j];
        const double cn_fs = f < 1.0 ? (cn[j] - attached * f) / (1.0 - f) : 0.0;
        rows_[j] = {sf[j], fl[j], cl_fs, sfc[j], cn_fs};
    }
}

DynamicStall::Row DynamicStall::row(double alpha) const {
    if (!std::isfinite(alpha)) return {std::nan(""), std::nan(""), std::nan(""), std::nan(""), std::nan("")};
    if (alpha < -kPi || alpha >= kPi) alpha = wrap(alpha);
    const double x = std::clamp((alpha - first_) * inv_step_, 0.0, static_cast<double>(rows_.size() - 1));
    const size_t i = std::min(static_cast<size_t>(x), rows_.size() - 2);
    const double f = x - static_cast<double>(i);
    const Row &a = rows_[i], &b = rows_[i + 1];
    return {a.sqrt_f + f * (b.sqrt_f - a.sqrt_f), a.f_l + f * (b.f_l - a.f_l), a.cl_fs + f * (b.cl_fs - a.cl_fs),
            a.sqrt_f_c + f * (b.sqrt_f_c - a.sqrt_f_c), a.cn_fs + f * (b.cn_fs - a.cn_fs)};
}

Coefficients DynamicStall::start(StallState &s, double alpha) const {
    s = StallState{};
    s.started = true;
    s.alpha = alpha;
    s.cn_p = u_.cn_alpha * (alpha - u_.alpha0);
    const Row r = row(alpha);
    s.f_prime = s.f_pp = r.sqrt_f * r.sqrt_f;
    s.f_prime_c = r.sqrt_f_c * r.sqrt_f_c;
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
    const double beyond = std::fabs(alpha < -kPi || alpha >= kPi ? wrap(alpha) : alpha) - (u_.cutout - kCutoutBlend);
    if (beyond > 0.0) {
        const double w = beyond >= kCutoutBlend ? 0.0 : 0.5 * (1.0 + std::cos(kPi * beyond / kCutoutBlend));
        const Coefficients st = (*polar_)(alpha);
        k = {w * k.cl + (1.0 - w) * st.cl, w * k.cd + (1.0 - w) * st.cd, w * k.cm + (1.0 - w) * st.cm};
    }
    s.last = k;
    return k;
}

// AeroDyn's UA_Mod 3 (its theory manual's equations; FLookup = True, so eta_e = 1). Each lag is a
// deficiency function: state * e + increment * sqrt(e), e = exp(-rate), from the half-step factor.
Coefficients DynamicStall::beddoes_leishman(StallState &s, const Angle &angle_of_attack, double speed, double chord,
                                            double h, double speed_of_sound) const {
    const double alpha_in = angle_of_attack.value;
    const UnsteadyConstants &u = u_;
    const double inv_h = 1.0 / h, inv_speed = 1.0 / speed, inv_chord = 1.0 / chord;  // the divisions, once
    const double mach = std::min(speed / speed_of_sound, 0.9), beta2 = 1.0 - mach * mach, beta = std::sqrt(beta2);
    const double ds = 2.0 * speed * h * inv_chord;  // semi-chords travelled

    // The angle of attack, the pitch rate q = alpha' c / U and its rate through one first-order low-pass
    // at the reduced frequency filter_cutoff (AeroDyn's filtCutOff): exp(-2 pi f h), f = k U / (pi c).
    const double lp = decay(2.0 * u.filter_cutoff * speed * h * inv_chord);
    const double alpha = lp * s.alpha + (1.0 - lp) * alpha_in;
    const double dalpha = alpha - s.alpha;
    const double q = dalpha * inv_h * chord * inv_speed;
    const double q_f = lp * s.q_f + (1.0 - lp) * q;
    const double k_alpha_f = q_f * speed * inv_chord;
    const double k_q_f = lp * s.k_q_f + (1.0 - lp) * (q - s.q) * inv_h;

    // Attached flow, circulatory: the effective angle lags through Wagner's two exponentials.
    const double h1 = decay(0.5 * u.b1 * beta2 * ds), h2 = decay(0.5 * u.b2 * beta2 * ds);
    s.x1 = s.x1 * h1 * h1 + u.a1 * dalpha * h1;
    s.x2 = s.x2 * h2 * h2 + u.a2 * dalpha * h2;
    const double alpha_e = alpha - u.alpha0 - s.x1 - s.x2;  // from the zero-lift angle
    const double cn_c = u.cn_alpha * alpha_e;

    // Impulsive (apparent-mass) loads of the angle-of-attack and pitch rates, over the acoustic time
    // T_I = c / a: T_alpha = 0.75 k_alpha T_I, T_q = 0.75 k_q T_I.
    const double compressible = u.cn_alpha * mach * mach * beta * ab_;
    const double k_alpha = 1.0 / ((1.0 - mach) + 0.5 * compressible), k_q = 1.0 / ((1.0 - mach) + compressible);
    const double acoustic = 0.5 / 0.75 * h * speed_of_sound * inv_chord;  // h / (2 T_I) / 0.75
    const double ha = decay(acoustic / k_alpha), hq = decay(acoustic / k_q);
    s.k_alpha_lag = s.k_alpha_lag * ha * ha + (k_alpha_f - s.k_alpha_f) * ha;
    s.k_q_lag = s.k_q_lag * hq * hq + (k_q_f - s.k_q_f) * hq;
    const double ti_m = chord * inv_speed;                                           // T_I / M
    const double cn_i_alpha = 3.0 * k_alpha * ti_m * (k_alpha_f - s.k_alpha_lag);   // 4 T_alpha / M
    const double cn_i = cn_i_alpha - 0.75 * k_q * ti_m * (k_q_f - s.k_q_lag);
    const double cn_p = cn_c + cn_i;

    // Trailing-edge separation: the pressure lag gives the angle the boundary layer responds to, the
    // separation points there (normal and chordwise) lag again by the boundary-layer time T_f0 / sigma1.
    const double hp = decay(0.5 * ds * inv_t_p_);
    s.d_p = s.d_p * hp * hp + (cn_p - s.cn_p) * hp;
    const double cn_prime = cn_p - s.d_p;
    const double alpha_f = cn_prime * inv_cn_alpha_ + u.alpha0;
    const Row rf = row(alpha_f);
    const double f_prime = rf.sqrt_f * rf.sqrt_f, f_prime_c = rf.sqrt_f_c * rf.sqrt_f_c;
    const double hc = decay(0.5 * ds * inv_t_f0_);  // the chordwise lag keeps T_f0
    const double hf = s.sigma1 == 1.0 ? hc : decay(0.5 * s.sigma1 * ds * inv_t_f0_);
    s.d_f = s.d_f * hf * hf + (f_prime - s.f_prime) * hf;
    s.d_f_c = s.d_f_c * hc * hc + (f_prime_c - s.f_prime_c) * hc;
    const double f_pp = std::clamp(f_prime - s.d_f, 0.0, 1.0);
    const double sqrt_f_pp = std::sqrt(f_pp), sqrt_f_pp_c = std::sqrt(std::max(f_prime_c - s.d_f_c, 0.0));

    // Leading-edge vortex: fed by the lift the separation takes away, decaying over T_V0 / sigma3; once
    // it is past the trailing edge and the angle still grows away from alpha0, no longer fed.
    const double c_v = cn_c * (1.0 - 0.25 * (1.0 + sqrt_f_pp) * (1.0 + sqrt_f_pp));
    const double hv = decay(0.5 * s.sigma3 * ds * inv_t_v0_);
    const double away = k_alpha_f * (alpha - u.alpha0);  // > 0: the angle moves away from alpha0
    const double fed = s.tau_v > u.t_vl && away > 0.0 ? 0.0 : (c_v - s.c_v) * hv;
    s.cn_v = std::max(s.cn_v * hv * hv + fed, 0.0);

    // The normal and chordwise forces as differences from the static state at the effective angle
    // (so that a steady section returns the table): AeroDyn's Cn_FS = Cn_nc + C_nalpha alpha_e f'' +
    // Cn_fs (1 - f''), and Cc_FS = C_nalpha alpha_e tan(alpha_e + alpha0) (sqrt(f''_c) - 0.2), plus the
    // vortex's share in both.
    const Angle effective = turned(angle_of_attack, alpha_e + u.alpha0 - alpha_in);
    const Coefficients st = (*polar_)(effective.value);
    const Row re = row(effective.value);
    const double d = st.cd - u.cd0;
    const double cn_st = st.cl * effective.cos + d * effective.sin, cc_st = st.cl * effective.sin - d * effective.cos;
    const double tan_e = std::fabs(effective.cos) > 1e-6 ? effective.sin / effective.cos : 0.0;
    const double vortex = s.tau_v > 0.0 ? s.cn_v : 0.0;
    const double cn = cn_st + cn_i + (cn_c - re.cn_fs) * (f_pp - re.sqrt_f * re.sqrt_f) + vortex;
    const double cc =
        cc_st + cn_c * tan_e * (sqrt_f_pp_c - re.sqrt_f_c) + s.cn_v * alpha_e * (1.0 - s.tau_v * inv_t_vl_);
    const double x_cp =
        s.tau_v > 0.0 ? u.x_cp_bar * (1.0 - std::cos(kPi * std::min(s.tau_v * inv_t_vl_, 1.0))) : 0.0;
    const double cm = st.cm - 0.25 * cn_i_alpha - x_cp * vortex;

    // The flow's state for the next step (AeroDyn's UA_UpdateDiscOtherState): separating or
    // reattaching, the vortex over the chord or past it, moving towards alpha0 or away.
    const bool leading_edge = cn_prime > u.cn1 || cn_prime < u.cn2;
    const bool separating = f_pp < s.f_pp;
    const bool over_chord = s.tau_v > 0.0 && s.tau_v <= u.t_vl;
    if (separating) {
        s.sigma1 = away < 0.0 ? 2.0 : !leading_edge ? 1.0 : s.f_pp <= 0.7 ? 2.0 : 1.75;
    } else {
        s.sigma1 = away > 0.0 ? 0.75 : over_chord ? 0.25 : !leading_edge ? 0.5 : 1.0;
    }
    if (s.tau_v >= u.t_vl && s.tau_v <= 2.0 * u.t_vl) {
        s.sigma3 = separating ? 3.0 : 4.0;
    } else if (over_chord) {
        s.sigma3 = away < 0.0 ? 2.0 : 1.0;
    } else {
        s.sigma3 = away < 0.0 ? 4.0 : 1.0;
    }
    if (!separating && k_q_f * (alpha - u.alpha0) < 0.0) s.sigma3 = 1.0;
    if (s.tau_v > 0.0 || leading_edge) s.tau_v += ds;
    if (separating && s.tau_v >= u.t_vl + (1.0 - f_pp) * shedding_) s.tau_v = 0.0;  // shed: a new vortex may form

    s.alpha = alpha;
    s.q = q;
    s.q_f = q_f;
    s.k_alpha_f = k_alpha_f;
    s.k_q_f = k_q_f;
    s.cn_p = cn_p;
    s.f_prime = f_prime;
    s.f_prime_c = f_prime_c;
    s.f_pp = f_pp;
    s.c_v = c_v;
    const double ca = angle_of_attack.cos, sa = angle_of_attack.sin;
    return {cn * ca + cc * sa, cn * sa - cc * ca + u.cd0, cm};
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
