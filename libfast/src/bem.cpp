#include "bem.hpp"

#include <cmath>

namespace lf {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = 1e-6;

struct Residual {
    double value, a, ap;
};

// Prandtl's loss factor (2 / pi) acos(e^-x); 1 to double precision once x passes 40. Beyond x = 4.6
// (e^-x < 0.01: most of the span) acos(y) = pi / 2 - asin(y) by asin's series to y^9, whose next
// term is below 1e-19: the library's acos was a sixth of a residual's cost (callgrind).
double prandtl(double c, double sphi) {
    const double x = c / std::fabs(sphi);
    if (x > 40.0) return 1.0;
    const double y = std::exp(-x);
    if (y > 0.01) return 2.0 / kPi * std::acos(y);
    const double y2 = y * y;
    return 1.0 - 2.0 / kPi * y * (1.0 + y2 * (1.0 / 6.0 + y2 * (3.0 / 40.0 + y2 * (5.0 / 112.0 + y2 * 35.0 / 1152.0))));
}

// Ning's residual at inflow angle phi, with the induction factors it implies.
Residual residual(const Angle &phi_, const ElementInflow &in, const Polar &polar, const BemSwitches &sw) {
    const double phi = phi_.value, s = phi_.sin, c = phi_.cos;
    const Coefficients k = polar(phi - in.theta.value);
    const double cn = k.cl * c + (sw.ai_drag ? k.cd * s : 0.0);
    const double ct = k.cl * s - (sw.ti_drag ? k.cd * c : 0.0);
    double f = 1.0;
    if (in.tip_const >= 0.0) f *= prandtl(in.tip_const, s);
    if (in.hub_const >= 0.0) f *= prandtl(in.hub_const, s);
    f = std::max(f, 1e-4);

    const double kk = in.solidity * cn / (4.0 * f * s * s);
    const double kp = sw.tan_ind ? in.solidity * ct / (4.0 * f * s * c) : 0.0;
    const double lambda = in.vy / in.vx;
    Residual r{};
    if (phi > 0.0) {
        if (kk <= 2.0 / 3.0) {
            r.a = kk / (1.0 + kk);
        } else {  // Buhl's empirical high-thrust region, continuous with the momentum branch
            const double g1 = 2.0 * f * kk - (10.0 / 9.0 - f);
            const double g2 = 2.0 * f * kk - f * (4.0 / 3.0 - f);
            const double g3 = 2.0 * f * kk - (25.0 / 9.0 - 2.0 * f);
            r.a = std::fabs(g3) < 1e-6 ? 1.0 - 1.0 / (2.0 * std::sqrt(g2)) : (g1 - std::sqrt(g2)) / g3;
        }
        r.value = s / (1.0 - r.a) - c / lambda * (1.0 - kp);
    } else {  // propeller-brake region
        r.a = kk > 1.0 ? kk / (kk - 1.0) : 0.0;
        r.value = s * (1.0 - kk) - c / lambda * (1.0 - kp);
    }
    r.ap = sw.tan_ind ? kp / (1.0 - kp) : 0.0;
    return r;
}

// Brent's method on [lo, hi] with f(lo), f(hi) of opposite signs.
template <class F>
double brent(F &&f, double lo, double hi, double flo, double fhi, double tol, int max_iter, int &iterations) {
    double a = lo, b = hi, fa = flo, fb = fhi;
    double c = a, fc = fa, d = b - a, e = d;
    for (iterations = 0; iterations < max_iter; ++iterations) {
        if ((fb > 0) == (fc > 0)) {
            c = a, fc = fa;
            d = e = b - a;
        }
        if (std::fabs(fc) < std::fabs(fb)) {
            a = b, b = c, c = a;
            fa = fb, fb = fc, fc = fa;
        }
        const double tol1 = 2.0 * 1e-15 * std::fabs(b) + 0.5 * tol;
        const double m = 0.5 * (c - b);
        if (std::fabs(m) <= tol1 || fb == 0.0) return b;
        if (std::fabs(e) >= tol1 && std::fabs(fa) > std::fabs(fb)) {
            double p, q, r;
            const double s = fb / fa;
            if (a == c) {  // secant
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {  // inverse quadratic interpolation
                q = fa / fc;
                r = fb / fc;
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0));
                q = (q - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0) q = -q;
            else p = -p;
            if (2.0 * p < std::min(3.0 * m * q - std::fabs(tol1 * q), std::fabs(e * q))) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b, fa = fb;
        b += std::fabs(d) > tol1 ? d : (m > 0 ? tol1 : -tol1);
        fb = f(b);
    }
    return b;
}

// Secant iterations from the previous sub-step's inflow angle and residual
// slope: one or two residual evaluations when the inflow changes little
// between sub-steps. Returns false (and the bracketed solve takes over) if
// they leave the momentum region or do not settle.
bool secant_from_guess(const ElementInflow &in, const Polar &polar, const BemSwitches &sw, const Angle &guess,
                       double &slope, Angle &phi, Residual &at_phi, int &evaluations) {
    Angle x0 = guess;
    Residual r0 = residual(x0, in, polar, sw);
    ++evaluations;
    double step = x0.value + 1e-7 < 0.5 * kPi ? 1e-7 : -1e-7;
    if (std::isfinite(slope) && slope != 0.0) {
        step = -r0.value / slope;
        if (std::fabs(step) < sw.tolerance) {
            phi = x0, at_phi = r0;
            return true;
        }
    }
    for (int i = 0; i < 8; ++i) {
        const Angle x1 = turned(x0, step);
        if (!(x1.value > kEps && x1.value < 0.5 * kPi)) return false;
        const Residual r1 = residual(x1, in, polar, sw);
        ++evaluations;
        if (r1.value == r0.value) return false;
        slope = (r1.value - r0.value) / (x1.value - x0.value);
        step = -r1.value / slope;
        if (std::fabs(step) < sw.tolerance) {
            phi = x1, at_phi = r1;
            return true;
        }
        x0 = x1, r0 = r1;
    }
    return false;
}

}  // namespace

Induction solve_induction(const ElementInflow &in, const Polar &polar, const BemSwitches &sw, const Angle *guess,
                          double &slope) {
    // No momentum balance without both a through-flow and a rotation: the
    // element sees the undisturbed relative wind.
    if (!(in.vx > 1e-6 && in.vy > 1e-6)) return {angle(std::atan2(in.vx, in.vy)), 0.0, 0.0, 0};

    int evaluations = 0;
    Angle phi;
    Residual r{};
    if (!(guess && guess->value > kEps && guess->value < 0.5 * kPi &&
          secant_from_guess(in, polar, sw, *guess, slope, phi, r, evaluations))) {
        slope = 0.0;  // unknown until the next secant step
        // Ning's brackets: the momentum region first, then the propeller
        // brake, then the region beyond 90 degrees.
        auto f = [&](double x) { return residual(angle(x), in, polar, sw).value; };
        double lo = kEps, hi = 0.5 * kPi;
        double flo = f(lo), fhi = f(hi);
        evaluations += 2;
        if ((flo > 0) == (fhi > 0)) {
            if (f(-0.25 * kPi) < 0 && f(-kEps) > 0) {
                lo = -0.25 * kPi, hi = -kEps;
            } else {
                lo = 0.5 * kPi, hi = kPi - kEps;
            }
            flo = f(lo), fhi = f(hi);
            evaluations += 4;
        }
        int iterations = 0;
        phi = angle(brent(f, lo, hi, flo, fhi, sw.tolerance, sw.max_iter, iterations));
        r = residual(phi, in, polar, sw);
        evaluations += iterations + 1;
    }
    return {phi, r.a, r.ap, evaluations};
}

ElementSolution element_solution(const ElementInflow &in, const Polar &polar, const Induction &ind) {
    ElementSolution out;
    out.phi = ind.phi.value;
    out.a = ind.a;
    out.ap = ind.ap;
    out.alpha = ind.phi.value - in.theta.value;
    const double ux = in.vx * (1.0 - ind.a), uy = in.vy * (1.0 + ind.ap);
    out.w = std::sqrt(ux * ux + uy * uy);
    const Coefficients k = polar(out.alpha);
    const double s = ind.phi.sin, c = ind.phi.cos;
    out.cn = k.cl * c + k.cd * s;
    out.ct = k.cl * s - k.cd * c;
    out.cm = k.cm;
    out.sin_phi = s, out.cos_phi = c;
    return out;
}

// The inflow angle of the induced velocities, its sine and cosine those of the velocity's direction.
ElementSolution solution_for_induction(const ElementInflow &in, const Polar &polar, double a, double ap) {
    const double ux = in.vx * (1.0 - a), uy = in.vy * (1.0 + ap), w = std::sqrt(ux * ux + uy * uy);
    const Angle phi = w == 0.0 ? Angle{} : Angle{std::atan2(ux, uy), ux / w, uy / w};
    return element_solution(in, polar, {phi, a, ap, 0});
}

}  // namespace lf
