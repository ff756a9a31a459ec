// The rigid rotor on a rigid tower: blade-element geometry and velocities
// from the tower-base kinematics, a BEM solve per element, and the loads
// integrated to the tower base.
#pragma once

#include <array>
#include <vector>

#include "bem.hpp"
#include "blade.hpp"
#include "kinematics.hpp"
#include "model.hpp"
#include "polar.hpp"
#include "stall.hpp"
#include "state_io.hpp"
#include "tower.hpp"
#include "wind.hpp"

namespace lf {

// Output channels, OpenFAST names and units.
enum Channel : int {
    kAzimuth,
    kRotSpeed,
    kBldPitch1,
    kBldPitch2,
    kBldPitch3,
    kWind1VelX,
    kWind1VelY,
    kWind1VelZ,
    kRtAeroFxh,
    kRtAeroFyh,
    kRtAeroFzh,
    kRtAeroMxh,
    kRtAeroMyh,
    kRtAeroMzh,
    kRtAeroPwr,
    kRtAeroCp,
    kRtAeroCt,
    kRtAeroCq,
    kRtTSR,
    kRtVAvgxh,
    kRtSkew,
    kRtArea,
    kAeroFxi,
    kAeroFyi,
    kAeroFzi,
    kAeroMxi,
    kAeroMyi,
    kAeroMzi,
    kBEMIter,
    kGenSpeed,
    kGenTq,
    kGenPwr,
    kDBEMTau1,
    kTwrBsFxt,
    kTwrBsFyt,
    kTwrBsFzt,
    kTwrBsMxt,
    kTwrBsMyt,
    kTwrBsMzt,
    kYawBrTDxp,
    kYawBrTDyp,
    kTTDspFA,
    kTTDspSS,
    kOoPDefl1,
    kIPDefl1,
    kTipDxc1,
    kTipDyc1,
    kRootMxc1,
    kRootMyc1,
    kYawBrFxp,
    kYawBrFyp,
    kYawBrFzp,
    kYawBrMxp,
    kYawBrMyp,
    kYawBrMzp,
    kChannelCount
};

extern const char *const kChannelNames[kChannelCount];
extern const char *const kChannelUnits[kChannelCount];

// The rotor's time-varying inputs.
struct RotorInputs {
    double azimuth = 0.0;  // rad, blade 1
    double omega = 0.0;    // rad/s about the shaft's +x
    std::array<double, 3> pitch{0.0, 0.0, 0.0};
};

class Rotor {
  public:
    explicit Rotor(const TurbineModel &model);
    Rotor(const Rotor &) = delete;  // the dynamic-stall models point into polars_
    Rotor &operator=(const Rotor &) = delete;

    // Evaluates the loads; `loads` gets force and moment about the tower base
    // (global frame), `channels` every output channel.
    // h: the time since the last evaluation, by which dynamic states advance (0: re-evaluate only).
    // tower: the flexible tower the rotor stands on (null: rigid); the rotor then sits on its deflected
    // top and the tower nodes' drag sees their deflection velocity.
    // structure: the blades' structure (null: none); it gets each blade's frame and node forces, and
    // when active the nodes move with its deflection (position, rate and out-of-plane slope).
    void evaluate(const Kinematics &base, const SteadyWind &wind, double time, double h, const RotorInputs &in,
                  double *loads, double *channels, const Tower *tower = nullptr, Blades *structure = nullptr);
    const Vec3 &shaft_axis() const { return shaft_axis_; }  // turbine frame, + downwind
    // Where Wind1VelX/Y/Z sample the wind: a fixed global point (as InflowWind's WindVxiList), or null:
    // the moving hub.
    void set_wind_probe(const Vec3 *point) { probe_ = point ? *point : Vec3(), has_probe_ = point != nullptr; }
    const Vec3 &hub_wind() const { return hub_wind_; }  // global, at the hub, of the last evaluation
    // Of the last evaluation, global frame: the rotor's aerodynamic force and moment about the tower
    // base, the drag of each tower node (zero without tower drag).
    const Vec3 &rotor_force() const { return rotor_force_; }
    const Vec3 &rotor_moment() const { return rotor_moment_; }
    const std::vector<Vec3> &tower_forces() const { return tower_forces_; }
    // What the rotor carries between evaluations (rotor_state.cpp): each element's BEM guess and
    // dynamic-inflow filter states, and the loads of the last evaluation.
    void save(StateWriter &w) const;
    void restore(StateReader &r);

  private:
    struct Node {  // constant, per blade node
        double radius;      // hub radius + span, along the coned pitch axis
        double curve, sweep, cos_k, sin_k;
        Angle twist;
        double chord, weight;  // weight: trapezoidal length along the line of aerodynamic centres
        double disk_weight;    // its share of the disk-averaged induction that sets DBEMT's tau1
        double tip_const, hub_const;
        bool fixed;  // no momentum balance: a = 1, a' = 0 (a loss factor of zero, as AeroDyn)
        int polar;
        int stall;  // index into stall_, or -1: static polar (no unsteady constants, or outside UAStart/EndRad)
    };
    struct Element {  // per blade and node, per evaluation
        Vec3 position, normal, tangential;
        double radius = 0.0;  // from the shaft axis, deflected (AeroDyn's rLocal)
        ElementInflow inflow;
        ElementSolution solution;
        Angle phi_guess;     // the last quasi-steady inflow angle, where the next solve starts
        double slope = 0.0;  // of the BEM residual at phi_guess
        // dynamic BEM (Oye): quasi-steady, intermediate and filtered induced velocities (axial, tangential)
        double w_qs[2] = {0, 0}, w_int[2] = {0, 0}, w[2] = {0, 0};
        StallState stall;
    };

    struct Wake {  // per evaluation: the dynamic wake's filter and the skewed wake
        int dbemt;
        bool started, filter;  // filter: advance the filters by h
        double tau1, h;
        double decay1;  // exp(-h / tau1), the same for every element
        bool skewed;
        double skew;  // rad
    };
    double balance(Element &el, const Polar &polar, const Wake &wake, double downwind, long &iterations) const;
    void apply_dynamic_stall(const DynamicStall &stall, double chord, double h, Element &el) const;

    TurbineModel model_;
    std::vector<Polar> polars_;
    std::vector<DynamicStall> stall_;
    std::vector<Node> nodes_;
    std::vector<Element> elements_;  // blade-major
    Vec3 shaft_axis_, hub_;          // in the turbine frame
    double swept_radius_ = 0.0;  // the largest element radius of the last evaluation (AeroDyn's R_disk)
    bool have_guess_ = false;
    bool dbemt_started_ = false;
    double mean_induction_ = 0.0;  // disk average (disk_weight) of the last quasi-steady axial induction
    Vec3 rotor_force_ = Vec3::Zero(), rotor_moment_ = Vec3::Zero();
    Vec3 hub_wind_ = Vec3::Zero(), probe_ = Vec3::Zero();
    bool has_probe_ = false;
    std::vector<Vec3> tower_forces_;
};

}  // namespace lf
