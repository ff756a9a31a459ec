// The elastic tower and blades, and the rotor's spin, in one implicit step. The blades' elastic motion
// loads the tower top and the shaft (the inertial reaction of their accelerations at the hub); the
// tower top's elastic acceleration and the rotor's spin acceleration load the blades (their frame
// accelerates with them). These mass couplings are strong (the blades are a fifth of the rotor-nacelle
// mass and nearly all of the rotor's spin inertia) and so unstable when lagged by a sub-step; the
// Newmark systems of all three are solved together, as ElastoDyn solves all its degrees of freedom at
// once.
#pragma once

#include "blade.hpp"
#include "drivetrain.hpp"
#include "kinematics.hpp"
#include "tower.hpp"

namespace lf {

// The rotor turning free on a rigid drivetrain (under a controller): its angular acceleration is
// solved with the blades. Without a drivetrain here the rotor's speed is prescribed, or integrated
// on its own (a torsionally flexible drivetrain).
struct FreeSpin {
    Drivetrain *drivetrain = nullptr;
    double torque = 0.0;         // net torque on the rotor (aerodynamic less generator), low-speed shaft
    Vec3 axis = Vec3::UnitX();   // the shaft, global
};

// At rest (q = q' = 0): the accelerations of tower and blades from the forcing at the start.
void start_structure(Tower &tower, Blades &blades, const Kinematics &k, const Tower::Forcing &f,
                     const FreeSpin &spin);
// Advance tower, blades and a free rotor's speed by h > 0 to the base motion k (Tower::step's
// weight: the share of the host's target acceleration reached).
void step_structure(Tower &tower, Blades &blades, double h, const Kinematics &k, const Tower::Forcing &f,
                    double weight, const FreeSpin &spin);

}  // namespace lf
