// The C ABI: argument checks, life-cycle state and the sub-step loop. Every
// entry point catches C++ exceptions so that none crosses the ABI.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <new>
#include <sstream>
#include <string>

#include "libfast.h"
#include "rotor.hpp"

#define LF_EXPORT extern "C" __attribute__((visibility("default")))
#define LF_STRINGIFY_(x) #x
#define LF_STRINGIFY(x) LF_STRINGIFY_(x)

namespace {

constexpr double kTimeTolerance = 1e-9;  // s, relative to the step

enum class Phase { configuring, running };

void copy_message(const std::string &msg, char *buf, size_t size) {
    if (!buf || size == 0) return;
    std::snprintf(buf, size, "%s", msg.c_str());
}

}  // namespace

struct lf_turbine {
    explicit lf_turbine(const lf::TurbineModel &m) : model(m), rotor(m), dt(m.time_step) {}

    lf::TurbineModel model;
    lf::Rotor rotor;
    lf::SteadyWind wind;
    lf::RotorInputs inputs;
    double dt;
    double time = 0.0;
    Phase phase = Phase::configuring;
    lf::Kinematics previous;

    const double *kinematics = nullptr;
    double *loads = nullptr;
    double *outputs = nullptr;
    double *mean_loads = nullptr;
    double step_loads[LF_LOADS_SIZE] = {0};
    double step_channels[lf::kChannelCount] = {0};
    std::string error;

    int fail(int status, const std::string &message) {
        error = message;
        return status;
    }
    int ok() {
        error.clear();
        return LF_OK;
    }
};

namespace {

int create(const char *text, size_t length, lf_turbine **out, char *errbuf, size_t errbuf_size) {
    if (!out) {
        copy_message("lf_create: 'out' is a null pointer", errbuf, errbuf_size);
        return LF_ERR_NULL;
    }
    *out = nullptr;
    if (!text) {
        copy_message("lf_create: 'model_text' is a null pointer", errbuf, errbuf_size);
        return LF_ERR_NULL;
    }
    lf::TurbineModel model;
    std::string error;
    if (!lf::parse_model(std::string_view(text, length), model, error)) {
        copy_message("turbine model: " + error, errbuf, errbuf_size);
        return LF_ERR_MODEL;
    }
    *out = new (std::nothrow) lf_turbine(model);
    if (!*out) {
        copy_message("lf_create: out of memory", errbuf, errbuf_size);
        return LF_ERR_MODEL;
    }
    copy_message("", errbuf, errbuf_size);
    return LF_OK;
}

bool finite(const double *v, int n) {
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(v[i])) return false;
    return true;
}

// Reads the bound kinematics, checking them.
int read_kinematics(lf_turbine *t, lf::Kinematics &k) {
    if (!finite(t->kinematics, LF_KIN_SIZE))
        return t->fail(LF_ERR_NUMERIC, "kinematics: the bound array holds a non-finite value");
    k = lf::unpack_kinematics(t->kinematics);
    double defect = lf::rotation_defect(k.orientation);
    if (defect > 1e-6)
        return t->fail(LF_ERR_ARGUMENT, "kinematics: the orientation [3..11] is not a rotation matrix (defect " +
                                            std::to_string(defect) + ")");
    return LF_OK;
}

int check_bound(lf_turbine *t, const char *who) {
    std::string missing;
    if (!t->kinematics) missing += " kinematics";
    if (!t->loads) missing += " loads";
    if (!t->outputs) missing += " outputs";
    if (!missing.empty()) return t->fail(LF_ERR_UNBOUND, std::string(who) + ": arrays not bound:" + missing);
    return LF_OK;
}

void publish(lf_turbine *t) {
    std::memcpy(t->loads, t->step_loads, sizeof t->step_loads);
    std::memcpy(t->outputs, t->step_channels, sizeof t->step_channels);
}

}  // namespace

#define LF_GUARD(t)                                            \
    if (!(t)) return LF_ERR_NULL;                              \
    try {
#define LF_END(t)                                              \
    }                                                          \
    catch (const std::exception &e) {                          \
        return (t)->fail(LF_ERR_STATE, std::string("internal error: ") + e.what()); \
    }

LF_EXPORT const char *lf_version(int *major, int *minor, int *patch) {
    if (major) *major = LF_VERSION_MAJOR;
    if (minor) *minor = LF_VERSION_MINOR;
    if (patch) *patch = LF_VERSION_PATCH;
    return LF_STRINGIFY(LF_VERSION_MAJOR) "." LF_STRINGIFY(LF_VERSION_MINOR) "." LF_STRINGIFY(LF_VERSION_PATCH);
}

LF_EXPORT int lf_create(const char *model_text, size_t length, lf_turbine **out, char *errbuf, size_t errbuf_size) {
    try {
        return create(model_text, length, out, errbuf, errbuf_size);
    } catch (const std::exception &e) {
        copy_message(std::string("lf_create: ") + e.what(), errbuf, errbuf_size);
        return LF_ERR_MODEL;
    }
}

LF_EXPORT int lf_create_from_file(const char *path, lf_turbine **out, char *errbuf, size_t errbuf_size) {
    if (out) *out = nullptr;
    if (!path || !out) {
        copy_message("lf_create_from_file: null argument", errbuf, errbuf_size);
        return LF_ERR_NULL;
    }
    try {
        std::ifstream in(path, std::ios::binary);
        if (!in) {
            copy_message(std::string("cannot open turbine model file '") + path + "'", errbuf, errbuf_size);
            return LF_ERR_IO;
        }
        std::ostringstream text;
        text << in.rdbuf();
        const std::string s = text.str();
        int status = create(s.data(), s.size(), out, errbuf, errbuf_size);
        if (status != LF_OK && errbuf && errbuf_size) {
            std::string msg = std::string(path) + ": " + errbuf;
            copy_message(msg, errbuf, errbuf_size);
        }
        return status;
    } catch (const std::exception &e) {
        copy_message(std::string("lf_create_from_file: ") + e.what(), errbuf, errbuf_size);
        return LF_ERR_IO;
    }
}

LF_EXPORT void lf_destroy(lf_turbine *t) { delete t; }

LF_EXPORT const char *lf_last_error(const lf_turbine *t) { return t ? t->error.c_str() : "null lf_turbine handle"; }

LF_EXPORT int lf_set_time_step(lf_turbine *t, double dt) {
    LF_GUARD(t)
    if (!(dt > 0.0) || !std::isfinite(dt))
        return t->fail(LF_ERR_TIME, "lf_set_time_step: expected a positive time step, got " + std::to_string(dt));
    t->dt = dt;
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_set_wind_steady(lf_turbine *t, double speed, double ref_height, double shear_exponent,
                                 double direction, double upflow) {
    LF_GUARD(t)
    const double v[5] = {speed, ref_height, shear_exponent, direction, upflow};
    if (!finite(v, 5)) return t->fail(LF_ERR_ARGUMENT, "lf_set_wind_steady: non-finite argument");
    if (speed < 0.0) return t->fail(LF_ERR_ARGUMENT, "lf_set_wind_steady: speed must be >= 0, got " + std::to_string(speed));
    if (shear_exponent != 0.0 && !(ref_height > 0.0))
        return t->fail(LF_ERR_ARGUMENT, "lf_set_wind_steady: ref_height must be > 0 with shear, got " + std::to_string(ref_height));
    t->wind = {speed, ref_height, shear_exponent, direction, upflow};
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_set_rotor_speed(lf_turbine *t, double omega) {
    LF_GUARD(t)
    if (!std::isfinite(omega)) return t->fail(LF_ERR_ARGUMENT, "lf_set_rotor_speed: non-finite rotor speed");
    t->inputs.omega = omega;
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_set_blade_pitch(lf_turbine *t, const double *pitch, int n) {
    LF_GUARD(t)
    if (!pitch) return t->fail(LF_ERR_NULL, "lf_set_blade_pitch: 'pitch' is a null pointer");
    if (n != t->model.num_blades)
        return t->fail(LF_ERR_ARGUMENT, "lf_set_blade_pitch: expected " + std::to_string(t->model.num_blades) +
                                            " angles, got " + std::to_string(n));
    if (!finite(pitch, n)) return t->fail(LF_ERR_ARGUMENT, "lf_set_blade_pitch: non-finite angle");
    for (int i = 0; i < n; ++i) t->inputs.pitch[i] = pitch[i];
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_set_azimuth(lf_turbine *t, double azimuth) {
    LF_GUARD(t)
    if (t->phase != Phase::configuring) return t->fail(LF_ERR_STATE, "lf_set_azimuth: only before lf_start");
    if (!std::isfinite(azimuth)) return t->fail(LF_ERR_ARGUMENT, "lf_set_azimuth: non-finite azimuth");
    t->inputs.azimuth = azimuth;
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_bind_kinematics(lf_turbine *t, const double *kinematics) {
    LF_GUARD(t)
    if (!kinematics) return t->fail(LF_ERR_NULL, "lf_bind_kinematics: null array");
    t->kinematics = kinematics;
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_bind_loads(lf_turbine *t, double *loads) {
    LF_GUARD(t)
    if (!loads) return t->fail(LF_ERR_NULL, "lf_bind_loads: null array");
    t->loads = loads;
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_bind_outputs(lf_turbine *t, double *outputs, int n) {
    LF_GUARD(t)
    if (!outputs) return t->fail(LF_ERR_NULL, "lf_bind_outputs: null array");
    if (n != lf::kChannelCount)
        return t->fail(LF_ERR_ARGUMENT, "lf_bind_outputs: the array must hold lf_output_count() = " +
                                            std::to_string(lf::kChannelCount) + " values, got " + std::to_string(n));
    t->outputs = outputs;
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_bind_mean_loads(lf_turbine *t, double *mean_loads) {
    LF_GUARD(t)
    if (!mean_loads) return t->fail(LF_ERR_NULL, "lf_bind_mean_loads: null array");
    t->mean_loads = mean_loads;
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_output_count(const lf_turbine *t) { return t ? lf::kChannelCount : 0; }

LF_EXPORT const char *lf_output_name(const lf_turbine *t, int i) {
    return t && i >= 0 && i < lf::kChannelCount ? lf::kChannelNames[i] : nullptr;
}

LF_EXPORT const char *lf_output_unit(const lf_turbine *t, int i) {
    return t && i >= 0 && i < lf::kChannelCount ? lf::kChannelUnits[i] : nullptr;
}

LF_EXPORT int lf_start(lf_turbine *t, double t0) {
    LF_GUARD(t)
    if (int s = check_bound(t, "lf_start")) return s;
    if (!std::isfinite(t0)) return t->fail(LF_ERR_TIME, "lf_start: non-finite start time");
    lf::Kinematics k;
    if (int s = read_kinematics(t, k)) return s;
    t->previous = k;
    t->time = t0;
    t->rotor.evaluate(k, t->wind, t->inputs, t->step_loads, t->step_channels);
    if (!finite(t->step_loads, LF_LOADS_SIZE)) return t->fail(LF_ERR_NUMERIC, "lf_start: the loads are not finite");
    publish(t);
    if (t->mean_loads) std::memcpy(t->mean_loads, t->step_loads, sizeof t->step_loads);
    t->phase = Phase::running;
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_step(lf_turbine *t, double t_end) {
    LF_GUARD(t)
    if (int s = check_bound(t, "lf_step")) return s;
    if (t->phase != Phase::running) return t->fail(LF_ERR_STATE, "lf_step: call lf_start first");
    if (!std::isfinite(t_end)) return t->fail(LF_ERR_TIME, "lf_step: non-finite time");
    const double span = t_end - t->time;
    if (span < -kTimeTolerance * std::max(1.0, std::fabs(t->time)))
        return t->fail(LF_ERR_TIME, "lf_step: time " + std::to_string(t_end) + " s is before the current time " +
                                        std::to_string(t->time) + " s (steps cannot go backwards)");
    lf::Kinematics target;
    if (int s = read_kinematics(t, target)) return s;

    const int count = span > kTimeTolerance ? static_cast<int>(std::ceil(span / t->dt - 1e-9)) : 0;
    double mean[LF_LOADS_SIZE] = {0};
    if (count == 0) {  // same time, new kinematics: re-evaluate without advancing
        t->rotor.evaluate(target, t->wind, t->inputs, t->step_loads, t->step_channels);
        std::memcpy(mean, t->step_loads, sizeof mean);
    } else {
        const double h = span / count;
        for (int i = 1; i <= count; ++i) {
            const lf::Kinematics k = i == count ? target : lf::interpolate(t->previous, target, double(i) / count, span);
            t->inputs.azimuth = std::fmod(t->inputs.azimuth + t->inputs.omega * h, 2.0 * 3.14159265358979323846);
            t->rotor.evaluate(k, t->wind, t->inputs, t->step_loads, t->step_channels);
            for (int j = 0; j < LF_LOADS_SIZE; ++j) mean[j] += t->step_loads[j] / count;
        }
    }
    if (!finite(t->step_loads, LF_LOADS_SIZE)) return t->fail(LF_ERR_NUMERIC, "lf_step: the loads are not finite");
    t->previous = target;
    t->time = t_end;
    publish(t);
    if (t->mean_loads) std::memcpy(t->mean_loads, mean, sizeof mean);
    return t->ok();
    LF_END(t)
}

LF_EXPORT double lf_time(const lf_turbine *t) { return t ? t->time : std::nan(""); }
