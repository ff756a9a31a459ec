// Dynamic stall of a blade section: the section coefficients lag behind the angle of attack when
// it changes faster than the flow can follow (airfoil pitching, a floating rotor pitching through
// its own inflow, turbulence). Two of AeroDyn's models (UA_Mod):
//
//  3  Beddoes-Leishman (Leishman & Beddoes 1989, "A semi-empirical model for dynamic stall", J. Am.
//     Helicopter Soc. 34(3)) in the form Pierce (1996) and Minnema (1998) adapted to wind turbines:
//     the separation point from the static normal-force curve (AeroDyn's FLookup = True) instead of
//     exponential fits. Discrete indicial states per sub-step: attached-flow circulatory lags
//     (Wagner constants A1, b1, A2, b2, compressible through the Mach number), impulsive
//     (apparent-mass) terms, the leading-edge pressure lag (T_p), the boundary-layer lag of the
//     separation point (T_f0) and the leading-edge vortex (Cn1/Cn2 onset, T_V0 decay, T_VL transit,
//     St_sh shedding).
//  6  Oye (1991): one first-order lag of the separation point (T_f0 semi-chord times), blending the
//     attached and the fully separated lift.
//
// Both are written so that a section held at a constant angle of attack returns exactly the static
// polar: the Kirchhoff normal and chord forces enter as the difference between the lagged and the
// static separation state, added to the tabulated values (the tables need not follow Kirchhoff's
// curve exactly). What is left out: the section's own pitching rate beyond the rate of change of the
// angle of attack (no blade torsion here), and the dynamic pitching moment's pitch-rate term.
#pragma once

#include <vector>

#include "angle.hpp"
#include "model.hpp"
#include "polar.hpp"

namespace lf {

// What one section's dynamic stall carries from one sub-step to the next.
struct StallState {
    bool started = false;
    double alpha = 0.0;                // low-pass filtered angle of attack (rad)
    double dalpha = 0.0;               // its last increment
    double q = 0.0, dq = 0.0;          // non-dimensional pitch rate (alpha' c / U) and its last increment
    double x1 = 0.0, x2 = 0.0;         // circulatory lags of the effective angle of attack
    double d_alpha = 0.0, d_q = 0.0;   // deficiency functions of the impulsive loads
    double cn_p = 0.0, d_p = 0.0;      // potential normal force and its leading-edge pressure lag
    double f_prime = 1.0, d_f = 0.0;   // separation point at the lagged angle and its boundary-layer lag
    double c_v = 0.0, cn_v = 0.0;      // vortex lift feed and vortex lift
    double tau_v = 0.0;                // time since leading-edge separation (semi-chords)
    double fs = 1.0;                   // Oye's separation point
    Coefficients last{0.0, 0.0, 0.0};  // of the last step: what a re-evaluation at the same time returns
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
        double sqrt_f;  // Kirchhoff separation point from the normal force, square root
        double f_l;     // the same from cl (Oye)
        double cl_fs;   // fully separated lift (Oye)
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
