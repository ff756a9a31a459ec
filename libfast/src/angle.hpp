// Angles that carry their sine and cosine. Why: an inflow angle moves by milliradians between
// sub-steps, so its sine and cosine follow from the last ones by a short series instead of a new
// sincos, and an angle of attack's from those of the inflow angle and the twist and pitch.
#pragma once

#include <cmath>

namespace lf {

// An angle with its sine and cosine.
struct Angle {
    double value = 0.0, sin = 0.0, cos = 1.0;
};

inline Angle angle(double value) { return {value, std::sin(value), std::cos(value)}; }

// The sine and cosine of a small angle: below 0.05 rad by their series (truncation below 1e-19),
// beyond by the library.
inline Angle sin_cos(double delta) {
    if (std::fabs(delta) > 0.05) return angle(delta);
    const double d2 = delta * delta;
    const double c = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)));
    const double s = delta * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0 * (1.0 - d2 / 72.0))));
    return {delta, s, c};
}

// The angle a + delta from a's sine and cosine (beyond 0.05 rad anew, so rounding does not build up).
inline Angle turned(const Angle &a, double delta) {
    if (std::fabs(delta) > 0.05) return angle(a.value + delta);
    const Angle d = sin_cos(delta);
    return {a.value + delta, a.sin * d.cos + a.cos * d.sin, a.cos * d.cos - a.sin * d.sin};
}

}  // namespace lf
