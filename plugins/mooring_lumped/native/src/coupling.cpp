// The system on a host's rigid bodies: libhost's native load kernel (lumped.h, lm_coupling_*), so that the
// host's Newton iterations step the lines without a call into Python.
#include <algorithm>
#include <cstring>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "handle.hpp"

struct lm_coupling {
    lumped::System* system = nullptr;
    std::vector<int> body;
    std::vector<lumped::Vec3> local, arm;
    std::vector<double> x, v, f;  // the coupled points' positions, velocities and forces (3 each)
    double last_time = std::numeric_limits<double>::quiet_NaN();
    std::string error;
};

#define LM_EXPORT extern "C" __attribute__((visibility("default")))

LM_EXPORT lm_coupling* lm_coupling_create(lm_system* system, int bodies, const int* body, const double* local,
                                          char* error, int error_size) {
    const auto fail = [&](const std::string& message) -> lm_coupling* {
        if (error && error_size > 0) {
            std::strncpy(error, message.c_str(), static_cast<std::size_t>(error_size) - 1);
            error[error_size - 1] = '\0';
        }
        return nullptr;
    };
    if (!system) return fail("lm_coupling_create: null system");
    const int n = system->system.coupled_count();
    if (n > 0 && (!body || !local)) return fail("lm_coupling_create: null arrays");
    try {
        auto* c = new lm_coupling;
        c->system = &system->system;
        for (int i = 0; i < n; ++i) {
            const lumped::Vec3 offset(local[3 * i], local[3 * i + 1], local[3 * i + 2]);
            if (body[i] < 0 || body[i] >= bodies || !offset.allFinite()) {
                delete c;
                return fail("coupled point " + std::to_string(i + 1) + ": body " + std::to_string(body[i]) +
                            " of 0 to " + std::to_string(bodies - 1) + ", or a non-finite offset");
            }
            c->body.push_back(body[i]);
            c->local.push_back(offset);
        }
        c->arm.resize(n);
        c->x.resize(3 * n), c->v.resize(3 * n), c->f.resize(3 * n);
        return c;
    } catch (const std::exception& e) {
        return fail(e.what());
    }
}

LM_EXPORT void lm_coupling_destroy(lm_coupling* coupling) { delete coupling; }

LM_EXPORT int lm_coupling_loads(void* coupling, double t0, double t, const double* /*q*/, const double* position,
                                const double* rotation, const double* velocity, const double* angular_velocity,
                                double* forces) {
    if (!coupling) return LM_ERR_ARGUMENT;
    lm_coupling& c = *static_cast<lm_coupling*>(coupling);
    using Row3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
    try {
        if (!position || !rotation || !velocity || !angular_velocity || !forces)
            throw std::invalid_argument("null state arrays");
        const int n = static_cast<int>(c.body.size());
        for (int i = 0; i < n; ++i) {
            const int b = c.body[i];
            const Eigen::Map<const Row3> r(rotation + 9 * b);
            const lumped::Vec3 w(angular_velocity + 3 * b);
            c.arm[i] = r * c.local[i];
            const lumped::Vec3 x = lumped::Vec3(position + 3 * b) + c.arm[i];
            const lumped::Vec3 v = lumped::Vec3(velocity + 3 * b) + w.cross(c.arm[i]);
            for (int k = 0; k < 3; ++k) c.x[3 * i + k] = x[k], c.v[3 * i + k] = v[k];
        }
        if (t > t0) {  // a trial of the step; at its start the committed state's forces hold
            c.system->set_coupled(c.x.data(), c.v.data());
            c.system->step(t - t0, false);
            c.last_time = t;
        }
        c.system->coupled_forces(c.f.data());
        for (int i = 0; i < n; ++i) {
            const lumped::Vec3 f(c.f.data() + 3 * i), m = c.arm[i].cross(f);
            double* load = forces + 6 * c.body[i];
            for (int k = 0; k < 3; ++k) load[k] += f[k], load[3 + k] += m[k];
        }
        return LM_OK;
    } catch (const std::exception& e) {
        c.error = std::string("mooring step: ") + e.what();
        return LM_ERR_NOT_CONVERGED;
    }
}

LM_EXPORT const char* lm_coupling_error(void* coupling) {
    return coupling ? static_cast<lm_coupling*>(coupling)->error.c_str() : "null coupling";
}

LM_EXPORT int lm_coupling_last(const lm_coupling* coupling, double* t, double* positions, double* velocities) {
    if (!coupling || !t || (!coupling->x.empty() && (!positions || !velocities))) return LM_ERR_ARGUMENT;
    *t = coupling->last_time;
    std::copy(coupling->x.begin(), coupling->x.end(), positions);
    std::copy(coupling->v.begin(), coupling->v.end(), velocities);
    return LM_OK;
}
