// libcummins (cummins.h): the Cummins backend's trial loads in the host's Newton iterations.
#include "cummins.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
using Mat6 = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
using Rows = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>;

constexpr int kMaxTimes = 4;

}  // namespace

struct lc_kernel {
    std::vector<int> body;
    std::vector<Vec3> origin;
    int own = 0;
    Rows stiffness, instant;
    Mat6 restoring, linear, quadratic;
    Vec6 buoyancy;
    int times = 0;
    double time[kMaxTimes] = {};
    Vec6 constant[kMaxTimes];
    Eigen::VectorXd q, u;  // the last evaluation's
    Vec6 load = Vec6::Zero();
    double last_time = std::numeric_limits<double>::quiet_NaN();
    std::string error;
};

#define LC_EXPORT extern "C" __attribute__((visibility("default")))

LC_EXPORT lc_kernel* lc_create(int count, const int* body, const double* origin, int own, const double* stiffness,
                               const double* instant, const double* restoring, const double* buoyancy,
                               const double* linear_damping, const double* quadratic_damping, char* error,
                               int error_size) {
    const auto fail = [&](const char* message) -> lc_kernel* {
        if (error && error_size > 0) {
            std::strncpy(error, message, static_cast<std::size_t>(error_size) - 1);
            error[error_size - 1] = '\0';
        }
        return nullptr;
    };
    if (count < 1 || own < 0 || own >= count) return fail("lc_create: count >= 1 and 0 <= own < count expected");
    if (!body || !origin || !stiffness || !instant || !restoring || !buoyancy || !linear_damping ||
        !quadratic_damping)
        return fail("lc_create: null arrays");
    try {
        auto* k = new lc_kernel;
        for (int m = 0; m < count; ++m) {
            if (body[m] < 0) {
                delete k;
                return fail("lc_create: negative body index");
            }
            k->body.push_back(body[m]);
            k->origin.emplace_back(origin + 3 * m);
        }
        k->own = own;
        k->stiffness = Eigen::Map<const Rows>(stiffness, 6, 6 * count);
        k->instant = Eigen::Map<const Rows>(instant, 6, 6 * count);
        k->restoring = Eigen::Map<const Mat6>(restoring);
        k->linear = Eigen::Map<const Mat6>(linear_damping);
        k->quadratic = Eigen::Map<const Mat6>(quadratic_damping);
        k->buoyancy = Eigen::Map<const Vec6>(buoyancy);
        const bool finite = k->stiffness.allFinite() && k->instant.allFinite() && k->restoring.allFinite() &&
                            k->linear.allFinite() && k->quadratic.allFinite() && k->buoyancy.allFinite();
        if (!finite) {
            delete k;
            return fail("lc_create: non-finite matrices");
        }
        k->q.setZero(6 * count), k->u.setZero(6 * count);
        return k;
    } catch (const std::exception& e) {
        return fail(e.what());
    }
}

LC_EXPORT void lc_destroy(lc_kernel* kernel) { delete kernel; }

LC_EXPORT int lc_prepare(lc_kernel* kernel, int count, const double* times, const double* constant) {
    if (!kernel) return 1;
    if (count < 0 || count > kMaxTimes || (count > 0 && (!times || !constant))) {
        kernel->error = "lc_prepare: 0 to 4 times and their loads expected";
        return 1;
    }
    kernel->times = count;
    for (int i = 0; i < count; ++i) {
        kernel->time[i] = times[i];
        kernel->constant[i] = Eigen::Map<const Vec6>(constant + 6 * i);
    }
    return 0;
}

namespace {

// F at the trial state into forces (cummins.h); 0, or 1 with the reason in k.error.
int evaluate(lc_kernel& k, double t, const double* q, const double* position, const double* rotation,
             const double* velocity, const double* angular_velocity, double* forces) {
    const double* match = std::find_if(k.time, k.time + k.times, [t](double ti) {
        return std::fabs(t - ti) <= 1e-9 * std::max(1.0, std::fabs(ti));
    });
    if (match == k.time + k.times) {
        k.error = "hydrodynamics kernel: no loads prepared for t = " + std::to_string(t) + " s";
        return 1;
    }
    const int n = static_cast<int>(k.body.size());
    for (int m = 0; m < n; ++m) {
        const int b = k.body[m];
        k.q.segment<3>(6 * m) = Vec3(position + 3 * b) - k.origin[m];
        k.q.segment<3>(6 * m + 3) = Vec3(q + 6 * b + 3);
        k.u.segment<3>(6 * m) = Vec3(velocity + 3 * b);
        k.u.segment<3>(6 * m + 3) = Vec3(angular_velocity + 3 * b);
    }
    Vec6 load = k.constant[match - k.time] - k.stiffness * k.q - k.instant * k.u;
    // buoyancy and hydrostatic restoring in the heading frame, turned back by the yaw
    const Vec6 own = k.q.segment<6>(6 * k.own);
    const double c = std::cos(own[5]), s = std::sin(own[5]);
    Vec6 local = own;
    local[0] = c * own[0] + s * own[1], local[1] = c * own[1] - s * own[0], local[5] = 0.0;
    Vec6 restoring = k.buoyancy - k.restoring * local;
    for (int i : {0, 3}) {
        const double x = restoring[i], y = restoring[i + 1];
        restoring[i] = c * x - s * y, restoring[i + 1] = s * x + c * y;
    }
    // linear and quadratic damping on the body-axes velocity
    const Eigen::Map<const Mat3> r(rotation + 9 * k.body[k.own]);
    Vec6 v;
    v << r.transpose() * k.u.segment<3>(6 * k.own), r.transpose() * k.u.segment<3>(6 * k.own + 3);
    const Vec6 damping = k.linear * v + k.quadratic * v.cwiseAbs().cwiseProduct(v);
    load += restoring;
    load.head<3>() -= r * damping.head<3>();
    load.tail<3>() -= r * damping.tail<3>();
    if (!load.allFinite()) {
        k.error = "hydrodynamics kernel: non-finite loads at t = " + std::to_string(t) + " s";
        return 1;
    }
    k.load = load, k.last_time = t;
    Eigen::Map<Vec6>(forces + 6 * k.body[k.own]) += load;
    return 0;
}

}  // namespace

LC_EXPORT int lc_loads(void* user, double /*t0*/, double t, const double* q, const double* position,
                       const double* rotation, const double* velocity, const double* angular_velocity,
                       double* forces) {
    if (!user) return 1;
    lc_kernel& k = *static_cast<lc_kernel*>(user);
    if (!q || !position || !rotation || !velocity || !angular_velocity || !forces) {
        k.error = "hydrodynamics kernel: null state arrays";
        return 1;
    }
    try {
        return evaluate(k, t, q, position, rotation, velocity, angular_velocity, forces);
    } catch (const std::exception& e) {  // nothing crosses the C ABI
        k.error = std::string("hydrodynamics kernel: ") + e.what();
        return 1;
    }
}

LC_EXPORT const char* lc_error(void* kernel) {
    return kernel ? static_cast<lc_kernel*>(kernel)->error.c_str() : "null kernel";
}

LC_EXPORT int lc_last(const lc_kernel* kernel, double* t, double* q, double* u, double* load) {
    if (!kernel || !t || !q || !u || !load) return 1;
    *t = kernel->last_time;
    Eigen::Map<Eigen::VectorXd>(q, kernel->q.size()) = kernel->q;
    Eigen::Map<Eigen::VectorXd>(u, kernel->u.size()) = kernel->u;
    Eigen::Map<Vec6> out(load);
    out = kernel->load;
    return 0;
}
