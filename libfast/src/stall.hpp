// Dynamic stall of a blade section: the section coefficients lag behind the angle of attack when
// it changes faster than the flow can follow (airfoil pitching, a floating rotor pitching through
// its own inflow, turbulence). Two of AeroDyn's models (UA_Mod):
//
//  3  Beddoes-Leishman (Leishman & Beddoes 1989, "A semi-empirical model for dynamic stall", J. Am.
//     Helicopter Soc. 34(3)) in the form Pierce (1996) and Minnema (1998) adapted to wind turbines, as
//     AeroDyn's UnsteadyAero theory manual gives it (Damiani & Hayman 2019, NREL/TP-5000-66347): the
//     separation points from the static normal and chord forces (FLookup = True, the chordwise one with
//     Gonzalez's 0.2 offset) instead of exponential fits. Discrete indicial states per sub-step:
//     attached-flow circulatory lags (Wagner constants A1, b1, A2, b2, compressible through the Mach
//     number), impulsive (apparent-mass) terms of the filtered pitch rate, the leading-edge pressure lag
//     (T_p), the boundary-layer lags of the separation points (T_f0, shortened or stretched by the flow's
//     state: separating or reattaching, towards alpha0 or away, the vortex over the chord or past it)
//     and the leading-edge vortex (Cn1/Cn2 onset, T_V0 decay, T_VL transit, St_sh shedding), in the
//     normal force once it has formed and in the chord force throughout.
//  6  Oye (1991): one first-order lag of the separation point (T_f0 semi-chord times), blending the
//     attached and the fully separated lift.
//
// Both are written so that a section held at a constant angle of attack returns exactly the static
// polar: the separated-flow forces enter as the difference between the lagged and the static
// separation state, added to the tabulated values at the effective angle (AeroDyn's own form returns
// the table only where the table follows its curves). What is left out: the section's own pitching
// rate beyond the rate of change of the angle of attack (no blade torsion here), the compressibility
// factor on the normal-force slope (1 / beta, up to 4 % at the IEA 15 MW tip: the separation points
// are tabulated once), and UA_Mod 3's pitching moment from the lagged separation angle (the moment
// here is the table's at the effective angle with the impulsive and vortex terms).
#pragma once

#include <vector>

#include "angle.hpp"
#include "model.hpp"
#include "polar.hpp"

namespace lf {

// What one section's dynamic stall carries from one sub-step to the next.
struct StallState {
    bool started = false;
    double alpha = 0.0;                      // low-pass filtered angle of attack (rad)
    double q = 0.0, q_f = 0.0;               // non-dimensional pitch rate (alpha' c / U), raw and filtered
    double k_alpha_f = 0.0, k_q_f = 0.0;     // filtered rates of the angle (U q_f / c) and of q
    double k_alpha_lag = 0.0, k_q_lag = 0.0; // their lags over the acoustic times (impulsive loads)
    double x1 = 0.0, x2 = 0.0;               // circulatory lags of the effective angle of attack
    double cn_p = 0.0, d_p = 0.0;            // potential normal force and its leading-edge pressure lag
    double f_prime = 1.0, d_f = 0.0;         // separation point at the lagged angle and its boundary-layer lag
    double f_prime_c = 1.0, d_f_c = 0.0;     // the same, chordwise
    double f_pp = 1.0;                       // the lagged separation point f''
    double sigma1 = 1.0, sigma3 = 1.0;       // the flow state's factors on 1 / T_f0 and 1 / T_V0
    double c_v = 0.0, cn_v = 0.0;            // vortex lift feed and vortex lift
    double tau_v = 0.0;                      // time since leading-edge separation (semi-chords)
    double fs = 1.0;                         // Oye's separation point
    Coefficients last{0.0, 0.0, 0.0};        // of the last step: what a re-evaluation at the same time returns
};

class DynamicStall {
  public:
    DynamicStall(const Polar &polar, const UnsteadyConstants &constants);

    // The section at rest in the flow at `alpha`: every lag settled; returns the static coefficients.
    Coefficients start(StallState &s, double alpha) const;
    // Advances the state by h > 0 with the section at `alpha` (rad) in a relative wind of `speed`
    // (m/s); returns the dynamic coefficients. mode: 3 Beddoes-Leishman, 6 Oye.
    Coefficients step(StallState &s, int mode, const Angle &alpha, double speed, double chord, double h,
                      double speed_of_sound) const;

  private:
    struct Row {  // static separation at one angle of attack
        double sqrt_f;    // Kirchhoff separation point from the normal force, square root
        double f_l;       // the same from cl (Oye)
        double cl_fs;     // fully separated lift (Oye)
        double sqrt_f_c;  // AeroDyn's chordwise separation point, square root (Beddoes-Leishman)
        double cn_fs;     // fully separated normal force (Beddoes-Leishman)
    };
    Row row(double alpha) const;
    Coefficients beddoes_leishman(StallState &s, const Angle &alpha, double speed, double chord, double h,
                                  double speed_of_sound) const;
    Coefficients oye(StallState &s, double alpha, double speed, double chord, double h) const;

    const Polar *polar_;  // owned by the rotor, next to this
    UnsteadyConstants u_;
    double first_, inv_step_;
    // of the constants, so that a step multiplies: A1 b1 + A2 b2, 1 / T_p, 1 / T_f0, 1 / T_V0, 1 / T_VL,
    // 1 / C_nalpha, 2 / St_sh
    double ab_, inv_t_p_, inv_t_f0_, inv_t_v0_, inv_t_vl_, inv_cn_alpha_, shedding_;
    std::vector<Row> rows_;
};

}  // namespace lf
