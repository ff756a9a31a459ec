// The C ABI: every call catches, keeps the message, returns a status.
#include <cstring>
#include <exception>
#include <stdexcept>

#include "bodies.hpp"

struct lh_bodies {
    host::Bodies bodies;
};

#define LH_EXPORT extern "C" __attribute__((visibility("default")))

namespace {

template <class F>
int guarded(lh_bodies* b, F&& body) {
    if (!b) return LH_ERR_ARGUMENT;
    try {
        body(b->bodies);
        return LH_OK;
    } catch (const std::invalid_argument& e) {
        b->bodies.error = e.what();
        return LH_ERR_ARGUMENT;
    } catch (const host::KernelFailure& e) {
        b->bodies.error = e.what();
        return LH_ERR_CALLBACK;
    } catch (const std::exception& e) {
        b->bodies.error = e.what();
        return std::strstr(e.what(), "callback") ? LH_ERR_CALLBACK : LH_ERR_NOT_CONVERGED;
    }
}

}  // namespace

LH_EXPORT int lh_version(void) { return LH_VERSION_MAJOR * 1000 + LH_VERSION_MINOR; }

LH_EXPORT lh_bodies* lh_create(int count, const double* origin, const double* mass, const double* cm,
                               const double* inertia, const double* added_mass, char* error, int error_size) {
    try {
        if (!origin || !mass || !cm || !inertia || !added_mass) throw std::invalid_argument("lh_create: null array");
        return new lh_bodies{host::Bodies(count, origin, mass, cm, inertia, added_mass)};
    } catch (const std::exception& e) {
        if (error && error_size > 0) {
            std::strncpy(error, e.what(), static_cast<std::size_t>(error_size) - 1);
            error[error_size - 1] = '\0';
        }
        return nullptr;
    }
}

LH_EXPORT void lh_destroy(lh_bodies* bodies) { delete bodies; }

LH_EXPORT const char* lh_last_error(const lh_bodies* bodies) {
    return bodies ? bodies->bodies.error.c_str() : "null bodies";
}

LH_EXPORT int lh_bind(lh_bodies* bodies, double* q, double* qd, double* qdd, double* position, double* rotation,
                      double* velocity, double* angular_velocity, double* angular_acceleration, double* forces) {
    return guarded(bodies, [&](host::Bodies& b) {
        b.bind(q, qd, qdd, position, rotation, velocity, angular_velocity, angular_acceleration, forces);
    });
}

LH_EXPORT int lh_bind_reactions(lh_bodies* bodies, double* reactions) {
    return guarded(bodies, [&](host::Bodies& b) {
        if (!reactions) throw std::invalid_argument("lh_bind_reactions: null array");
        b.bind_reactions(reactions);
    });
}

LH_EXPORT int lh_bind_load_change(lh_bodies* bodies, double* change) {
    return guarded(bodies, [&](host::Bodies& b) {
        if (!change) throw std::invalid_argument("lh_bind_load_change: null array");
        b.bind_load_change(change);
    });
}

LH_EXPORT int lh_bind_applied(lh_bodies* bodies, double* applied) {
    return guarded(bodies, [&](host::Bodies& b) {
        if (!applied) throw std::invalid_argument("lh_bind_applied: null array");
        b.bind_applied(applied);
    });
}

LH_EXPORT int lh_set_gravity(lh_bodies* bodies, double g) {
    return guarded(bodies, [&](host::Bodies& b) { b.set_gravity(g); });
}

LH_EXPORT int lh_add_kernel(lh_bodies* bodies, lh_kernel_fn kernel, lh_kernel_error_fn error, void* user) {
    return guarded(bodies, [&](host::Bodies& b) { b.add_kernel(kernel, error, user); });
}

LH_EXPORT int lh_clear_kernels(lh_bodies* bodies) {
    return guarded(bodies, [&](host::Bodies& b) { b.clear_kernels(); });
}

LH_EXPORT int lh_place(lh_bodies* bodies) {
    return guarded(bodies, [&](host::Bodies& b) { b.place_bound(); });
}

LH_EXPORT int lh_set_scheme(lh_bodies* bodies, double rho_inf, double tolerance, int max_iterations) {
    return guarded(bodies, [&](host::Bodies& b) { b.set_scheme(rho_inf, tolerance, max_iterations); });
}

LH_EXPORT int lh_accelerations(lh_bodies* bodies, double t0, double t, lh_forces_fn forces, void* user) {
    return guarded(bodies, [&](host::Bodies& b) {
        if (!(t >= t0)) throw std::invalid_argument("lh_accelerations: t before the step's start t0");
        b.accelerations(t0, t, forces, user);
    });
}

LH_EXPORT int lh_start(lh_bodies* bodies, double t, lh_forces_fn forces, void* user) {
    return guarded(bodies, [&](host::Bodies& b) { b.start(t, forces, user); });
}

LH_EXPORT int lh_step(lh_bodies* bodies, double t, double h, const double* stiffness, const double* damping,
                      lh_forces_fn forces, void* user) {
    return guarded(bodies, [&](host::Bodies& b) { b.step(t, h, stiffness, damping, forces, user); });
}

LH_EXPORT int lh_iterations(const lh_bodies* bodies) { return bodies ? bodies->bodies.iterations() : -1; }

LH_EXPORT int lh_state_size(const lh_bodies* bodies) { return bodies ? bodies->bodies.state_size() : -1; }

LH_EXPORT int lh_save_state(const lh_bodies* bodies, double* state, int size) {
    return guarded(const_cast<lh_bodies*>(bodies), [&](host::Bodies& b) {
        if (!state || size != b.state_size()) throw std::invalid_argument("lh_save_state: expected lh_state_size doubles");
        b.save(state);
    });
}

LH_EXPORT int lh_restore_state(lh_bodies* bodies, const double* state, int size) {
    return guarded(bodies, [&](host::Bodies& b) {
        if (!state || size != b.state_size())
            throw std::invalid_argument("lh_restore_state: expected lh_state_size doubles");
        b.restore(state);
    });
}
