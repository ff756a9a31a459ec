// Steady wind, as InflowWind's WindType 1: power-law profile over the height
// above z = 0, a propagation direction and an upflow angle.
#pragma once

#include <cmath>

#include "kinematics.hpp"

namespace lf {

struct SteadyWind {
    double speed = 0.0;
    double ref_height = 150.0;
    double shear_exponent = 0.0;
    double direction = 0.0;  // rad about z, 0 = blowing towards +x
    double upflow = 0.0;     // rad, positive upwards

    Vec3 at(const Vec3 &p) const {
        if (speed == 0.0) return Vec3::Zero();
        double factor = 1.0;
        if (shear_exponent != 0.0) factor = p.z() > 0.0 ? std::pow(p.z() / ref_height, shear_exponent) : 0.0;
        double u = speed * factor;
        double ch = std::cos(upflow);
        return Vec3(u * ch * std::cos(direction), u * ch * std::sin(direction), u * std::sin(upflow));
    }
};

}  // namespace lf
