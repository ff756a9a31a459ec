// One turbine in time: the rotor, its drivetrain, pitch actuators and
// controller, sub-stepped between host steps.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "actuator.hpp"
#include "blade.hpp"
#include "controller.hpp"
#include "controller_log.hpp"
#include "drivetrain.hpp"
#include "kinematics.hpp"
#include "libfast.h"
#include "model.hpp"
#include "rotor.hpp"
#include "state_io.hpp"
#include "structure.hpp"
#include "tower.hpp"
#include "wind.hpp"

namespace lf {

class Turbine {
  public:
    explicit Turbine(const TurbineModel &model);

    // Configuration, before start.
    SteadyWind wind;
    RotorInputs inputs;  // rotor speed and pitch: prescribed, or initial with a controller
    double dt;
    void set_controller(std::unique_ptr<Controller> controller, double dt);
    void set_pitch_actuator(int kind, double parameter, double damping, double rate_limit);
    void set_wind_probe(const Vec3 *point) { rotor_.set_wind_probe(point); }

    // Each returns an LF_ status; on failure `error` says why.
    int start(const Kinematics &k, double t0, std::string &error);
    int step(const Kinematics &target, double t_end, std::string &error);
    // The host's solution at the end of the last step, which its target only predicted: correct the
    // tower's modes for the difference and start the next step from it (lf_correct).
    void correct(const Kinematics &actual);
    // lf_load_sensitivity: the inertial reaction's change with a step's target base acceleration.
    Mat6 load_sensitivity(double span) const;
    int end(std::string &error);

    // The whole evolving state, each component writing its own part (lf_save_state). restore reads it
    // back into a configured, unstarted instance (or a running one without a controller) and replays
    // the controller's log; on failure the instance is left unstarted and `error` says why.
    void save(StateWriter &w) const;
    int restore(StateReader &r, size_t limit, std::string &error);
    bool has_controller() const { return controller_ != nullptr; }

    double time() const { return time_; }
    bool running() const { return running_; }
    const double *loads() const { return loads_; }
    const double *mean_loads() const { return mean_loads_; }
    const Vec6 &reaction() const { return reaction_; }  // the tower's, at the end of the last step
    const double *channels() const { return channels_; }
    const TurbineModel &model() const { return model_; }

  private:
    void evaluate(const Kinematics &k, double h);
    void finish_loads(const Kinematics &k);    // loads_ from aero_loads_ and the tower state
    void tower_channels(const Kinematics &k);  // TwrBs*, YawBr*: at the end of a start or step
    void blade_channels();                     // OoPDefl1, IPDefl1, RootM*c1: the same
    void advance(const Kinematics &k, double h, double weight);
    FreeSpin free_spin_(const Kinematics &k);  // the rotor in the structure's solve, if it turns free
    double nacelle_rate_(const Kinematics &k) const;  // the nacelle's angular velocity about the shaft
    int call_controller(int status, const Kinematics &k, std::string &error);

    TurbineModel model_;
    Rotor rotor_;
    Drivetrain drivetrain_;
    Tower tower_;
    Blades blades_;
    Tower::Forcing tower_forcing_;  // of the last rotor evaluation, for the next tower step
    Vec3 rna_force_ = Vec3::Zero(), rna_moment_ = Vec3::Zero();  // the same on the nacelle and rotor, for YawBr*
    double aero_loads_[LF_LOADS_SIZE] = {0};  // aerodynamic (and spin-reaction) loads, before the tower's
    std::array<PitchActuator, 3> actuators_;
    std::unique_ptr<Controller> controller_;
    double requested_controller_dt_ = 0.0;  // 0: the turbine step at start
    double controller_dt_ = 0.0, next_call_ = 0.0;
    lf_controller_io io_{};
    ControllerLog log_;  // every controller call since start, for a restore's replay
    double generator_torque_ = 0.0;  // applied, high-speed shaft
    double aero_torque_ = 0.0;
    double spin_momentum_rate_ = 0.0;  // over the last sub-step (N m)
    Kinematics previous_, start_;
    double time_ = 0.0;
    bool running_ = false, ended_ = false;
    double loads_[LF_LOADS_SIZE] = {0}, mean_loads_[LF_LOADS_SIZE] = {0};
    Vec6 reaction_ = Vec6::Zero();
    double channels_[kChannelCount] = {0};
};

}  // namespace lf
