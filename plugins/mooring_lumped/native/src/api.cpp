// The C ABI: every call catches, keeps the message, returns a status.
#include <cstring>
#include <exception>
#include <new>
#include <stdexcept>

#include "handle.hpp"

namespace {

template <class F>
int guarded(lm_system* s, F&& body) {
    if (!s) return LM_ERR_ARGUMENT;
    try {
        body(s->system);
        return LM_OK;
    } catch (const std::invalid_argument& e) {
        s->system.error = e.what();
        return LM_ERR_ARGUMENT;
    } catch (const std::out_of_range& e) {
        s->system.error = std::string("index out of range: ") + e.what();
        return LM_ERR_ARGUMENT;
    } catch (const std::bad_alloc&) {
        s->system.error = "out of memory";
        return LM_ERR_ARGUMENT;
    } catch (const std::exception& e) {
        s->system.error = e.what();
        return std::strstr(e.what(), "diverged") ? LM_ERR_DIVERGED : LM_ERR_NOT_CONVERGED;
    }
}

void copy_error(char* error, int size, const char* message) {
    if (error && size > 0) {
        std::strncpy(error, message, static_cast<std::size_t>(size) - 1);
        error[size - 1] = '\0';
    }
}

}  // namespace

#define LM_EXPORT extern "C" __attribute__((visibility("default")))

LM_EXPORT lm_system* lm_create(const lm_environment* environment, const lm_point* points, int point_count,
                     const lm_line* lines, int line_count, char* error, int error_size) {
    if (!environment || !points || !lines || point_count < 0 || line_count < 0) {
        copy_error(error, error_size, "lm_create: null arrays or negative counts");
        return nullptr;
    }
    try {
        return new lm_system{lumped::System(*environment, points, point_count, lines, line_count)};
    } catch (const std::exception& e) {
        copy_error(error, error_size, e.what());
        return nullptr;
    }
}

LM_EXPORT void lm_destroy(lm_system* system) { delete system; }

LM_EXPORT const char* lm_last_error(const lm_system* system) { return system ? system->system.error.c_str() : "null system"; }

LM_EXPORT int lm_add_winch(lm_system* system, const int* path, int count, int mode, double ea, double damping,
                           double length, double value, int* index) {
    return guarded(system, [&](lumped::System& s) {
        const int w = s.add_winch(path, count, mode, ea, damping, length, value);
        if (index) *index = w;
    });
}

LM_EXPORT int lm_winch_state(const lm_system* system, int winch, double* tension, double* unstretched,
                             double* length) {
    return guarded(const_cast<lm_system*>(system), [&](lumped::System& s) {
        if (!tension || !unstretched || !length) throw std::invalid_argument("null array");
        s.winch_state(winch, tension, unstretched, length);
    });
}

LM_EXPORT int lm_set_waves(lm_system* system, int count, const double* omega, const double* amplitude,
                           const double* phase, double direction) {
    return guarded(system, [&](lumped::System& s) { s.set_waves(count, omega, amplitude, phase, direction); });
}

LM_EXPORT int lm_set_scheme(lm_system* system, int scheme, double parameter, double tolerance) {
    return guarded(system, [&](lumped::System& s) { s.set_scheme(scheme, parameter, tolerance); });
}

LM_EXPORT int lm_set_splitting(lm_system* system, int pieces, int max_pieces) {
    return guarded(system, [&](lumped::System& s) { s.set_splitting(pieces, max_pieces); });
}

LM_EXPORT int lm_set_coupled(lm_system* system, const double* positions, const double* velocities) {
    return guarded(system, [&](lumped::System& s) {
        if (s.coupled_count() && (!positions || !velocities)) throw std::invalid_argument("null coupled arrays");
        s.set_coupled(positions, velocities);
    });
}

LM_EXPORT int lm_coupled_count(const lm_system* system) { return system ? system->system.coupled_count() : -1; }

LM_EXPORT int lm_statics(lm_system* system, double tolerance, int max_iterations, double* residual) {
    return guarded(system, [&](lumped::System& s) {
        if (!(tolerance > 0) || max_iterations < 1) throw std::invalid_argument("tolerance > 0, iterations >= 1");
        const double r = s.statics(tolerance, max_iterations);
        if (residual) *residual = r;
    });
}

LM_EXPORT int lm_step(lm_system* system, double h, int commit) {
    return guarded(system, [&](lumped::System& s) { s.step(h, commit != 0); });
}

LM_EXPORT int lm_commit(lm_system* system) {
    return guarded(system, [&](lumped::System& s) { s.commit(); });
}

LM_EXPORT int lm_coupled_forces(const lm_system* system, double* forces) {
    return guarded(const_cast<lm_system*>(system), [&](lumped::System& s) {
        if (!forces) throw std::invalid_argument("null array");
        s.coupled_forces(forces);
    });
}

LM_EXPORT int lm_coupled_stiffness(lm_system* system, int dynamic, double h, double* stiffness) {
    return guarded(system, [&](lumped::System& s) {
        if (!stiffness) throw std::invalid_argument("null array");
        s.coupled_stiffness(dynamic != 0, h, stiffness);
    });
}

LM_EXPORT int lm_line_nodes(const lm_system* system, int line, double* positions) {
    return guarded(const_cast<lm_system*>(system), [&](lumped::System& s) {
        if (!positions) throw std::invalid_argument("null array");
        s.line_nodes(line, positions);
    });
}

LM_EXPORT int lm_line_tensions(const lm_system* system, int line, double* tensions) {
    return guarded(const_cast<lm_system*>(system), [&](lumped::System& s) {
        if (!tensions) throw std::invalid_argument("null array");
        s.line_tensions(line, tensions);
    });
}

LM_EXPORT int lm_line_end_forces(const lm_system* system, int line, double* end_a, double* end_b) {
    return guarded(const_cast<lm_system*>(system), [&](lumped::System& s) {
        if (!end_a || !end_b) throw std::invalid_argument("null array");
        s.line_end_forces(line, end_a, end_b);
    });
}

LM_EXPORT int lm_point_state(const lm_system* system, int point, double* position, double* velocity) {
    return guarded(const_cast<lm_system*>(system), [&](lumped::System& s) {
        if (!position || !velocity) throw std::invalid_argument("null array");
        s.point_state(point, position, velocity);
    });
}

LM_EXPORT int lm_energy(const lm_system* system, double* kinetic, double* potential) {
    return guarded(const_cast<lm_system*>(system), [&](lumped::System& s) {
        if (!kinetic || !potential) throw std::invalid_argument("null array");
        s.energy(*kinetic, *potential);
    });
}

LM_EXPORT int lm_iterations(const lm_system* system) { return system ? system->system.iterations() : -1; }

LM_EXPORT int lm_save_state(const lm_system* system, double* state, int* size) {
    return guarded(const_cast<lm_system*>(system), [&](lumped::System& s) {
        if (!size) throw std::invalid_argument("lm_save_state: null size");
        std::vector<double> values;
        s.save(values);
        const int needed = static_cast<int>(values.size());
        const int room = *size;
        *size = needed;
        if (!state) return;
        if (room < needed)
            throw std::invalid_argument("lm_save_state: " + std::to_string(room) + " doubles given, the state needs " +
                                        std::to_string(needed));
        std::memcpy(state, values.data(), values.size() * sizeof(double));
    });
}

LM_EXPORT int lm_restore_state(lm_system* system, const double* state, int size) {
    return guarded(system, [&](lumped::System& s) {
        if (!state || size < 0) throw std::invalid_argument("lm_restore_state: null state or negative size");
        s.restore(state, static_cast<std::size_t>(size));
    });
}
