// The C ABI: argument checks, life-cycle state and the sub-step loop. Every
// entry point catches C++ exceptions so that none crosses the ABI.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include "libfast.h"
#include "stall.hpp"
#include "turbine.hpp"

#define LF_EXPORT extern "C" __attribute__((visibility("default")))
#define LF_STRINGIFY_(x) #x
#define LF_STRINGIFY(x) LF_STRINGIFY_(x)

namespace {

constexpr double kTimeTolerance = 1e-9;  // s, relative to the step

// Saved states: magic, format, library version, model fingerprint, payload size, payload, checksum.
// kStateFormat changes whenever a component's saved layout does.
constexpr char kStateMagic[8] = {'L', 'F', 'S', 'T', 'A', 'T', 'E', '\0'};
constexpr std::uint32_t kStateFormat = 8;  // 2: the sections' dynamic stall; 3: the blade modes; 4: the coupled structure;
                                           // 5: the loads on the yaw bearing; 6: the blades' aerodynamic stiffness;
                                           // 7: the inflow angles' sines and cosines, the hub's wind;
                                           // 8: Beddoes-Leishman's chordwise separation and flow-state factors
constexpr size_t kStateHeader = sizeof kStateMagic + 3 * sizeof(std::uint32_t) + 2 * sizeof(std::uint64_t);
constexpr size_t kStateTrailer = sizeof(std::uint64_t);

std::uint64_t fnv1a(const unsigned char *data, size_t size) {
    std::uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 1099511628211ull;
    return h;
}

void copy_message(const std::string &msg, char *buf, size_t size) {
    if (!buf || size == 0) return;
    std::snprintf(buf, size, "%s", msg.c_str());
}

}  // namespace

struct lf_turbine {
    explicit lf_turbine(const lf::TurbineModel &m) : turbine(m) {}

    lf::Turbine turbine;
    const double *kinematics = nullptr;
    double *loads = nullptr;
    double *outputs = nullptr;
    double *mean_loads = nullptr;
    double *reaction = nullptr;
    std::string error;
    std::uint64_t fingerprint = 0;  // of the model text: a saved state belongs to one model

    int fail(int status, const std::string &message) {
        error = message;
        return status;
    }
    int ok() {
        error.clear();
        return LF_OK;
    }
    int check(int status, const std::string &message) { return status == LF_OK ? ok() : fail(status, message); }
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
    (*out)->fingerprint = fnv1a(reinterpret_cast<const unsigned char *>(text), length);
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
    const lf::Turbine &tb = t->turbine;
    std::memcpy(t->loads, tb.loads(), LF_LOADS_SIZE * sizeof(double));
    std::memcpy(t->outputs, tb.channels(), lf::kChannelCount * sizeof(double));
    if (t->mean_loads) std::memcpy(t->mean_loads, tb.mean_loads(), LF_LOADS_SIZE * sizeof(double));
    if (t->reaction)
        for (int i = 0; i < LF_LOADS_SIZE; ++i) t->reaction[i] = tb.reaction()[i];
}

bool loads_finite(const lf_turbine *t) { return finite(t->turbine.loads(), LF_LOADS_SIZE); }

// The whole saved state of a running instance, framed.
std::vector<unsigned char> framed_state(const lf_turbine *t) {
    std::vector<unsigned char> blob(kStateHeader);
    lf::StateWriter w(blob);
    t->turbine.save(w);
    const std::uint64_t payload = blob.size() - kStateHeader;
    const std::uint64_t checksum = fnv1a(blob.data() + kStateHeader, payload);
    w.put(checksum);
    unsigned char *h = blob.data();
    const std::uint32_t numbers[3] = {kStateFormat, LF_VERSION_MAJOR, LF_VERSION_MINOR};
    std::memcpy(h, kStateMagic, sizeof kStateMagic);
    std::memcpy(h + sizeof kStateMagic, numbers, sizeof numbers);
    std::memcpy(h + sizeof kStateMagic + sizeof numbers, &t->fingerprint, sizeof t->fingerprint);
    std::memcpy(h + sizeof kStateMagic + sizeof numbers + sizeof t->fingerprint, &payload, sizeof payload);
    return blob;
}

// Checks the frame of a saved state; on success `payload`/`size` are its payload.
int check_frame(lf_turbine *t, const unsigned char *blob, size_t size, const unsigned char *&payload,
                size_t &payload_size) {
    const char *who = "lf_restore_state: ";
    if (size < kStateHeader + kStateTrailer || std::memcmp(blob, kStateMagic, sizeof kStateMagic) != 0)
        return t->fail(LF_ERR_ARGUMENT, std::string(who) + "not a libfast state (" + std::to_string(size) +
                                            " bytes without the LFSTATE header)");
    std::uint32_t numbers[3];
    std::uint64_t fingerprint = 0, length = 0;
    std::memcpy(numbers, blob + sizeof kStateMagic, sizeof numbers);
    std::memcpy(&fingerprint, blob + sizeof kStateMagic + sizeof numbers, sizeof fingerprint);
    std::memcpy(&length, blob + sizeof kStateMagic + sizeof numbers + sizeof fingerprint, sizeof length);
    if (numbers[0] != kStateFormat)
        return t->fail(LF_ERR_ARGUMENT, std::string(who) + "state format " + std::to_string(numbers[0]) +
                                            " (libfast " + std::to_string(numbers[1]) + "." +
                                            std::to_string(numbers[2]) + "), this libfast " LF_STRINGIFY(
                                                LF_VERSION_MAJOR) "." LF_STRINGIFY(LF_VERSION_MINOR) " reads format " +
                                            std::to_string(kStateFormat));
    if (fingerprint != t->fingerprint)
        return t->fail(LF_ERR_ARGUMENT, std::string(who) + "the state is of another turbine model");
    if (length != size - kStateHeader - kStateTrailer)
        return t->fail(LF_ERR_ARGUMENT, std::string(who) + "the state is truncated or padded: " +
                                            std::to_string(size) + " bytes, its header says " +
                                            std::to_string(length + kStateHeader + kStateTrailer));
    std::uint64_t checksum = 0;
    std::memcpy(&checksum, blob + size - kStateTrailer, sizeof checksum);
    if (checksum != fnv1a(blob + kStateHeader, length))
        return t->fail(LF_ERR_ARGUMENT, std::string(who) + "the state is corrupted (checksum mismatch)");
    payload = blob + kStateHeader;
    payload_size = static_cast<size_t>(length);
    return LF_OK;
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

LF_EXPORT void lf_destroy(lf_turbine *t) {
    if (!t) return;
    std::string ignored;
    try {
        t->turbine.end(ignored);  // the controller's last call, if lf_end was not called
    } catch (...) {
    }
    delete t;
}

LF_EXPORT const char *lf_last_error(const lf_turbine *t) { return t ? t->error.c_str() : "null lf_turbine handle"; }

LF_EXPORT int lf_set_time_step(lf_turbine *t, double dt) {
    LF_GUARD(t)
    if (!(dt > 0.0) || !std::isfinite(dt))
        return t->fail(LF_ERR_TIME, "lf_set_time_step: expected a positive time step, got " + std::to_string(dt));
    t->turbine.dt = dt;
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
    t->turbine.wind = {speed, ref_height, shear_exponent, direction, upflow, {}, {}};
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_set_wind_probe(lf_turbine *t, const double *point) {
    LF_GUARD(t)
    if (point && !finite(point, 3)) return t->fail(LF_ERR_ARGUMENT, "lf_set_wind_probe: non-finite point");
    const lf::Vec3 p = point ? lf::Vec3(point[0], point[1], point[2]) : lf::Vec3::Zero();
    t->turbine.set_wind_probe(point ? &p : nullptr);
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_bind_wind_field(lf_turbine *t, const float *field, int nt, int nz, int ny, double dt, double y0,
                                 double dy, double z0, double dz, double speed, double direction, int periodic,
                                 double x_start) {
    if (!t) return LF_ERR_NULL;
    if (!field) return t->fail(LF_ERR_NULL, "lf_bind_wind_field: null field");
    const double v[] = {dt, y0, dy, z0, dz, speed, direction, x_start};
    if (!finite(v, 8)) return t->fail(LF_ERR_ARGUMENT, "lf_bind_wind_field: non-finite argument");
    if (nt < 1 || nz < 1 || ny < 1 || !(dt > 0) || !(dy > 0) || !(dz > 0) || !(speed > 0))
        return t->fail(LF_ERR_ARGUMENT, "lf_bind_wind_field: expected nt, nz, ny >= 1 and dt, dy, dz, speed > 0");
    lf::SteadyWind &w = t->turbine.wind;
    w = lf::SteadyWind{};
    w.speed = speed, w.direction = direction;
    w.field = field, w.nt = nt, w.nz = nz, w.ny = ny, w.field_dt = dt;
    w.y0 = y0, w.dy = dy, w.z0 = z0, w.dz = dz, w.field_speed = speed, w.periodic = periodic != 0;
    w.x_start = x_start;
    return LF_OK;
}

LF_EXPORT int lf_set_wind_uniform(lf_turbine *t, int n, const double *times, const double *speeds,
                                  double ref_height, double shear_exponent, double direction, double upflow) {
    LF_GUARD(t)
    if (!times || !speeds) return t->fail(LF_ERR_NULL, "lf_set_wind_uniform: null array");
    if (n < 1) return t->fail(LF_ERR_ARGUMENT, "lf_set_wind_uniform: expected at least one sample, got " + std::to_string(n));
    if (!finite(times, n) || !finite(speeds, n)) return t->fail(LF_ERR_ARGUMENT, "lf_set_wind_uniform: non-finite sample");
    for (int i = 0; i < n; ++i) {
        if (speeds[i] < 0.0)
            return t->fail(LF_ERR_ARGUMENT, "lf_set_wind_uniform: speed " + std::to_string(i) + " is negative");
        if (i > 0 && !(times[i] > times[i - 1]))
            return t->fail(LF_ERR_ARGUMENT, "lf_set_wind_uniform: times must increase (sample " + std::to_string(i) + ")");
    }
    if (int s = lf_set_wind_steady(t, speeds[0], ref_height, shear_exponent, direction, upflow)) return s;
    t->turbine.wind.times.assign(times, times + n);
    t->turbine.wind.speeds.assign(speeds, speeds + n);
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_set_rotor_speed(lf_turbine *t, double omega) {
    LF_GUARD(t)
    if (!std::isfinite(omega)) return t->fail(LF_ERR_ARGUMENT, "lf_set_rotor_speed: non-finite rotor speed");
    t->turbine.inputs.omega = omega;
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_set_blade_pitch(lf_turbine *t, const double *pitch, int n) {
    LF_GUARD(t)
    if (!pitch) return t->fail(LF_ERR_NULL, "lf_set_blade_pitch: 'pitch' is a null pointer");
    const int blades = t->turbine.model().num_blades;
    if (n != blades)
        return t->fail(LF_ERR_ARGUMENT, "lf_set_blade_pitch: expected " + std::to_string(blades) +
                                            " angles, got " + std::to_string(n));
    if (!finite(pitch, n)) return t->fail(LF_ERR_ARGUMENT, "lf_set_blade_pitch: non-finite angle");
    for (int i = 0; i < n; ++i) t->turbine.inputs.pitch[i] = pitch[i];
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_set_azimuth(lf_turbine *t, double azimuth) {
    LF_GUARD(t)
    if (t->turbine.running()) return t->fail(LF_ERR_STATE, "lf_set_azimuth: only before lf_start");
    if (!std::isfinite(azimuth)) return t->fail(LF_ERR_ARGUMENT, "lf_set_azimuth: non-finite azimuth");
    t->turbine.inputs.azimuth = azimuth;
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

LF_EXPORT int lf_bind_reaction(lf_turbine *t, double *reaction) {
    LF_GUARD(t)
    if (!reaction) return t->fail(LF_ERR_NULL, "lf_bind_reaction: null array");
    t->reaction = reaction;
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

LF_EXPORT int lf_set_controller_bladed(lf_turbine *t, const char *library, const char *infile, const char *outname,
                                       double dt) {
    LF_GUARD(t)
    if (!library || !infile || !outname) return t->fail(LF_ERR_NULL, "lf_set_controller_bladed: null argument");
    if (t->turbine.running()) return t->fail(LF_ERR_STATE, "lf_set_controller_bladed: only before lf_start");
    if (!(dt >= 0.0)) return t->fail(LF_ERR_TIME, "lf_set_controller_bladed: dt must be >= 0");
    std::string error;
    auto controller = lf::load_bladed_controller(library, infile, outname, error);
    if (!controller) return t->fail(LF_ERR_CONTROLLER, error);
    t->turbine.set_controller(std::move(controller), dt);
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_set_controller_callback(lf_turbine *t, lf_controller_fn fn, void *user, double dt) {
    LF_GUARD(t)
    if (!fn) return t->fail(LF_ERR_NULL, "lf_set_controller_callback: null function");
    if (t->turbine.running()) return t->fail(LF_ERR_STATE, "lf_set_controller_callback: only before lf_start");
    if (!(dt >= 0.0)) return t->fail(LF_ERR_TIME, "lf_set_controller_callback: dt must be >= 0");
    t->turbine.set_controller(lf::callback_controller(fn, user), dt);
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_set_pitch_actuator(lf_turbine *t, int kind, double parameter, double damping, double rate_limit) {
    LF_GUARD(t)
    if (kind < 0 || kind > 2) return t->fail(LF_ERR_ARGUMENT, "lf_set_pitch_actuator: kind must be 0, 1 or 2, got " + std::to_string(kind));
    if (kind > 0 && !(parameter > 0.0))
        return t->fail(LF_ERR_ARGUMENT, "lf_set_pitch_actuator: the time constant or natural frequency must be > 0");
    if (kind == 2 && !(damping > 0.0)) return t->fail(LF_ERR_ARGUMENT, "lf_set_pitch_actuator: damping must be > 0");
    if (!(rate_limit >= 0.0)) return t->fail(LF_ERR_ARGUMENT, "lf_set_pitch_actuator: rate_limit must be >= 0");
    t->turbine.set_pitch_actuator(kind, parameter, damping, rate_limit);
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_start(lf_turbine *t, double t0) {
    LF_GUARD(t)
    if (int s = check_bound(t, "lf_start")) return s;
    if (!std::isfinite(t0)) return t->fail(LF_ERR_TIME, "lf_start: non-finite start time");
    lf::Kinematics k;
    if (int s = read_kinematics(t, k)) return s;
    std::string error;
    if (int s = t->turbine.start(k, t0, error)) return t->fail(s, error);
    if (!loads_finite(t)) return t->fail(LF_ERR_NUMERIC, "lf_start: the loads are not finite");
    publish(t);
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_step(lf_turbine *t, double t_end) {
    LF_GUARD(t)
    if (int s = check_bound(t, "lf_step")) return s;
    if (!t->turbine.running()) return t->fail(LF_ERR_STATE, "lf_step: call lf_start first (and not after lf_end)");
    if (!std::isfinite(t_end)) return t->fail(LF_ERR_TIME, "lf_step: non-finite time");
    const double now = t->turbine.time();
    if (t_end - now < -kTimeTolerance * std::max(1.0, std::fabs(now)))
        return t->fail(LF_ERR_TIME, "lf_step: time " + std::to_string(t_end) + " s is before the current time " +
                                        std::to_string(now) + " s (steps cannot go backwards)");
    lf::Kinematics target;
    if (int s = read_kinematics(t, target)) return s;
    std::string error;
    if (int s = t->turbine.step(target, std::max(t_end, now), error)) return t->fail(s, error);
    if (!loads_finite(t)) return t->fail(LF_ERR_NUMERIC, "lf_step: the loads are not finite");
    publish(t);
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_correct(lf_turbine *t) {
    LF_GUARD(t)
    if (int s = check_bound(t, "lf_correct")) return s;
    if (!t->turbine.running()) return t->fail(LF_ERR_STATE, "lf_correct: call lf_start and lf_step first");
    lf::Kinematics actual;
    if (int s = read_kinematics(t, actual)) return s;
    t->turbine.correct(actual);
    publish(t);
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_load_sensitivity(lf_turbine *t, double span, double *matrix) {
    LF_GUARD(t)
    if (!matrix) return t->fail(LF_ERR_NULL, "lf_load_sensitivity: null matrix");
    if (!(span > 0.0) || !std::isfinite(span))
        return t->fail(LF_ERR_ARGUMENT, "lf_load_sensitivity: the step must be > 0 s, got " + std::to_string(span));
    const lf::Mat6 m = t->turbine.load_sensitivity(span);
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) matrix[6 * i + j] = m(i, j);
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_end(lf_turbine *t) {
    LF_GUARD(t)
    std::string error;
    return t->check(t->turbine.end(error), error);
    LF_END(t)
}

LF_EXPORT double lf_time(const lf_turbine *t) { return t ? t->turbine.time() : std::nan(""); }

LF_EXPORT int lf_section_response(lf_turbine *t, int airfoil, int mode, double chord, double dt, int n,
                                  const double *alpha, const double *speed, double *cl, double *cd, double *cm) {
    LF_GUARD(t)
    if (!alpha || !speed || !cl || !cd || !cm) return t->fail(LF_ERR_NULL, "lf_section_response: a null array");
    const auto &airfoils = t->turbine.model().airfoils;
    const int count = static_cast<int>(airfoils.size());
    if (airfoil < 0 || airfoil >= count)
        return t->fail(LF_ERR_ARGUMENT, "lf_section_response: airfoil " + std::to_string(airfoil) + " outside 0.." +
                                            std::to_string(count - 1));
    if (mode != 0 && mode != 3 && mode != 6)
        return t->fail(LF_ERR_ARGUMENT, "lf_section_response: mode " + std::to_string(mode) + ", expected 0, 3 or 6");
    if (mode != 0 && !airfoils[airfoil].has_unsteady)
        return t->fail(LF_ERR_ARGUMENT, "lf_section_response: airfoil " + std::to_string(airfoil) +
                                            " has no unsteady constants");
    if (!(chord > 0 && std::isfinite(chord)) || !(dt > 0 && std::isfinite(dt)) || n < 1)
        return t->fail(LF_ERR_ARGUMENT, "lf_section_response: expected chord > 0, dt > 0 and n >= 1");
    if (!finite(alpha, n) || !finite(speed, n))
        return t->fail(LF_ERR_NUMERIC, "lf_section_response: non-finite angle of attack or speed");
    const lf::Polar polar(airfoils[airfoil]);
    const lf::DynamicStall stall(polar, airfoils[airfoil].unsteady);
    lf::StallState state;
    for (int i = 0; i < n; ++i) {
        const lf::Coefficients k =
            mode == 0 ? polar(alpha[i])
            : i == 0  ? stall.start(state, alpha[i])
                      : stall.step(state, mode, lf::angle(alpha[i]), speed[i], chord, dt,
                                   t->turbine.model().bem.speed_of_sound);
        cl[i] = k.cl, cd[i] = k.cd, cm[i] = k.cm;
    }
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_state_size(lf_turbine *t, size_t *size) {
    LF_GUARD(t)
    if (!size) return t->fail(LF_ERR_NULL, "lf_state_size: 'size' is a null pointer");
    *size = 0;
    if (!t->turbine.running()) return t->fail(LF_ERR_STATE, "lf_state_size: only between lf_start and lf_end");
    *size = framed_state(t).size();
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_save_state(lf_turbine *t, void *buffer, size_t size) {
    LF_GUARD(t)
    if (!buffer) return t->fail(LF_ERR_NULL, "lf_save_state: 'buffer' is a null pointer");
    if (!t->turbine.running()) return t->fail(LF_ERR_STATE, "lf_save_state: only between lf_start and lf_end");
    const std::vector<unsigned char> blob = framed_state(t);
    if (size < blob.size())
        return t->fail(LF_ERR_ARGUMENT, "lf_save_state: the buffer holds " + std::to_string(size) +
                                            " bytes, the state needs " + std::to_string(blob.size()) +
                                            " (lf_state_size)");
    std::memcpy(buffer, blob.data(), blob.size());
    return t->ok();
    LF_END(t)
}

LF_EXPORT int lf_restore_state(lf_turbine *t, const void *buffer, size_t size) {
    LF_GUARD(t)
    if (!buffer) return t->fail(LF_ERR_NULL, "lf_restore_state: 'buffer' is a null pointer");
    if (int s = check_bound(t, "lf_restore_state")) return s;
    if (t->turbine.running() && t->turbine.has_controller())
        return t->fail(LF_ERR_STATE, "lf_restore_state: this instance's controller has run already and cannot be "
                                     "rewound; restore into a fresh instance (before lf_start)");
    const unsigned char *payload = nullptr;
    size_t payload_size = 0;
    if (int s = check_frame(t, static_cast<const unsigned char *>(buffer), size, payload, payload_size)) return s;
    lf::StateReader reader(payload, payload_size);
    std::string error;
    if (int s = t->turbine.restore(reader, payload_size, error))
        return t->fail(s, "lf_restore_state: " + error + " (the instance is left unstarted)");
    publish(t);
    return t->ok();
    LF_END(t)
}
