// Blade-element momentum solution of one element, in the single-variable
// inflow-angle form of Ning (2014, "A simple solution method for the blade
// element momentum equations with guaranteed convergence", Wind Energy 17):
// the residual is continuous in the inflow angle on a known bracket, so a
// bracketed root finder always converges.
#pragma once

#include "angle.hpp"
#include "model.hpp"
#include "polar.hpp"

namespace lf {

struct ElementInflow {
    double vx;         // wind normal to the rotor cone, relative to the element, + downwind (m/s)
    double vy;         // in-plane, relative, + against the blade motion (m/s)
    Angle theta;       // twist + pitch (rad)
    double solidity;   // B c / (2 pi r)
    double tip_const;  // B (R - r) / (2 r), or negative without tip loss
    double hub_const;  // B (r - R_hub) / (2 R_hub), or negative without hub loss
};

struct Induction {
    Angle phi;                      // inflow angle (rad)
    double a = 0, ap = 0;           // axial and tangential induction
    int evaluations = 0;            // residual evaluations it took
};

struct ElementSolution {
    double phi = 0, a = 0, ap = 0;
    double alpha = 0, w = 0;        // angle of attack (rad), relative speed (m/s)
    double cn = 0, ct = 0, cm = 0;  // normal (+ downwind), tangential (+ with rotation), moment
    double sin_phi = 0, cos_phi = 1;
};

// Solves for the inflow angle: secant steps from `guess` (the previous
// sub-step's solution, null for none) with `slope` (the residual's slope there,
// updated in place), and Ning's brackets with Brent's method if those do not settle.
Induction solve_induction(const ElementInflow &in, const Polar &polar, const BemSwitches &sw, const Angle *guess,
                          double &slope);

// Section coefficients and relative speed for a solved inflow angle.
ElementSolution element_solution(const ElementInflow &in, const Polar &polar, const Induction &ind);

// The same for imposed induction factors (after a skewed-wake correction).
ElementSolution solution_for_induction(const ElementInflow &in, const Polar &polar, double a, double ap);

}  // namespace lf
