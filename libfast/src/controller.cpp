#include "controller.hpp"

#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

namespace lf {
namespace {

using Discon = void (*)(float *avrSWAP, int *aviFAIL, const char *accINFILE, const char *avcOUTNAME, char *avcMSG);

constexpr int kSwapSize = 2048;  // OpenFAST's extended interface reaches record 1018
constexpr int kMessageSize = 1024;

// avrSWAP records (1-based, as the Bladed documentation numbers them).
enum Record {
    kStatus = 1, kTime = 2, kCommInterval = 3, kPitch1 = 4, kPitchActuatorType = 10, kShaftPower = 14,
    kElectricalPower = 15, kGeneratorSpeed = 20, kRotorSpeed = 21, kGeneratorTorque = 23, kYawError = 24,
    kHubWindSpeed = 27, kPitchControlType = 28, kPitch2 = 33, kPitch3 = 34, kNacelleYaw = 37,
    kPitchDemandCollective = 45, kTorqueDemand = 47, kMessageLength = 49, kInfileLength = 50,
    kOutnameLength = 51, kTowerTopFA = 53, kTowerTopSS = 54, kAzimuth = 60, kBlades = 61,
    kNacelleAngAccFA = 83, kPlatform = 1001
};

class BladedController final : public Controller {
  public:
    BladedController(void *deps, void *handle, Discon fn, std::string infile, std::string outname)
        : deps_(deps), handle_(handle), discon_(fn), infile_(std::move(infile)), outname_(std::move(outname)) {}
    ~BladedController() override {
        dlclose(handle_);
        dlclose(deps_);
    }

    int call(lf_controller_io &io) override {
        float *s = swap_.data() - 1;  // 1-based view
        s[kStatus] = static_cast<float>(io.status);
        s[kTime] = static_cast<float>(io.time);
        s[kCommInterval] = static_cast<float>(io.dt);
        s[kPitch1] = static_cast<float>(io.blade_pitch[0]);
        s[kPitch2] = static_cast<float>(io.blade_pitch[1]);
        s[kPitch3] = static_cast<float>(io.blade_pitch[2]);
        s[kPitchActuatorType] = 0.0f;  // pitch position demands
        s[kPitchControlType] = 0.0f;   // collective
        s[kShaftPower] = static_cast<float>(io.shaft_power);
        s[kElectricalPower] = static_cast<float>(io.electrical_power);
        s[kGeneratorSpeed] = static_cast<float>(io.generator_speed);
        s[kRotorSpeed] = static_cast<float>(io.rotor_speed);
        s[kGeneratorTorque] = static_cast<float>(io.generator_torque);
        s[kYawError] = static_cast<float>(io.yaw_error);
        s[kHubWindSpeed] = static_cast<float>(io.hub_wind_speed);
        s[kNacelleYaw] = static_cast<float>(io.nacelle_heading);
        s[kTowerTopFA] = static_cast<float>(io.tower_top_acceleration[0]);
        s[kTowerTopSS] = static_cast<float>(io.tower_top_acceleration[1]);
        s[kAzimuth] = static_cast<float>(io.azimuth);
        s[kBlades] = 3.0f;
        s[kNacelleAngAccFA] = static_cast<float>(io.nacelle_angular_acceleration[1]);
        for (int i = 0; i < 18; ++i) s[kPlatform + i] = static_cast<float>(io.platform[i]);
        s[kMessageLength] = static_cast<float>(kMessageSize);
        s[kInfileLength] = static_cast<float>(infile_.size() + 1);
        s[kOutnameLength] = static_cast<float>(outname_.size() + 1);

        int fail = 0;
        message_.fill('\0');
        discon_(swap_.data(), &fail, infile_.c_str(), outname_.c_str(), message_.data());
        message_.back() = '\0';
        const size_t n = std::min(std::strlen(message_.data()), sizeof io.message - 1);
        std::memcpy(io.message, message_.data(), n);
        io.message[n] = '\0';
        io.generator_torque_demand = s[kTorqueDemand];
        for (int k = 0; k < 3; ++k) io.pitch_demand[k] = s[kPitchDemandCollective];
        return fail;
    }

  private:
    void *deps_, *handle_;
    Discon discon_;
    std::string infile_, outname_;
    std::array<float, kSwapSize> swap_{};
    std::array<char, kMessageSize + 1> message_{};
};

class CallbackController final : public Controller {
  public:
    CallbackController(lf_controller_fn fn, void *user) : fn_(fn), user_(user) {}
    int call(lf_controller_io &io) override {
        io.message[0] = '\0';
        return fn_(user_, &io);
    }

  private:
    lf_controller_fn fn_;
    void *user_;
};

bool copy_file(const std::string &from, const std::string &to) {
    std::ifstream in(from, std::ios::binary);
    std::ofstream out(to, std::ios::binary | std::ios::trunc);
    out << in.rdbuf();
    return in.good() || in.eof() ? static_cast<bool>(out) : false;
}

}  // namespace

std::unique_ptr<Controller> load_bladed_controller(const std::string &library, const std::string &infile,
                                                   const std::string &outname, std::string &error) {
    struct stat info {};
    if (stat(library.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) {
        error = "controller library '" + library + "' does not exist";
        return nullptr;
    }
    // The original, loaded once, brings in the libraries it depends on (found
    // through its own run path); the private copy then resolves to them.
    void *deps = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!deps) {
        const char *why = dlerror();
        error = "cannot load controller library '" + library + "': " + (why ? why : "unknown reason");
        return nullptr;
    }
    const char *tmp = std::getenv("TMPDIR");
    std::string path = std::string(tmp && *tmp ? tmp : "/tmp") + "/libfast-controller-XXXXXX.so";
    std::vector<char> name(path.begin(), path.end());
    name.push_back('\0');
    const int fd = mkstemps(name.data(), 3);
    if (fd < 0) {
        dlclose(deps);
        error = "cannot create a private copy of the controller library in " + path.substr(0, path.rfind('/'));
        return nullptr;
    }
    close(fd);
    const std::string copy(name.data());
    void *handle = copy_file(library, copy) ? dlopen(copy.c_str(), RTLD_NOW | RTLD_LOCAL) : nullptr;
    const char *why = handle ? nullptr : dlerror();
    std::remove(copy.c_str());  // the mapping outlives the file
    if (!handle) {
        dlclose(deps);
        error = "cannot load a private copy of controller library '" + library + "': " + (why ? why : "copy failed");
        return nullptr;
    }
    auto fn = reinterpret_cast<Discon>(dlsym(handle, "DISCON"));
    if (!fn) {
        dlclose(handle);
        dlclose(deps);
        error = "'" + library + "' is not a Bladed-style controller: it has no DISCON function";
        return nullptr;
    }
    return std::make_unique<BladedController>(deps, handle, fn, infile, outname);
}

std::unique_ptr<Controller> callback_controller(lf_controller_fn fn, void *user) {
    return std::make_unique<CallbackController>(fn, user);
}

}  // namespace lf
