// Steady or uniform wind, as InflowWind's WindTypes 1 and 2 (speed column):
// a power-law profile over the height above z = 0, a propagation direction and
// an upflow angle; the hub-height speed constant or interpolated in time. Or a
// full field of frozen turbulence (WindType 3, TurbSim's boxes).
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

    // The reference speed at time t.
    double speed_at(double t) const {
        if (times.empty()) return speed;
        if (t <= times.front()) return speeds.front();
        if (t >= times.back()) return speeds.back();
        const size_t i = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
        const double f = (t - times[i - 1]) / (times[i] - times[i - 1]);
        return speeds[i - 1] + f * (speeds[i] - speeds[i - 1]);
    }

    // What an evaluation needs of the wind at one time, taken once rather than at every blade element:
    // the reference speed and the direction's and upflow's cosines and sines.
    struct Instant {
        double time, speed, cos_direction, sin_direction, cos_upflow, sin_upflow;
    };
    Instant instant(double t) const {
        return {t, speed_at(t), std::cos(direction), std::sin(direction), std::cos(upflow), std::sin(upflow)};
    }

    // A full field (TurbSim's boxes, InflowWind's WindType 3), bound by the caller: frozen
    // turbulence on a y-z grid, convected along `direction` at `field_speed`.
    const float *field = nullptr;  // (nt, nz, ny, 3) u, v, w in the wind's frame (x along direction)
    int nt = 0, nz = 0, ny = 0;
    double field_dt = 0, y0 = 0, dy = 1, z0 = 0, dz = 1, field_speed = 0, x_start = 0;
    bool periodic = true;

    Vec3 at(const Vec3 &p, const Instant &now) const {
        if (field) return field_at(p, now);
        if (now.speed == 0.0) return Vec3::Zero();
        double factor = 1.0;
        if (shear_exponent != 0.0) factor = p.z() > 0.0 ? std::pow(p.z() / ref_height, shear_exponent) : 0.0;
        const double u = now.speed * factor, horizontal = u * now.cos_upflow;
        return Vec3(horizontal * now.cos_direction, horizontal * now.sin_direction, u * now.sin_upflow);
    }

    // the field at p at the instant `now`: the slice of time now - (x - x_start) / U, bilinear across the
    // grid (held at its edges), linear in time (periodic boxes wrap, others hold their ends)
    Vec3 field_at(const Vec3 &p, const Instant &now) const {
        const double c = now.cos_direction, s = now.sin_direction;
        const double x = c * p.x() + s * p.y(), y = -s * p.x() + c * p.y();
        double k = (now.time - (x - x_start) / field_speed) / field_dt;
        if (periodic) {
            if (!(k >= 0.0 && k < nt)) {  // wrapped only outside the box's first period (NaN stays NaN)
                k = std::fmod(k, static_cast<double>(nt));
                if (k < 0) k += nt;
            }
        } else {
            k = k > 0.0 ? std::min(k, static_cast<double>(nt - 1)) : 0.0;
        }
        const auto cell = [](double v, int n, int &i, double &f) {
            v = v > 0.0 ? std::min(v, static_cast<double>(n - 1)) : 0.0;  // NaN too: a point gone astray
            i = std::min(static_cast<int>(v), std::max(n - 2, 0));
            f = n > 1 ? v - i : 0.0;
        };
        int it, iy, iz;
        double ft, fy, fz;
        cell(k, periodic ? nt + 1 : nt, it, ft);
        cell((y - y0) / dy, ny, iy, fy);
        cell((p.z() - z0) / dz, nz, iz, fz);
        // the four grid points around p in one time slice (a single row or column weighs its neighbour 0)
        const size_t up = nz > 1 ? 3 * static_cast<size_t>(ny) : 0, right = ny > 1 ? 3 : 0;
        const double w00 = (1 - fz) * (1 - fy), w01 = (1 - fz) * fy, w10 = fz * (1 - fy), w11 = fz * fy;
        const auto slice = [&](int t) {
            const float *v = field + ((static_cast<size_t>(t) * nz + iz) * ny + iy) * 3;
            return Vec3(w00 * v[0] + w01 * v[right] + w10 * v[up] + w11 * v[up + right],
                        w00 * v[1] + w01 * v[right + 1] + w10 * v[up + 1] + w11 * v[up + right + 1],
                        w00 * v[2] + w01 * v[right + 2] + w10 * v[up + 2] + w11 * v[up + right + 2]);
        };
        const Vec3 w = (1 - ft) * slice(it) + ft * slice(it + 1 < nt ? it + 1 : 0);  // it < nt: cell's bounds
        return Vec3(c * w.x() - s * w.y(), s * w.x() + c * w.y(), w.z());
    }
};

}  // namespace lf
