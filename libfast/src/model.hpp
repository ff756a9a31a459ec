// The turbine model: what libfast needs to know about a rotor, read from the
// orcawind turbine-model text format (see docs/turbine-model.md).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace lf {

struct BladeNode {
    double span;       // along the pitch axis from the blade root (m)
    double curve_ac;   // out-of-plane offset of the aerodynamic centre, + downwind (m)
    double sweep_ac;   // in-plane offset, + against the rotation (m)
    double curve_ang;  // local out-of-plane inclination, + downwind (rad)
    double twist;      // (rad), + reduces the angle of attack
    double chord;      // (m)
    int airfoil;       // 0-based index into TurbineModel::airfoils
};

// The unsteady-aerodynamics constants of an airfoil table (AeroDyn's airfoil file, InclUAdata),
// angles in rad, time constants in semi-chords of travel.
struct UnsteadyConstants {
    double alpha0 = 0, alpha1 = 0, alpha2 = 0;  // zero lift; f = 0.7 above and below alpha0
    double eta_e = 1, cn_alpha = 2 * 3.14159265358979323846;
    double t_f0 = 3, t_v0 = 6, t_p = 1.7, t_vl = 11;
    double b1 = 0.14, b2 = 0.53, b5 = 5, a1 = 0.3, a2 = 0.7, a5 = 1;
    double cn1 = 1.9, cn2 = -1.0, st_sh = 0.19, cd0 = 0, cm0 = 0, x_cp_bar = 0.2;
    double cutout = 45.0 * 3.14159265358979323846 / 180.0;  // |alpha| above which the static polar holds
    double filter_cutoff = 0.5;  // reduced frequency k of the low-pass on the angle of attack (at k U / (pi c) Hz)
};

struct AirfoilTable {
    std::vector<double> alpha;  // (rad), strictly increasing
    std::vector<double> cl, cd, cm;
    bool has_unsteady = false;  // the table carries UnsteadyConstants (without them it stays static, as in AeroDyn)
    UnsteadyConstants unsteady;
};

struct BemSwitches {
    bool tip_loss = true;
    bool hub_loss = true;
    bool tan_ind = true;    // tangential induction
    bool ai_drag = true;    // drag in the axial-induction equation
    bool ti_drag = true;    // drag in the tangential-induction equation
    bool skew_model = true; // Pitt/Peters skewed-wake redistribution
    bool curvature = true;  // blade prebend/sweep in element position and orientation
    double skew_factor = 15.0 * 3.14159265358979323846 / 32.0;
    bool tower_potential = false;  // AeroDyn TwrPotent 1: potential flow around the tower
    bool tower_shadow = false;     // AeroDyn TwrShadow 1: Powles's wake deficit downstream of the tower
    bool tower_drag = false;       // AeroDyn TwrAero: drag on the tower, added to the loads
    int dbemt_mode = 0;       // dynamic BEM (AeroDyn DBEMT_Mod): 0 off, 1 constant tau1, 2 tau1 from the flow
    double tau1_const = 0.0;  // s, for mode 1
    int ua_mode = 0;             // dynamic stall (AeroDyn UA_Mod): 0 off, 3 Beddoes-Leishman, 6 Oye
    double ua_start_rad = 0.0;   // fraction of the tip radius where dynamic stall starts (UAStartRad)
    double ua_end_rad = 1.0;     // and ends (UAEndRad)
    double speed_of_sound = 335.0;  // m/s, for the Mach number of the Beddoes-Leishman model
    double tolerance = 1e-6;  // on the inflow angle (rad)
    int max_iter = 100;
};

struct TurbineModel {
    std::string name;
    int num_blades = 3;
    double tip_radius = 0, hub_radius = 0;
    double precone = 0;      // (rad), OpenFAST sign: negative cones the tips upwind
    double shaft_tilt = 0;   // (rad), OpenFAST sign: negative lifts the upwind end
    double overhang = 0;     // yaw axis to rotor apex along the shaft, + downwind (m)
    double twr2shft = 0;     // tower top to the shaft, vertical (m)
    double tower_length = 0; // tower base to tower top (m)
    double air_density = 1.225;
    double kinematic_viscosity = 1.464e-5;
    // Drivetrain, used when a controller drives the rotor (ElastoDyn HubIner, GenIner, GBRatio,
    // GBoxEff, DTTorSpr, DTTorDmp, DrTrDOF; ServoDyn GenEff).
    double blade_inertia = 0.0;      // kg m^2, one blade about the shaft
    double hub_inertia = 0.0;        // kg m^2 about the shaft
    double generator_inertia = 0.0;  // kg m^2 about the high-speed shaft
    double gearbox_ratio = 1.0;
    double gearbox_efficiency = 1.0;
    double generator_efficiency = 1.0;
    double drivetrain_stiffness = 0.0;  // N m/rad, low-speed shaft
    double drivetrain_damping = 0.0;    // N m s/rad
    bool drivetrain_dof = false;        // torsional flexibility of the shaft
    // Add the spinning drivetrain's reaction on the nacelle (its spin acceleration and gyroscopic
    // moment) to the returned loads: the host's body carries the rotor's mass, not its spin.
    bool spin_reaction = true;
    double time_step = 0.02;
    BemSwitches bem;
    struct TowerNode {
        double height;    // above the tower base (m)
        double diameter;  // (m)
        double cd;        // drag coefficient
    };
    std::vector<TowerNode> tower;  // increasing height; empty: no tower aerodynamics
    // Tower structure (ElastoDyn's tower file) and the masses above it (ElastoDyn's), for the flexible
    // tower and the tower-base loads. Modes: 0 fore-aft 1, 1 fore-aft 2, 2 side-to-side 1, 3 side-to-side 2.
    struct TowerStation {
        double fraction;      // HtFract
        double mass_density;  // kg/m, AdjTwMa applied
        double fa_stiffness;  // N m^2, AdjFASt applied
        double ss_stiffness;  // N m^2, AdjSSSt applied
    };
    std::vector<TowerStation> tower_stations;
    std::array<std::array<double, 5>, 4> tower_modes{};  // coefficients of x^2 .. x^6 (TwFAM1Sh(2..6) ...)
    std::array<double, 4> tower_damping{};               // % of critical (TwrFADmp, TwrSSDmp)
    std::array<double, 4> tower_tuner{1.0, 1.0, 1.0, 1.0};  // FAStTunr, SSStTunr
    std::array<bool, 4> tower_dof{};                     // TwFADOF1, TwFADOF2, TwSSDOF1, TwSSDOF2
    int tower_elements = 20;                             // ElastoDyn TwrNodes
    bool tower_inertial_loads = true;                    // the elastic motion's inertial reaction in the loads
    double gravity = 9.80665;
    double yaw_bearing_mass = 0.0, nacelle_mass = 0.0, nacelle_yaw_inertia = 0.0;
    std::array<double, 3> nacelle_cm{};  // from the tower top (NacCMxn, NacCMyn, NacCMzn)
    double hub_mass = 0.0, hub_cm = 0.0;  // HubMass; HubCM from the apex along the shaft
    // One blade's mass and its first and second moments along the pitch axis from the rotor apex.
    double blade_mass = 0.0, blade_first_moment = 0.0, blade_second_moment = 0.0;
    bool tower_flexible() const { return tower_dof[0] || tower_dof[1] || tower_dof[2] || tower_dof[3]; }
    // Blade structure (ElastoDyn's blade file), the same for every blade, for the flexible blades.
    // Modes: 0 flapwise 1, 1 flapwise 2, 2 edgewise 1.
    struct BladeStation {
        double fraction;        // BlFract, of tip_radius - hub_radius
        double twist;           // StrcTwst (rad)
        double mass_density;    // kg/m, AdjBlMs applied
        double flap_stiffness;  // N m^2, AdjFlSt applied
        double edge_stiffness;  // N m^2, AdjEdSt applied
    };
    std::vector<BladeStation> blade_stations;
    std::array<std::array<double, 5>, 3> blade_modes{};  // coefficients of x^2 .. x^6 (BldFl1Sh, BldFl2Sh, BldEdgSh)
    std::array<double, 3> blade_damping{};               // % of critical (BldFlDmp(1, 2), BldEdDmp(1))
    std::array<double, 2> blade_flap_tuner{1.0, 1.0};    // FlStTunr(1, 2)
    std::array<bool, 3> blade_dof{};                     // FlapDOF1, FlapDOF2, EdgeDOF
    int blade_elements = 20;                             // ElastoDyn BldNodes
    bool blade_flexible() const { return blade_dof[0] || blade_dof[1] || blade_dof[2]; }
    std::vector<BladeNode> nodes;
    std::vector<AirfoilTable> airfoils;
};

// Parse and check a model. On failure returns false with a message that names
// the line and the key.
bool parse_model(std::string_view text, TurbineModel &model, std::string &error);

}  // namespace lf
