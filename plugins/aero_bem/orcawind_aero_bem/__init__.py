"""The `bem` turbine backend: one libfast instance per rotor, driven by the body it stands on."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from orcawind import checkpoint
from orcawind.bodies import BodyState, cross, rot_z, skew
from orcawind.errors import OrcawindError
from orcawind.io.data import resolve
from orcawind.io.openfast import read_turbine_model
from orcawind.io.turbine_model import BEM_FLAGS, TurbineModel
from orcawind.libfast import Turbine
from orcawind.plugins import BackendContext, BackendSpec, hookimpl
from orcawind.schema import Option

SWITCHES = (*BEM_FLAGS, "dbemt_mode", "ua_mode")  # BEM options a turbine table may set
OPTIONS = {
    "model": Option(
        "string",
        "rosco:IEA-15-240-RWT-UMaineSemi",
        "OpenFAST deck: `rosco:NAME` (shipped in the rosco wheel) or a .fst path relative to the case",
    ),
    "position": Option("vector", None, "tower base in the body frame; default (0, 0, TowerBsHt)", "m", length=3),
    "heading": Option("number", 0.0, "rotation of the turbine about the body's z axis", "deg"),
    "wind_probe": Option(
        "vector",
        None,
        "the fixed point (global) where the channels Wind1VelX/Y/Z sample the wind, as OpenFAST's InflowWind "
        "WindVxiList/WindVyiList/WindVziList; default: the moving hub. The controller sees the hub's wind either way",
        "m",
        length=3,
    ),
    "rotor_speed": Option("number", None, "prescribed rotor speed; default: the deck's RotSpeed", "rpm"),
    "pitch": Option("number", None, "prescribed collective blade pitch; default: the deck's BlPitch(1)", "deg"),
    "azimuth": Option("number", 0.0, "initial azimuth of blade 1 (0 = up)", "deg"),
    "tip_loss": Option("bool", None, "Prandtl tip loss (AeroDyn TipLoss)"),
    "hub_loss": Option("bool", None, "Prandtl hub loss (AeroDyn HubLoss)"),
    "tan_ind": Option("bool", None, "tangential induction (AeroDyn TanInd)"),
    "ai_drag": Option("bool", None, "drag in the axial induction (AeroDyn AIDrag)"),
    "ti_drag": Option("bool", None, "drag in the tangential induction (AeroDyn TIDrag)"),
    "skew_model": Option("bool", None, "Pitt/Peters skewed-wake correction (AeroDyn Skew_Mod = 1)"),
    "curvature": Option("bool", True, "blade prebend and sweep (AeroDyn BlCrvAC, BlSwpAC, BlCrvAng)"),
    "tower_potential": Option(
        "bool", None, "potential flow around the tower in the blades' inflow (AeroDyn TwrPotent 1)"
    ),
    "tower_shadow": Option(
        "bool", None, "Powles's velocity deficit downstream of the tower in the blades' inflow (AeroDyn TwrShadow 1)"
    ),
    "tower_drag": Option("bool", None, "drag on the tower, in the loads returned to the host (AeroDyn TwrAero)"),
    "dbemt_mode": Option(
        "integer",
        None,
        "dynamic BEM: 0 off, 1 constant tau1, 2 tau1 from the flow (AeroDyn DBEMT_Mod; default: the deck's)",
        choices=(0, 1, 2),
    ),
    "ua_mode": Option(
        "integer",
        None,
        "dynamic stall: 0 off, 3 Beddoes-Leishman, 6 Oye (AeroDyn UA_Mod, 2 read as 3; default: the deck's), on "
        "the airfoils with unsteady data between UAStartRad and UAEndRad",
        choices=(0, 3, 6),
    ),
    "drivetrain_dof": Option("bool", None, "torsionally flexible shaft (ElastoDyn DrTrDOF)"),
    "tower_flexible": Option(
        "bool",
        True,
        "flexible tower: the deck's tower bending modes TwFADOF1/2, TwSSDOF1/2 (ElastoDyn), the rotor on the "
        "deflected top; false: rigid tower",
    ),
    "blade_flexible": Option(
        "bool",
        True,
        "flexible blades: the deck's blade modes FlapDOF1/2, EdgeDOF (ElastoDyn), the blade elements on the "
        "deflected blades; false: rigid blades",
    ),
    "tower_inertial_loads": Option(
        "bool",
        True,
        "with tower_flexible: the inertial reaction of the tower's elastic motion on the body (the weight's shift "
        "always is), coupled implicitly: its sensitivity to the body's acceleration in the host's mass matrix, the "
        "modes corrected to the solved motion (lf_correct); false: the tower vibrates on the body as on a fixed base",
    ),
    "spin_reaction": Option(
        "bool",
        True,
        "add the spinning rotor's reaction on the nacelle (spin acceleration, gyroscopic moment) to the loads "
        "returned; false: aerodynamic loads only, as in the paper",
    ),
    "pitch_actuator": Option(
        "string",
        "none",
        "between the controller's demand and the blades (ROSCO's PA_Mode already models one)",
        choices=("none", "first-order", "second-order"),
    ),
    "pitch_time_constant": Option("number", 0.1, "first-order pitch actuator", "s", positive=True),
    "pitch_frequency": Option("number", 10.0, "second-order pitch actuator natural frequency", "rad/s", positive=True),
    "pitch_damping": Option("number", 0.7, "second-order pitch actuator damping ratio", positive=True),
    "pitch_rate_limit": Option("number", 0.0, "pitch actuator rate limit; 0 = none", "deg/s", minimum=0.0),
}
ACTUATORS = {"none": 0, "first-order": 1, "second-order": 2}


def turbine_model(options: Mapping, case_dir: Path, dt: float, ctx: BackendContext | None = None) -> TurbineModel:
    """The libfast model of a turbine table: the deck with the case's switches applied."""
    deck = resolve(options["model"], case_dir)
    if not deck.is_file():
        message = f"no such OpenFAST deck {str(deck)!r}"
        raise ctx.error("model", message) if ctx else OrcawindError(message)
    model = read_turbine_model(deck)
    for name in SWITCHES:
        if options.get(name) is not None:
            setattr(model.bem, name, options[name])
    if model.bem.ua_mode not in (0, 3, 6):
        message = f"the deck's UA_Mod {model.bem.ua_mode} is not available: set ua_mode to 0 (off), 3 or 6"
        raise ctx.error("ua_mode", message) if ctx else OrcawindError(message)
    if options.get("drivetrain_dof") is not None:
        model.drivetrain_dof = options["drivetrain_dof"]
    model.spin_reaction = options.get("spin_reaction", True)
    if options.get("tower_flexible", True):
        model.tower_dof = model.deck_tower_dof
    if options.get("blade_flexible", True):
        model.blade_dof = model.deck_blade_dof
    model.tower_inertial_loads = bool(options.get("tower_inertial_loads", True))
    if ctx is not None:
        model.gravity = ctx.case.gravity
    model.time_step = dt
    return model


def tower_base(options: Mapping, model: TurbineModel) -> np.ndarray:
    position = options.get("position")
    return np.array(position if position is not None else [0.0, 0.0, model.tower_base_height])


class BemTurbine:
    def __init__(self, ctx: BackendContext):
        case, opts = ctx.case, ctx.options
        self.body = next(t.body for t in case.turbines if t.name == ctx.name)
        self.controller = None
        model = turbine_model(opts, ctx.case_dir, case.dt_turbine, ctx)
        self.position = tower_base(opts, model)
        self.heading = rot_z(np.radians(opts["heading"]))
        self.lib = Turbine(model.to_text())
        wind = case.wind
        ref = wind.reference_height if wind.reference_height is not None else _first_hub_height(case)
        if wind.field is not None:
            self.lib.bind_wind_field(wind.field, wind.direction)
        elif wind.kind == "uniform":
            self.lib.set_wind_uniform(wind.times, wind.speeds, ref, wind.shear_exponent, wind.direction, wind.upflow)
        else:
            self.lib.set_wind_steady(wind.speed, ref, wind.shear_exponent, wind.direction, wind.upflow)
        self.lib.set_wind_probe(opts["wind_probe"])
        rpm = opts["rotor_speed"] if opts["rotor_speed"] is not None else model.rotor_speed_rpm
        pitch = opts["pitch"] if opts["pitch"] is not None else model.blade_pitch_deg
        self.lib.set_rotor_speed(rpm * np.pi / 30.0)
        self.lib.set_blade_pitch([np.radians(pitch)] * model.num_blades)
        self.lib.set_azimuth(np.radians(opts["azimuth"]))
        kind = ACTUATORS[opts["pitch_actuator"]]
        parameter = {0: 0.0, 1: opts["pitch_time_constant"], 2: opts["pitch_frequency"]}[kind]
        self.lib.set_pitch_actuator(kind, parameter, opts["pitch_damping"], np.radians(opts["pitch_rate_limit"]))
        turbine = next(t for t in case.turbines if t.name == ctx.name)
        if turbine.controller is not None:
            prefix = f"{ctx.prefix}.controller"
            cctx = BackendContext(ctx.name, turbine.controller.options, case, ctx.case_dir, ctx.file, prefix)
            self.controller = turbine.controller.spec.factory(cctx)
            self.controller.attach(self.lib, model)
        self._base = np.zeros(3)
        self._ref = np.zeros(3)
        self._target = np.zeros(6)  # the reference point's acceleration the last step went towards
        self.averaged = case.turbine_loads == "averaged"
        # On a free body the host balances the tower's reaction implicitly; a prescribed one just takes it.
        sensitivity = self.lib.load_sensitivity(case.dt_global)
        free = case.body(self.body).motion is None
        self._coupling = self._to_reference(sensitivity) if free and sensitivity.any() else None

    def _to_reference(self, matrix: np.ndarray) -> np.ndarray:
        """A 6x6 between the tower base's loads and acceleration (tower-base frame) moved to the body's
        reference point and the global axes, at rest."""
        arm = skew(self.position)
        g = np.block([[self.heading, np.zeros((3, 3))], [arm @ self.heading, self.heading]])
        return g @ matrix @ g.T

    def _send(self, state: BodyState) -> None:
        p, v, a = state.point(self.position)
        k = self.lib.kinematics
        k[0:3] = p
        k[3:12] = (state.orientation @ self.heading).ravel()
        k[12:15] = v
        k[15:18] = state.angular_velocity
        k[18:21] = a
        k[21:24] = state.angular_acceleration
        self._base, self._ref = p, state.position
        self._target = np.concatenate([state.acceleration, state.angular_acceleration])

    def initialize(self, t0: float, bodies: Mapping[str, BodyState]) -> None:
        self._send(bodies[self.body])
        self.lib.start(t0)

    def advance(self, t: float, bodies: Mapping[str, BodyState]) -> None:
        self._send(bodies[self.body])
        self.lib.step(t)

    def checkpoint(self) -> bytes:
        return checkpoint.pack(
            {"libfast": np.frombuffer(self.lib.save_state(), np.uint8), "base": self._base, "ref": self._ref}
        )

    def restore(self, data: bytes) -> None:
        saved = checkpoint.unpack(data)
        self.lib.restore_state(saved["libfast"].tobytes())
        self._base, self._ref = saved["base"], saved["ref"]

    def added_mass(self) -> dict[str, np.ndarray]:
        """The part of the elastic tower's reaction that follows the body's acceleration over a step."""
        return {self.body: -self._coupling} if self._coupling is not None else {}

    def _about_reference(self, load: np.ndarray) -> np.ndarray:
        f, m = load[:3], load[3:]
        return np.concatenate([f, m + cross(self._base - self._ref, f)])

    def loads(self) -> dict[str, np.ndarray]:
        held = self.lib.mean_loads if self.averaged else self.lib.loads
        if self._coupling is not None:
            held = held - self.lib.reaction  # in reactions() instead
        return {self.body: self._about_reference(held)}

    def reactions(self) -> dict[str, np.ndarray]:
        """The elastic tower's inertial reaction at the step's end, less its part that follows the body's
        acceleration (in the host's mass matrix, `added_mass`)."""
        if self._coupling is None:
            return {}
        return {self.body: self._about_reference(self.lib.reaction) - self._coupling @ self._target}

    def correct(self, bodies: Mapping[str, BodyState]) -> None:
        """The host's solved end state, which the step's target only predicted (lf_correct)."""
        if self._coupling is not None:
            self._send(bodies[self.body])
            self.lib.correct()

    def outputs(self) -> dict[str, float]:
        return dict(zip(self.lib.channels, self.lib.outputs.tolist()))

    def units(self) -> dict[str, str]:
        return dict(zip(self.lib.channels, self.lib.units))

    def finalize(self) -> None:
        try:
            self.lib.end()
        finally:
            if self.controller is not None:
                self.controller.finalize()


def _first_hub_height(case) -> float:
    """Hub height above z = 0 of the case's first turbine at rest: the default wind reference height."""
    first = case.turbines[0]
    opts = first.backend.options
    model = read_turbine_model(resolve(opts["model"], case.directory))
    body = case.body(first.body)
    return float(body.position[2] + tower_base(opts, model)[2] + model.hub_height)


@hookimpl
def orcawind_backends() -> list[BackendSpec]:
    return [
        BackendSpec(
            "bem",
            "turbine",
            BemTurbine,
            OPTIONS,
            "Rigid rotor, blade-element momentum (libfast); prescribed rotor speed and pitch",
        )
    ]
