"""The turbine model libfast reads, and its text form (docs/turbine-model.md)."""

from __future__ import annotations

from dataclasses import dataclass, field, fields

import numpy as np

FORMAT_VERSION = 1


@dataclass
class BemOptions:
    """AeroDyn's BEM switches, same meaning as its TipLoss/HubLoss/TanInd/AIDrag/TIDrag/Skew_Mod."""

    tip_loss: bool = True
    hub_loss: bool = True
    tan_ind: bool = True
    ai_drag: bool = True
    ti_drag: bool = True
    skew_model: bool = True
    curvature: bool = True
    skew_factor: float = 15.0 * np.pi / 32.0
    tower_potential: bool = False  # AeroDyn TwrPotent (potential flow around the tower)
    tower_shadow: bool = False  # AeroDyn TwrShadow 1 (Powles's deficit downstream of the tower)
    tower_drag: bool = False  # AeroDyn TwrAero
    dbemt_mode: int = 0  # AeroDyn DBEMT_Mod: 0 off, 1 constant tau1, 2 tau1 from the flow (3 is read as 1)
    tau1_const: float = 0.0
    ua_mode: int = 0  # AeroDyn UA_Mod: 0 off, 3 Beddoes-Leishman (2 is read as 3), 6 Oye
    ua_start_rad: float = 0.0  # AeroDyn UAStartRad, fraction of the tip radius
    ua_end_rad: float = 1.0  # AeroDyn UAEndRad
    speed_of_sound: float = 335.0  # m/s (SpdSound)
    tolerance: float = 1e-6
    max_iter: int = 100


BEM_FLAGS = tuple(f.name for f in fields(BemOptions) if f.type == "bool")  # the on/off switches


# AeroDyn's airfoil-file names of the dynamic-stall constants, in the order of the model file's
# `unsteady` line, with AeroDyn's defaults for the ones a file may leave at "Default".
UNSTEADY_KEYS = {
    "alpha0": None, "alpha1": None, "alpha2": None, "eta_e": 1.0, "C_nalpha": None,
    "T_f0": 3.0, "T_V0": 6.0, "T_p": 1.7, "T_VL": 11.0, "b1": 0.14, "b2": 0.53, "b5": 5.0,
    "A1": 0.3, "A2": 0.7, "A5": 1.0, "Cn1": None, "Cn2": None, "St_sh": 0.19, "Cd0": None, "Cm0": None,
    "x_cp_bar": 0.2, "UACutout": 45.0, "filtCutOff": 0.5,
}  # fmt: skip


@dataclass
class Airfoil:
    alpha_deg: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray
    unsteady: dict[str, float] | None = None  # UNSTEADY_KEYS -> value (angles in degrees), if the file has them


@dataclass
class TurbineModel:
    """Rotor and nacelle geometry in OpenFAST's conventions (angles in degrees here)."""

    name: str
    num_blades: int
    tip_radius: float
    hub_radius: float
    precone_deg: float
    shaft_tilt_deg: float
    overhang: float
    twr2shft: float
    tower_length: float
    air_density: float
    kinematic_viscosity: float
    blade: np.ndarray  # rows: span, curve_ac, sweep_ac, curve_ang_deg, twist_deg, chord, airfoil (1-based)
    airfoils: list[Airfoil]
    blade_inertia: float = 0.0  # kg m^2, one blade about the shaft (from ElastoDyn's BMassDen)
    hub_inertia: float = 0.0  # kg m^2 about the shaft (ElastoDyn HubIner)
    generator_inertia: float = 0.0  # kg m^2 about the high-speed shaft (ElastoDyn GenIner)
    gearbox_ratio: float = 1.0  # ElastoDyn GBRatio
    gearbox_efficiency: float = 1.0  # ElastoDyn GBoxEff / 100
    generator_efficiency: float = 1.0  # ServoDyn GenEff / 100
    drivetrain_stiffness: float = 0.0  # N m/rad (ElastoDyn DTTorSpr)
    drivetrain_damping: float = 0.0  # N m s/rad (ElastoDyn DTTorDmp)
    drivetrain_dof: bool = False  # ElastoDyn DrTrDOF
    spin_reaction: bool = True  # the spinning drivetrain's reaction (spin rate, gyroscopic) in the loads
    time_step: float = 0.02
    bem: BemOptions = field(default_factory=BemOptions)
    tower: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))  # height above base, diameter, cd
    # Not read by libfast's rotor: kept for the host (hub height, initial state).
    tower_base_height: float = 0.0
    rotor_speed_rpm: float = 0.0
    blade_pitch_deg: float = 0.0
    controller_infile: str = ""  # ServoDyn DLL_InFile, resolved
    controller_dt: float = 0.0  # ServoDyn DLL_DT; 0 = the turbine step
    # Tower structure (ElastoDyn tower file) and the masses above it, for the flexible tower and the
    # tower-base loads. Modes in the order fore-aft 1, fore-aft 2, side-to-side 1, side-to-side 2.
    # rows: HtFract, TMassDen, TwFAStif, TwSSStif (AdjTwMa, AdjFASt, AdjSSSt applied)
    tower_stations: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))
    tower_modes: np.ndarray = field(default_factory=lambda: np.zeros((4, 5)))  # coefficients of x^2 .. x^6
    tower_damping: tuple = (0.0, 0.0, 0.0, 0.0)  # % critical: TwrFADmp(1, 2), TwrSSDmp(1, 2)
    tower_tuner: tuple = (1.0, 1.0, 1.0, 1.0)  # FAStTunr(1, 2), SSStTunr(1, 2)
    tower_dof: tuple = (False, False, False, False)  # what libfast runs (rigid by default)
    deck_tower_dof: tuple = (False, False, False, False)  # the deck's TwFADOF1/2, TwSSDOF1/2
    tower_elements: int = 20  # ElastoDyn TwrNodes
    tower_inertial_loads: bool = True  # the elastic motion's inertial reaction in the loads returned to the host
    gravity: float = 9.81
    yaw_bearing_mass: float = 0.0
    nacelle_mass: float = 0.0
    nacelle_cm: tuple = (0.0, 0.0, 0.0)  # NacCMxn, NacCMyn, NacCMzn
    nacelle_yaw_inertia: float = 0.0
    hub_mass: float = 0.0
    hub_cm: float = 0.0
    blade_mass: float = 0.0  # one blade, and its first and second moments about the apex along its pitch axis
    blade_first_moment: float = 0.0
    blade_second_moment: float = 0.0
    # Blade structure (ElastoDyn blade file, the same for every blade), for the flexible blades. Modes in
    # the order flapwise 1, flapwise 2, edgewise 1.
    # rows: BlFract, StrcTwst (deg), BMassDen, FlpStff, EdgStff (AdjBlMs, AdjFlSt, AdjEdSt applied)
    blade_stations: np.ndarray = field(default_factory=lambda: np.zeros((0, 5)))
    blade_modes: np.ndarray = field(default_factory=lambda: np.zeros((3, 5)))  # coefficients of x^2 .. x^6
    blade_damping: tuple = (0.0, 0.0, 0.0)  # % critical: BldFlDmp(1, 2), BldEdDmp(1)
    blade_flap_tuner: tuple = (1.0, 1.0)  # FlStTunr(1, 2)
    blade_dof: tuple = (False, False, False)  # what libfast runs (rigid by default)
    deck_blade_dof: tuple = (False, False, False)  # the deck's FlapDOF1, FlapDOF2, EdgeDOF
    blade_elements: int = 20  # ElastoDyn BldNodes

    @property
    def hub_height(self) -> float:
        """Hub (rotor apex) height above the tower base, for the undeflected turbine."""
        return self.tower_length + self.twr2shft + self.overhang * np.sin(np.radians(self.shaft_tilt_deg))

    def to_text(self) -> str:
        out = [f"orcawind-turbine {FORMAT_VERSION}", f"name {self.name.replace(' ', '_') or 'turbine'}"]
        scalars = {
            "num_blades": self.num_blades,
            "tip_radius": self.tip_radius,
            "hub_radius": self.hub_radius,
            "precone_deg": self.precone_deg,
            "shaft_tilt_deg": self.shaft_tilt_deg,
            "overhang": self.overhang,
            "twr2shft": self.twr2shft,
            "tower_length": self.tower_length,
            "air_density": self.air_density,
            "kinematic_viscosity": self.kinematic_viscosity,
            "blade_inertia": self.blade_inertia,
            "hub_inertia": self.hub_inertia,
            "generator_inertia": self.generator_inertia,
            "gearbox_ratio": self.gearbox_ratio,
            "gearbox_efficiency": self.gearbox_efficiency,
            "generator_efficiency": self.generator_efficiency,
            "drivetrain_stiffness": self.drivetrain_stiffness,
            "drivetrain_damping": self.drivetrain_damping,
            "time_step": self.time_step,
        }
        out += [f"{k} {v!r}" for k, v in scalars.items()]  # plain floats and ints
        b = self.bem
        for flag in BEM_FLAGS:
            out.append(f"{flag} {int(getattr(b, flag))}")
        out.append(f"drivetrain_dof {int(self.drivetrain_dof)}")
        out.append(f"spin_reaction {int(self.spin_reaction)}")
        out += [f"skew_factor {b.skew_factor!r}", f"tolerance {b.tolerance!r}", f"max_iter {b.max_iter}"]
        out += [f"dbemt_mode {b.dbemt_mode}", f"tau1_const {b.tau1_const!r}"]
        out += [f"ua_mode {b.ua_mode}", f"ua_start_rad {b.ua_start_rad!r}", f"ua_end_rad {b.ua_end_rad!r}"]
        out.append(f"speed_of_sound {b.speed_of_sound!r}")
        if len(self.tower_stations):
            masses = {
                "gravity": self.gravity,
                "yaw_bearing_mass": self.yaw_bearing_mass,
                "nacelle_mass": self.nacelle_mass,
                "nacelle_yaw_inertia": self.nacelle_yaw_inertia,
                "hub_mass": self.hub_mass,
                "hub_cm": self.hub_cm,
                "blade_mass": self.blade_mass,
                "blade_first_moment": self.blade_first_moment,
                "blade_second_moment": self.blade_second_moment,
            }
            out += [f"{k} {float(v)!r}" for k, v in masses.items()]
            out.append("nacelle_cm " + " ".join(repr(float(v)) for v in self.nacelle_cm))
            out.append(f"tower_elements {int(self.tower_elements)}")
            out.append(f"tower_inertial_loads {int(bool(self.tower_inertial_loads))}")
            names = ("tower_fa_mode1", "tower_fa_mode2", "tower_ss_mode1", "tower_ss_mode2")
            for name, row in zip(names, np.asarray(self.tower_modes, dtype=float)):
                out.append(name + " " + " ".join(repr(float(v)) for v in row))
            d, t = [float(v) for v in self.tower_damping], [float(v) for v in self.tower_tuner]
            out += [f"tower_fa_damping {d[0]!r} {d[1]!r}", f"tower_ss_damping {d[2]!r} {d[3]!r}"]
            out += [f"tower_fa_tuner {t[0]!r} {t[1]!r}", f"tower_ss_tuner {t[2]!r} {t[3]!r}"]
            for name, on in zip(("tower_fa_dof1", "tower_fa_dof2", "tower_ss_dof1", "tower_ss_dof2"), self.tower_dof):
                out.append(f"{name} {int(bool(on))}")
            out.append(f"tower_stations {len(self.tower_stations)}")
            out.append("# fraction mass_density fa_stiffness ss_stiffness")
            out += [" ".join(repr(float(v)) for v in row) for row in self.tower_stations]
        if len(self.blade_stations):
            out.append(f"blade_elements {int(self.blade_elements)}")
            for name, row in zip(("blade_flap_mode1", "blade_flap_mode2", "blade_edge_mode"), self.blade_modes):
                out.append(name + " " + " ".join(repr(float(v)) for v in row))
            out.append("blade_damping " + " ".join(repr(float(v)) for v in self.blade_damping))
            out.append("blade_flap_tuner " + " ".join(repr(float(v)) for v in self.blade_flap_tuner))
            for name, on in zip(("blade_flap_dof1", "blade_flap_dof2", "blade_edge_dof"), self.blade_dof):
                out.append(f"{name} {int(bool(on))}")
            out.append(f"blade_stations {len(self.blade_stations)}")
            out.append("# fraction twist_deg mass_density flap_stiffness edge_stiffness")
            out += [" ".join(repr(float(v)) for v in row) for row in self.blade_stations]
        if len(self.tower):
            out.append(f"tower_nodes {len(self.tower)}")
            out += [" ".join(repr(float(v)) for v in row) for row in self.tower]
        out.append(f"blade_nodes {len(self.blade)}")
        out.append("# span curve_ac sweep_ac curve_ang_deg twist_deg chord airfoil")
        for row in self.blade:
            out.append(" ".join(repr(float(v)) for v in row[:6]) + f" {int(row[6])}")
        out.append(f"airfoils {len(self.airfoils)}")
        for af in self.airfoils:
            out.append(f"airfoil {len(af.alpha_deg)}")
            if af.unsteady is not None:
                out.append("unsteady " + " ".join(repr(float(af.unsteady[k])) for k in UNSTEADY_KEYS))
            for a, cl, cd, cm in zip(af.alpha_deg, af.cl, af.cd, af.cm):
                out.append(" ".join(repr(float(v)) for v in (a, cl, cd, cm)))
        out.append("end")
        return "\n".join(out) + "\n"
