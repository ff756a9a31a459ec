#include "turbine.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace lf {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

Turbine::Turbine(const TurbineModel &model)
    : dt(model.time_step), model_(model), rotor_(model), drivetrain_(model), tower_(model), blades_(model) {
    tower_forcing_.drag = &rotor_.tower_forces();
    tower_.hold_rotor(true);  // no controller: the rotor turns at the prescribed speed
}

void Turbine::set_controller(std::unique_ptr<Controller> controller, double dt_controller) {
    controller_ = std::move(controller);
    requested_controller_dt_ = dt_controller;
    tower_.hold_rotor(controller_ == nullptr);
}

void Turbine::set_pitch_actuator(int kind, double parameter, double damping, double rate_limit) {
    for (auto &a : actuators_) a.configure(kind, parameter, damping, rate_limit);
}

void Turbine::evaluate(const Kinematics &k, double h) {
    const bool flex = tower_.active();
    rotor_.evaluate(k, wind, time_, h, inputs, loads_, channels_, flex ? &tower_ : nullptr, &blades_);
    aero_torque_ = channels_[kRtAeroMxh];
    Vec3 spin_moment = Vec3::Zero();
    Blades::Loads elastic, relative;  // of the deflected blades (zero when rigid), about the base
    blades_.elastic_loads(k.position, elastic, relative);
    for (int i = 0; i < 3; ++i) loads_[i] += elastic.force[i], loads_[3 + i] += elastic.moment[i];
    if (model_.spin_reaction) {
        // The nacelle feels -dH/dt of the spin H = spin_momentum * xs: H's rate along the shaft and
        // its turning with the body (gyroscopic); the host's rigid body holds the rest of the rotor.
        // On a flexible tower the nacelle turns with the tower top.
        const Mat3 &r = k.orientation;
        Mat3 nacelle = r;
        Vec3 w = k.angular_velocity;
        if (flex) {
            const Vec3 theta = tower_.top_rotation();
            const double angle = theta.norm();
            if (angle > 0.0) nacelle = r * Eigen::AngleAxisd(angle, theta / angle).toRotationMatrix();
            w += r * tower_.top_angular_velocity();
        }
        const Vec3 xs = nacelle * rotor_.shaft_axis();
        spin_moment = -spin_momentum_rate_ * xs - drivetrain_.spin_momentum() * w.cross(xs);
        for (int i = 0; i < 3; ++i) loads_[3 + i] += spin_moment[i];
    }
    rna_force_ = rotor_.rotor_force() + elastic.force;  // on the nacelle and rotor, about the base
    rna_moment_ = rotor_.rotor_moment() + elastic.moment + spin_moment;
    if (flex) {  // the loads on the RNA about the deflected top, for the next tower step
        // The blades' elastic loads but for the relative accelerations' part, which the structure's
        // solve couples. About the shaft of a free rotor the nacelle feels only the generator: the
        // elastic loads' torque there is the rotor's, and spin_moment took the coupled part from the
        // rotor's rigid spin, so that part is given back.
        const Vec3 top = k.orientation * (Vec3(0.0, 0.0, tower_.length()) + tower_.top_displacement());
        const Vec3 force = rotor_.rotor_force() + elastic.force - relative.force;
        Vec3 moment = rotor_.rotor_moment() + spin_moment + elastic.moment - relative.moment;
        if (controller_) {
            const Vec3 xs = k.orientation * rotor_.shaft_axis();
            const Vec3 apex = blades_.frame(0).apex - k.position;
            const double explicit_torque = xs.dot(elastic.moment - relative.moment - apex.cross(elastic.force - relative.force));
            const double coupled_torque = xs.dot(relative.moment - apex.cross(relative.force));
            moment += (coupled_torque - explicit_torque) * xs;
        }
        tower_forcing_.top_force = force;
        tower_forcing_.top_moment = moment - top.cross(force);
    }
    std::memcpy(aero_loads_, loads_, sizeof loads_);
    finish_loads(k);
    const double ratio = model_.gearbox_ratio;
    // Without a controller the generator holds the prescribed speed: it balances the aerodynamic torque.
    const double torque = controller_ ? generator_torque_ : aero_torque_ * model_.gearbox_efficiency / ratio;
    const double gen_speed = controller_ ? drivetrain_.generator_speed() : inputs.omega * ratio;
    channels_[kGenSpeed] = gen_speed * 30.0 / kPi;
    channels_[kGenTq] = torque * 1e-3;
    channels_[kGenPwr] = torque * gen_speed * model_.generator_efficiency * 1e-3;
}

void Turbine::finish_loads(const Kinematics &k) {
    std::memcpy(loads_, aero_loads_, sizeof loads_);
    tower_.add_elastic_loads(k, loads_);
}

void Turbine::tower_channels(const Kinematics &k) {
    double base[LF_LOADS_SIZE];
    tower_.base_loads(k, aero_loads_, base);
    for (int i = 0; i < 6; ++i) channels_[kTwrBsFxt + i] = base[i] * 1e-3;
    double bearing[LF_LOADS_SIZE];
    tower_.top_loads(k, rna_force_, rna_moment_, bearing);
    for (int i = 0; i < 6; ++i) channels_[kYawBrFxp + i] = bearing[i] * 1e-3;
    const Vec3 top = tower_.top_displacement();
    channels_[kYawBrTDxp] = channels_[kTTDspFA] = top.x();
    channels_[kYawBrTDyp] = channels_[kTTDspSS] = top.y();
}

void Turbine::blade_channels() {
    const Blades::Frame &f = blades_.frame(0);
    const Vec3 tip = blades_.tip_displacement(0), root = blades_.root_moment(0);
    channels_[kOoPDefl1] = channels_[kTipDxc1] = tip.dot(f.out_of_plane);
    channels_[kIPDefl1] = channels_[kTipDyc1] = tip.dot(f.in_plane);
    channels_[kRootMxc1] = root.dot(f.out_of_plane) * 1e-3;
    channels_[kRootMyc1] = root.dot(f.in_plane) * 1e-3;
}

int Turbine::call_controller(int status, const Kinematics &k, std::string &error) {
    lf_controller_io &io = io_;
    io.status = status;
    io.time = time_;
    io.dt = controller_dt_;
    io.rotor_speed = drivetrain_.rotor_speed();
    io.generator_speed = drivetrain_.generator_speed();
    for (int i = 0; i < 3; ++i) io.blade_pitch[i] = actuators_[i].pitch();
    io.generator_torque = generator_torque_;
    io.shaft_power = generator_torque_ * io.generator_speed;
    io.electrical_power = io.shaft_power * model_.generator_efficiency;
    const Vec3 x_nacelle = k.orientation.col(0);
    const double heading = std::atan2(x_nacelle.y(), x_nacelle.x());
    const double wx = rotor_.hub_wind().x(), wy = rotor_.hub_wind().y();  // the hub's, whatever Wind1Vel* samples
    io.hub_wind_speed = std::hypot(wx, wy);
    io.nacelle_heading = heading;
    io.yaw_error = std::remainder(std::atan2(wy, wx) - heading, 2.0 * kPi);
    io.azimuth = drivetrain_.azimuth();
    const Vec3 top = k.orientation * Vec3(0.0, 0.0, model_.tower_length);
    const Vec3 w = k.angular_velocity;
    const Vec3 a_top = k.acceleration + k.angular_acceleration.cross(top) + w.cross(w.cross(top));
    Vec3 a_local = k.orientation.transpose() * a_top;
    if (tower_.active()) a_local += tower_.top_acceleration();  // the nacelle's own, as ElastoDyn's
    io.tower_top_acceleration[0] = a_local.x();
    io.tower_top_acceleration[1] = a_local.y();
    Vec3 alpha_local = k.orientation.transpose() * k.angular_acceleration;
    if (tower_.active()) alpha_local += tower_.top_angular_acceleration();  // ElastoDyn's NcIMURA* nod with the top
    for (int i = 0; i < 3; ++i) io.nacelle_angular_acceleration[i] = alpha_local[i];
    const Eigen::AngleAxisd turn(k.orientation * start_.orientation.transpose());
    const Vec3 rotation = turn.angle() * turn.axis();
    for (int i = 0; i < 3; ++i) {
        io.platform[i] = k.position[i] - start_.position[i];
        io.platform[3 + i] = rotation[i];
        io.platform[6 + i] = k.velocity[i];
        io.platform[9 + i] = w[i];
        io.platform[12 + i] = k.acceleration[i];
        io.platform[15 + i] = k.angular_acceleration[i];
    }
    log_.record(io);
    const int result = controller_->call(io);
    if (result < 0) {
        error = "controller stopped the run at t = " + std::to_string(time_) + " s: " +
                (io.message[0] ? std::string(io.message) : std::string("(no message)"));
        return LF_ERR_CONTROLLER;
    }
    const double values[4] = {io.generator_torque_demand, io.pitch_demand[0], io.pitch_demand[1], io.pitch_demand[2]};
    for (double v : values)
        if (!std::isfinite(v)) {
            error = "controller returned a non-finite demand at t = " + std::to_string(time_) + " s";
            return LF_ERR_CONTROLLER;
        }
    return LF_OK;
}

double Turbine::nacelle_rate_(const Kinematics &k) const {
    Vec3 w = k.angular_velocity;
    if (tower_.active()) w += k.orientation * tower_.top_angular_velocity();
    return (k.orientation * rotor_.shaft_axis()).dot(w);
}

FreeSpin Turbine::free_spin_(const Kinematics &k) {
    FreeSpin spin;
    if (controller_ && blades_.active() && !drivetrain_.flexible()) {
        spin.drivetrain = &drivetrain_;
        spin.torque = drivetrain_.net_torque(aero_torque_, generator_torque_);
        spin.axis = k.orientation * rotor_.shaft_axis();
    }
    return spin;
}

void Turbine::advance(const Kinematics &k, double h, double weight) {
    if (controller_) {
        for (int i = 0; i < model_.num_blades; ++i) inputs.pitch[i] = actuators_[i].step(h, io_.pitch_demand[i]);
        generator_torque_ = io_.generator_torque_demand;
    }
    const double momentum = drivetrain_.spin_momentum();
    const FreeSpin spin = free_spin_(k);  // before the step: the torques of the last evaluation
    if (blades_.active()) {
        step_structure(tower_, blades_, h, k, tower_forcing_, weight, spin);
    } else {
        tower_.step(h, k, tower_forcing_, weight);
    }
    if (controller_) {
        if (!spin.drivetrain) drivetrain_.step(h, aero_torque_, generator_torque_, nacelle_rate_(k));
        spin_momentum_rate_ = (drivetrain_.spin_momentum() - momentum) / h;
        inputs.azimuth = drivetrain_.azimuth();
        inputs.omega = drivetrain_.rotor_speed();
    } else {
        inputs.azimuth = std::fmod(inputs.azimuth + inputs.omega * h, 2.0 * kPi);
        drivetrain_.reset(inputs.azimuth, inputs.omega);  // held at the prescribed speed: no spin rate
    }
    time_ += h;
    evaluate(k, h);
}

int Turbine::start(const Kinematics &k, double t0, std::string &error) {
    start_ = previous_ = k;
    time_ = t0;
    drivetrain_.reset(inputs.azimuth, inputs.omega);
    for (int i = 0; i < 3; ++i) actuators_[i].reset(inputs.pitch[i]);
    generator_torque_ = 0.0;
    log_.clear();
    tower_.start(k, tower_forcing_);  // at rest; its accelerations follow once the rotor's loads are known
    blades_.start();                  // the same
    evaluate(k, 0.0);
    if (blades_.active()) {
        start_structure(tower_, blades_, k, tower_forcing_, FreeSpin{});
    } else if (tower_.active()) {
        tower_.start(k, tower_forcing_);
    }
    if (tower_.active()) finish_loads(k);
    if (controller_) {
        controller_dt_ = requested_controller_dt_ > 0.0 ? requested_controller_dt_ : dt;
        io_.pitch_demand[0] = io_.pitch_demand[1] = io_.pitch_demand[2] = inputs.pitch[0];
        if (int s = call_controller(0, k, error)) return s;
        generator_torque_ = io_.generator_torque_demand;
        next_call_ = t0 + controller_dt_;
        evaluate(k, 0.0);
    }
    std::memcpy(mean_loads_, loads_, sizeof loads_);
    reaction_ = tower_.inertial_reaction(k);
    tower_channels(k);
    blade_channels();
    running_ = true;
    ended_ = false;
    return LF_OK;
}

int Turbine::step(const Kinematics &target, double t_end, std::string &error) {
    const double span = t_end - time_;
    const int count = span > 1e-9 ? static_cast<int>(std::ceil(span / dt - 1e-9)) : 0;
    if (count == 0) {  // same time, new kinematics: re-evaluate without advancing
        evaluate(target, 0.0);
        std::memcpy(mean_loads_, loads_, sizeof loads_);
        reaction_ = tower_.inertial_reaction(target);
    } else {
        const double h = span / count;
        double mean[LF_LOADS_SIZE] = {0};
        tower_.begin_step();
        for (int i = 1; i <= count; ++i) {
            if (controller_ && time_ >= next_call_ - 1e-6 * controller_dt_) {
                const Kinematics now = i == 1 ? previous_ : interpolate(previous_, target, double(i - 1) / count, span);
                if (int s = call_controller(1, now, error)) return s;
                next_call_ += controller_dt_;
            }
            const Kinematics k = i == count ? target : interpolate(previous_, target, double(i) / count, span);
            advance(k, h, double(i) / count);
            const Vec6 reaction = tower_.inertial_reaction(k);
            for (int j = 0; j < LF_LOADS_SIZE; ++j) mean[j] += (loads_[j] - reaction[j]) / count;
        }
        // The tower's inertial reaction at the end, not its mean: an implicit host balances it there.
        reaction_ = tower_.inertial_reaction(target);
        for (int j = 0; j < LF_LOADS_SIZE; ++j) mean[j] += reaction_[j];
        time_ = t_end;  // exactly, whatever the rounding of the sub-steps
        std::memcpy(mean_loads_, mean, sizeof mean);
    }
    tower_channels(target);  // once per call: the host reads channels between calls
    blade_channels();
    previous_ = target;
    return LF_OK;
}

void Turbine::correct(const Kinematics &actual) {
    const Mat3 rt = previous_.orientation.transpose();
    Vec6 delta;
    delta << rt * (actual.acceleration - previous_.acceleration),
        rt * (actual.angular_acceleration - previous_.angular_acceleration);
    tower_.correct(delta);
    previous_ = actual;
    reaction_ = tower_.inertial_reaction(actual);
    tower_channels(actual);
}

Mat6 Turbine::load_sensitivity(double span) const {
    const int count = span > 1e-9 ? static_cast<int>(std::ceil(span / dt - 1e-9)) : 0;
    return tower_.load_sensitivity(span, count);
}

int Turbine::end(std::string &error) {
    if (ended_ || !running_) return LF_OK;
    ended_ = true;
    running_ = false;
    if (controller_) return call_controller(-1, previous_, error);
    return LF_OK;
}

namespace {

void put_kinematics(StateWriter &w, const Kinematics &k) {
    w.put_matrix(k.position), w.put_matrix(k.orientation), w.put_matrix(k.velocity);
    w.put_matrix(k.angular_velocity), w.put_matrix(k.acceleration), w.put_matrix(k.angular_acceleration);
}

void get_kinematics(StateReader &r, Kinematics &k) {
    r.get_matrix(k.position), r.get_matrix(k.orientation), r.get_matrix(k.velocity);
    r.get_matrix(k.angular_velocity), r.get_matrix(k.acceleration), r.get_matrix(k.angular_acceleration);
}

}  // namespace

void Turbine::save(StateWriter &w) const {
    w.put(dt), w.put(static_cast<std::uint8_t>(controller_ != nullptr));
    w.put(time_), w.put(inputs.azimuth), w.put(inputs.omega), w.put(inputs.pitch);
    drivetrain_.save(w);
    for (const PitchActuator &a : actuators_) a.save(w);
    tower_.save(w);
    blades_.save(w);
    rotor_.save(w);
    w.put_matrix(tower_forcing_.top_force), w.put_matrix(tower_forcing_.top_moment);
    w.put_matrix(rna_force_), w.put_matrix(rna_moment_);
    w.put(aero_loads_), w.put(loads_), w.put(mean_loads_), w.put(channels_);
    w.put(controller_dt_), w.put(next_call_), w.put(generator_torque_), w.put(aero_torque_);
    w.put(spin_momentum_rate_);
    put_kinematics(w, previous_);
    put_kinematics(w, start_);
    w.put(io_.generator_torque_demand), w.put(io_.pitch_demand);
    log_.save(w);
}

int Turbine::restore(StateReader &r, size_t limit, std::string &error) {
    running_ = false;
    double saved_dt = 0.0;
    std::uint8_t saved_controller = 0;
    r.get(saved_dt), r.get(saved_controller);
    if (r.ok() && saved_dt != dt) {
        error = "the state was saved with time step " + std::to_string(saved_dt) + " s, this instance has " +
                std::to_string(dt) + " s";
        return LF_ERR_ARGUMENT;
    }
    if (r.ok() && (saved_controller != 0) != (controller_ != nullptr)) {
        error = saved_controller ? "the state was saved with a controller; set the same one before restoring"
                                 : "the state was saved without a controller, this instance has one";
        return LF_ERR_ARGUMENT;
    }
    r.get(time_), r.get(inputs.azimuth), r.get(inputs.omega), r.get(inputs.pitch);
    drivetrain_.restore(r);
    for (PitchActuator &a : actuators_) a.restore(r);
    tower_.restore(r);
    blades_.restore(r);
    rotor_.restore(r);
    r.get_matrix(tower_forcing_.top_force), r.get_matrix(tower_forcing_.top_moment);
    r.get_matrix(rna_force_), r.get_matrix(rna_moment_);
    r.get(aero_loads_), r.get(loads_), r.get(mean_loads_), r.get(channels_);
    r.get(controller_dt_), r.get(next_call_), r.get(generator_torque_), r.get(aero_torque_);
    r.get(spin_momentum_rate_);
    get_kinematics(r, previous_);
    get_kinematics(r, start_);
    reaction_ = tower_.inertial_reaction(previous_);
    double torque_demand = 0.0, pitch_demand[3] = {0, 0, 0};
    r.get(torque_demand), r.get(pitch_demand);
    log_.restore(r, limit);
    if (r.ok() && !r.at_end()) r.fail("the state has bytes past its end");
    if (!r.ok()) {
        error = "state of another layout: " + r.error();
        return LF_ERR_ARGUMENT;
    }
    if (controller_) {  // a fresh controller, brought to the saved state by its calls again
        lf_controller_io io{};
        const long refused = log_.replay(*controller_, io);
        if (refused >= 0) {
            error = "the controller refused call " + std::to_string(refused) + " of its replay: " + io.message;
            return LF_ERR_CONTROLLER;
        }
        const bool same = io.generator_torque_demand == torque_demand && io.pitch_demand[0] == pitch_demand[0] &&
                          io.pitch_demand[1] == pitch_demand[1] && io.pitch_demand[2] == pitch_demand[2];
        if (!same) {
            error = "the controller's replay of " + std::to_string(log_.calls()) +
                    " calls did not reach the saved demands (generator torque " +
                    std::to_string(io.generator_torque_demand) + " N m, saved " + std::to_string(torque_demand) +
                    " N m): the controller is not deterministic, or not the one the state was saved with";
            return LF_ERR_CONTROLLER;
        }
        io_ = io;
    }
    running_ = true;
    ended_ = false;
    return LF_OK;
}

}  // namespace lf
