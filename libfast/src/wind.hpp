// Steady or uniform wind, as InflowWind's WindTypes 1 and 2 (speed column):
// a power-law profile over the height above z = 0, a propagation direction and
// an upflow angle; the hub-height speed constant or interpolated in time.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "kinematics.hpp"

namespace lf {

struct SteadyWind {
    double speed = 0.0;
    double ref_height = 150.0;
    double shear_exponent = 0.0;
    double direction = 0.0;  // rad about z, 0 = blowing towards +x
    double upflow = 0.0;     // rad, positive upwards
    std::vector<double> times, speeds;  // when given: speed(t), linear, held outside

    // The reference speed at time t; call once per evaluation.
    double speed_at(double t) const {
        if (times.empty()) return speed;
        if (t <= times.front()) return speeds.front();
        if (t >= times.back()) return speeds.back();
        const size_t i = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
        const double f = (t - times[i - 1]) / (times[i] - times[i - 1]);
        return speeds[i - 1] + f * (speeds[i] - speeds[i - 1]);
    }

    Vec3 at(const Vec3 &p, double reference_speed) const {
        if (reference_speed == 0.0) return Vec3::Zero();
        double factor = 1.0;
        if (shear_exponent != 0.0) factor = p.z() > 0.0 ? std::pow(p.z() / ref_height, shear_exponent) : 0.0;
        double u = reference_speed * factor;
        double ch = std::cos(upflow);
        return Vec3(u * ch * std::cos(direction), u * ch * std::sin(direction), u * std::sin(upflow));
    }
};

}  // namespace lf
