"""Case files: TOML -> a checked Case, with clear errors naming the file, the key and the value."""

from __future__ import annotations

import copy
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import plugins
from .bodies import MassProperties, PrescribedMotion
from .environment import waves
from .environment.waves import WaveComponents
from .errors import CaseError
from .io.data import resolve
from .schema import Option, check_table

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

SIMULATION = {
    "tmax": Option("number", 60.0, "simulated time", "s", positive=True),
    "dt_global": Option("number", 0.2, "host step: bodies, hydrodynamics and mooring", "s", positive=True),
    "dt_turbine": Option("number", 0.02, "largest turbine sub-step inside libfast", "s", positive=True),
    "integrator": Option(
        "string",
        "generalized-alpha",
        "free bodies: implicit generalized-alpha, or explicit rk4",
        choices=("generalized-alpha", "rk4"),
    ),
    "spectral_radius": Option(
        "number", 0.8, "generalized-alpha high-frequency spectral radius (1: no dissipation)", minimum=0.0
    ),
    "newton_tolerance": Option(
        "number",
        1e-3,
        "generalized-alpha: Newton stops when its correction is below this fraction of the acceleration (2-norm)",
        positive=True,
    ),
    "turbine_loads": Option(
        "string",
        "averaged",
        "the turbine loads held over a host step: their mean over the turbine's sub-steps (momentum-consistent), "
        "or those of the terminal sub-step (the paper)",
        choices=("averaged", "terminal"),
    ),
    "kinematics": Option(
        "string",
        "extrapolated",
        "the motion a turbine sub-steps towards over t_n -> t_n+1: its body's state at t_n extrapolated to "
        "t_n+1 (no one-step lag), or held at t_n (the paper)",
        choices=("extrapolated", "held"),
    ),
}
ENVIRONMENT = {
    "gravity": Option("number", 9.81, "gravitational acceleration (the IEA deck's value)", "m/s^2", minimum=0.0),
    "water_density": Option("number", 1025.0, "sea water density", "kg/m^3", positive=True),
}
WAVES = {
    "kind": Option(
        "string",
        "still",
        "still, regular (Airy), jonswap, or record (an elevation time series)",
        choices=("still", "regular", "jonswap", "record"),
    ),
    "height": Option("number", 0.0, "regular: wave height (crest to trough)", "m", minimum=0.0),
    "period": Option("number", 10.0, "regular: wave period", "s", positive=True),
    "hs": Option("number", 0.0, "jonswap: significant wave height", "m", minimum=0.0),
    "tp": Option("number", 10.0, "jonswap: peak period", "s", positive=True),
    "gamma": Option("number", 1.0, "jonswap: peak enhancement factor", minimum=1.0),
    "seed": Option("integer", 1, "jonswap: random phases"),
    "omega_min": Option("number", 0.1, "jonswap: lowest component", "rad/s", positive=True),
    "omega_max": Option("number", 3.0, "jonswap: highest component", "rad/s", positive=True),
    "repeat": Option(
        "number", 3600.0, "jonswap: the sea repeats after this long (sets the frequency step)", "s", positive=True
    ),
    "file": Option(
        "string",
        "",
        "record: time (s) and elevation (m) at the platform origin, two columns, or "
        "the Wave1Elev channel of an OpenFAST .out / .csv(.gz) output",
    ),
    "direction": Option("number", 0.0, "propagation direction about z, 0 = towards +x", "deg"),
}
WIND = {
    "kind": Option(
        "string",
        "steady",
        "`steady` (InflowWind WindType 1), `uniform`: speed varying in time (WindType 2), `turbsim`: a "
        "TurbSim full-field .bts box (WindType 3), or `kaimal`: an IEC Kaimal box generated for the case",
        choices=("steady", "uniform", "turbsim", "kaimal"),
    ),
    "file": Option("string", "", "kind turbsim: the .bts file, relative to the case"),
    "turbulence_intensity": Option("number", 0.0, "kind kaimal: of u at the reference height", "%", minimum=0.0),
    "seed": Option("integer", 1, "kind kaimal: random seed"),
    "grid": Option("vector", [15.0, 15.0], "kind kaimal: grid points across (y) and up (z)", length=2, minimum=2.0),
    "size": Option(
        "vector",
        [260.0, 260.0],
        "kind kaimal: width and height of the grid, about the hub",
        "m",
        length=2,
        positive=True,
    ),  # fmt: skip
    "dt": Option("number", 0.05, "kind kaimal: time step of the box", "s", positive=True),
    "cache": Option(
        "bool",
        True,
        "kind kaimal: keep the generated box (as .bts) in the user's cache ($ORCAWIND_CACHE, else "
        "~/.cache/orcawind) and reuse it for the same parameters",
    ),
    "duration": Option(
        "number", None, "kind kaimal: length of the periodic box; default tmax + 60 s", "s", positive=True
    ),  # fmt: skip
    "speed": Option("number", None, "horizontal speed at the reference height (kind steady)", "m/s", minimum=0.0),
    "times": Option("vector", [], "kind uniform: sample times, increasing", "s"),
    "speeds": Option(
        "vector", [], "kind uniform: speed at each time, linear in between, held outside", "m/s", minimum=0.0
    ),
    "reference_height": Option(
        "number", None, "height of `speed`; default: the first turbine's hub height", "m", positive=True
    ),
    "shear_exponent": Option("number", 0.0, "power-law exponent; 0 gives uniform wind", minimum=0.0),
    "direction": Option(
        "number", 0.0, "propagation direction about z, 0 = towards +x (InflowWind PropagationDir)", "deg"
    ),
    "upflow": Option("number", 0.0, "upflow angle, positive upwards (InflowWind VFlowAng)", "deg"),
}
MOTION = {
    "offset": Option(
        "vector", [0.0] * 6, "surge, sway, heave (m), roll, pitch, yaw (deg) about the body's position", length=6
    ),
    "amplitude": Option("vector", [0.0] * 6, "harmonic amplitude per DOF (m, deg)", length=6),
    "period": Option("vector", [0.0] * 6, "harmonic period per DOF; 0 = no harmonic", "s", minimum=0.0, length=6),
    "phase": Option("vector", [0.0] * 6, "harmonic phase per DOF", "deg", length=6),
}
BODY = {
    "name": Option("string", doc="name used by turbines, lines and output channels"),
    "position": Option("vector", [0.0, 0.0, 0.0], "reference point at rest, global frame", "m", length=3),
    "dynamics": Option(
        "string",
        "prescribed",
        "prescribed ([bodies.motion]) or free (solved by the host)",
        choices=("prescribed", "free"),
    ),
    "structure": Option(
        "string",
        "",
        "free: an OpenFAST deck whose ElastoDyn platform and turbine masses make "
        "the body (`rosco:NAME` or a .fst path)",
    ),
    "platform": Option(
        "string",
        "",
        "free, instead of `structure`: a deck whose ElastoDyn platform alone the body is; each turbine on "
        "the body adds its own tower and rotor-nacelle masses, from its deck, where it stands",
    ),
    "ballast": Option(
        "vector", [0.0, 0.0, 0.0, 0.0], "with `platform`: a point mass and where it is, body frame", "kg, m", length=4
    ),
    "mass": Option("number", 0.0, "free, without `structure`: mass", "kg", minimum=0.0),
    "cm": Option("vector", [0.0, 0.0, 0.0], "free, without `structure`: centre of mass, body frame", "m", length=3),
    "inertia": Option(
        "vector",
        [0.0, 0.0, 0.0],
        "free, without `structure`: principal inertias about the cm",
        "kg m^2",
        length=3,
        minimum=0.0,
    ),
    "initial": Option("vector", [0.0] * 6, "free: initial surge, sway, heave (m), roll, pitch, yaw (deg)", length=6),
    "initial_velocity": Option(
        "vector", [0.0] * 6, "free: initial velocity (m/s) and roll, pitch, yaw rates (deg/s)", length=6
    ),
}
TURBINE = {
    "name": Option("string", doc="name used in output channels"),
    "body": Option("string", doc="the body the tower stands on"),
    "backend": Option("string", "bem", "turbine backend (`orcawind plugins` lists them)"),
}
MOORING = {
    "name": Option("string", "mooring", "prefix of its channels when a case has several moorings"),
    "backend": Option("string", "lumped", "mooring backend (`orcawind plugins` lists them)"),
}
OUTPUT = {
    "file": Option("string", "", "MCAP recording; default `<case name>.mcap` in the working directory"),
    "channels": Option("strings", [], "channels to record and summarise; empty = all"),
    "plots": Option(
        "strings",
        [],
        "channels `orcawind run` plots when it ends: time series and spectra, next to the recording "
        '(needs matplotlib: pip install "orcawind[plot]")',
    ),
    "checkpoint": Option(
        "string", "", "checkpoint file `orcawind run` writes where the run stops (docs/checkpoint.md); empty = none"
    ),
    "checkpoint_every": Option(
        "number", 0.0, "with a checkpoint file: also write it every so many seconds of simulated time", "s", minimum=0.0
    ),
}
SECTIONS = ("simulation", "environment", "bodies", "turbines", "mooring", "output")


@dataclass
class Choice:
    """A backend chosen for one object, with its checked options."""

    spec: plugins.BackendSpec
    options: dict[str, Any]


@dataclass
class Wind:
    kind: str
    times: list[float]
    speeds: list[float]
    speed: float
    reference_height: float | None
    shear_exponent: float
    direction: float  # rad
    upflow: float  # rad
    field: Any = None  # turbsim, kaimal: the FullField


@dataclass
class Body:
    name: str
    position: np.ndarray
    motion: PrescribedMotion | None  # None: free
    hydro: Choice | None = None
    mass: MassProperties | None = None  # free bodies
    initial: np.ndarray | None = None  # free bodies: initial DOFs (m, rad) and their rates


@dataclass
class Turbine:
    name: str
    body: str
    backend: Choice
    controller: Choice | None = None  # none: rotor speed and pitch prescribed


@dataclass
class Mooring:
    name: str
    backend: Choice


@dataclass
class Case:
    path: Path
    data: dict  # the resolved TOML data (defaults filled in), stored with every recording
    tmax: float
    dt_global: float
    dt_turbine: float
    wind: Wind
    bodies: list[Body]
    turbines: list[Turbine]
    output_file: str
    channels: list[str] = field(default_factory=list)
    file: str = ""  # the path as the user gave it, for messages
    integrator: str = "generalized-alpha"
    spectral_radius: float = 0.8
    newton_tolerance: float = 1e-3
    turbine_loads: str = "averaged"
    kinematics: str = "extrapolated"
    gravity: float = 9.81
    water_density: float = 1025.0
    waves: WaveComponents = field(default_factory=waves.still)
    moorings: list[Mooring] = field(default_factory=list)
    plots: list[str] = field(default_factory=list)  # channels plotted when a run ends

    @property
    def directory(self) -> Path:
        return self.path.parent

    def body(self, name: str) -> Body:
        return next(b for b in self.bodies if b.name == name)


def _parse_value(text: str) -> Any:
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_override(data: dict, assignment: str, file: str) -> None:
    """`section.key=value`; list items by index or by name (`turbines.T1.rotor_speed=7`)."""
    key, sep, text = assignment.partition("=")
    if not sep or not key:
        raise CaseError(file, f"--set {assignment}", "expected section.key=value")
    parts = key.strip().split(".")
    node: Any = data
    for i, part in enumerate(parts[:-1]):
        where = ".".join(parts[: i + 1])
        if isinstance(node, list):
            match = [x for x in node if isinstance(x, dict) and x.get("name") == part]
            if part.isdigit() and int(part) < len(node):
                node = node[int(part)]
            elif match:
                node = match[0]
            else:
                raise CaseError(file, f"--set {key}", f"no item {part!r} in {'.'.join(parts[:i])}")
        elif isinstance(node, dict):
            node = node.setdefault(part, {})
            if not isinstance(node, (dict, list)):
                raise CaseError(file, f"--set {key}", f"{where} is a value, not a table")
    if not isinstance(node, dict):
        raise CaseError(file, f"--set {key}", "expected a table key")
    value = _parse_value(text.strip())
    if isinstance(value, (dict, list)) and not isinstance(node.get(parts[-1]), list):
        raise CaseError(file, f"--set {key}", f"only scalar keys can be set, got {text!r}")
    node[parts[-1]] = value


def _choice(role: str, table: dict, file: str, prefix: str, base: dict) -> Choice:
    spec = plugins.backend(role, base["backend"], file, f"{prefix}.backend")
    options = check_table(table, spec.options, file, prefix, ignore=tuple(base))
    return Choice(spec, options)


def _sub_choice(role: str, raw: dict, key: str, file: str, prefix: str) -> Choice | None:
    """The backend table `key` inside `raw` (e.g. a body's [bodies.hydro]), or None without one."""
    if key not in raw:
        return None
    table = raw[key]
    if not isinstance(table, dict) or "backend" not in table:
        raise CaseError(file, f"{prefix}.{key}", "expected a table with a `backend` key")
    return _choice(role, table, file, f"{prefix}.{key}", {"backend": table["backend"]})


def _motion(data: dict, file: str, prefix: str, origin: np.ndarray) -> PrescribedMotion:
    m = check_table(data, MOTION, file, prefix)
    deg = np.array([1.0, 1.0, 1.0, np.pi / 180, np.pi / 180, np.pi / 180])
    return PrescribedMotion(
        origin=origin,
        offset=np.array(m["offset"]) * deg,
        amplitude=np.array(m["amplitude"]) * deg,
        period=np.array(m["period"]),
        phase=np.radians(m["phase"]),
    )


def _waves(w: dict, tmax: float, file: str, path: Path) -> WaveComponents:
    direction = np.radians(w["direction"])
    if w["kind"] == "regular":
        return waves.regular(w["height"], w["period"], direction)
    if w["kind"] == "jonswap":
        if w["omega_max"] <= w["omega_min"]:
            raise CaseError(file, "environment.waves.omega_max", f"expected > omega_min, got {w['omega_max']}")
        return waves.jonswap(
            w["hs"], w["tp"], w["gamma"], w["seed"], max(w["repeat"], tmax), w["omega_min"], w["omega_max"], direction
        )
    if w["kind"] == "record":
        if not w["file"]:
            raise CaseError(file, "environment.waves.file", "missing; kind record reads an elevation file")
        record = resolve(w["file"], path.parent)
        if not record.is_file():
            raise CaseError(file, "environment.waves.file", f"no such file {str(record)!r}")
        return waves.from_record(record, direction)
    return waves.still()


def _mass(b: dict, file: str, prefix: str, base: Path) -> MassProperties:
    if b["structure"] and b["platform"]:
        raise CaseError(file, f"{prefix}.platform", "give `structure` (platform and turbine) or `platform`, not both")
    if b["platform"]:
        from .io.openfast import platform_mass

        deck = resolve(b["platform"], base)
        if not deck.is_file():
            raise CaseError(file, f"{prefix}.platform", f"no such OpenFAST deck {str(deck)!r}")
        ballast = MassProperties.point(b["ballast"][0], b["ballast"][1:])
        return platform_mass(deck) + ballast if b["ballast"][0] > 0 else platform_mass(deck)
    if b["structure"]:
        from .io.openfast import structure_mass

        deck = resolve(b["structure"], base)
        if not deck.is_file():
            raise CaseError(file, f"{prefix}.structure", f"no such OpenFAST deck {str(deck)!r}")
        return structure_mass(deck)
    if b["mass"] <= 0:
        raise CaseError(file, f"{prefix}.mass", "a free body needs `structure` or a positive `mass`")
    return MassProperties(b["mass"], np.array(b["cm"]), np.diag(b["inertia"]))


BOX_FORMAT = 2  # of the cached Kaimal boxes: raise it when what is written for the same parameters changes


def _turbine_mass(turbine: Turbine, base: Path) -> MassProperties:
    """A turbine's tower and rotor-nacelle masses in its body's frame, where it stands and as it is turned."""
    from .bodies import rot_z
    from .io.openfast import turbine_mass

    opts = turbine.backend.options
    mass, base_height = turbine_mass(resolve(opts.get("model", ""), base))
    position = opts.get("position")
    at = np.array(position if position is not None else [0.0, 0.0, base_height])
    return mass.moved(rot_z(np.radians(opts.get("heading", 0.0))), at - np.array([0.0, 0.0, base_height]))


def _wind_field(w: dict, tmax: float, file: str, path: Path):
    """The full field of a `turbsim` or `kaimal` wind, or None."""
    from .environment.kaimal import kaimal_box
    from .environment.turbsim import read_bts, write_bts
    from .io.data import cache_file

    if w["kind"] == "turbsim":
        if not w["file"]:
            raise CaseError(file, "environment.wind.file", "kind turbsim needs the .bts file")
        return read_bts(path.parent / w["file"])
    if w["kind"] != "kaimal":
        return None
    for key in ("speed", "reference_height"):
        if w[key] is None:
            raise CaseError(file, f"environment.wind.{key}", "kind kaimal needs it (a positive number)")
    grid = tuple(int(v) for v in w["grid"])
    args = (
        w["speed"], w["reference_height"], w["turbulence_intensity"] / 100.0, w["shear_exponent"], grid,
        tuple(w["size"]), w["dt"], w["duration"] or tmax + 60.0, w["seed"],
    )  # fmt: skip
    cached = cache_file("kaimal", (BOX_FORMAT, *args), ".bts") if w["cache"] else None
    if cached is not None and cached.is_file():
        return read_bts(cached)
    try:
        box = kaimal_box(*args)
    except ValueError as exc:
        raise CaseError(file, "environment.wind", str(exc)) from None
    if cached is None:
        return box
    write_bts(cached, box)  # and read back, so the first run sees the same int16 field as later ones
    return read_bts(cached)


def parse_case(data: dict, path: Path, file: str | None = None) -> Case:
    file = file or str(path)
    for key in data:
        if key not in SECTIONS:
            raise CaseError(file, key, f"unknown section (known: {', '.join(SECTIONS)})")
    sim = check_table(data.get("simulation", {}), SIMULATION, file, "simulation")
    if sim["dt_turbine"] > sim["dt_global"]:
        raise CaseError(
            file, "simulation.dt_turbine", f"expected <= dt_global ({sim['dt_global']} s), got {sim['dt_turbine']}"
        )
    env = data.get("environment", {})
    if not isinstance(env, dict):
        raise CaseError(file, "environment", f"expected a table, got {env!r}")
    environment = check_table(env, ENVIRONMENT, file, "environment", ignore=("wind", "waves"))
    sea = _waves(check_table(env.get("waves", {}), WAVES, file, "environment.waves"), sim["tmax"], file, path)
    w = check_table(env.get("wind", {"speed": 0.0}), WIND, file, "environment.wind")  # no table: still air
    if w["kind"] == "steady" and w["speed"] is None:
        raise CaseError(file, "environment.wind.speed", "missing; expected a number >= 0 (m/s)")
    if w["kind"] == "uniform":
        times, speeds = w["times"], w["speeds"]
        if not times or len(times) != len(speeds):
            raise CaseError(
                file,
                "environment.wind.times",
                f"expected as many times as speeds (at least one), got {len(times)} times and {len(speeds)} speeds",
            )
        if any(b <= a for a, b in zip(times, times[1:])):
            raise CaseError(file, "environment.wind.times", f"expected increasing times, got {times}")
        w["speed"] = speeds[0]
    field = _wind_field(w, sim["tmax"], file, path)
    if field is not None:
        w["speed"] = field.mean_speed
    wind = Wind(
        w["kind"],
        w["times"],
        w["speeds"],
        w["speed"],
        w["reference_height"],
        w["shear_exponent"],
        np.radians(w["direction"]),
        np.radians(w["upflow"]),
        field,
    )

    raw_bodies = data.get("bodies", [])
    if not isinstance(raw_bodies, list) or not raw_bodies:
        raise CaseError(file, "bodies", "expected at least one [[bodies]] table")
    bodies = []
    for i, raw in enumerate(raw_bodies):
        prefix = f"bodies[{i}]"
        if not isinstance(raw, dict):
            raise CaseError(file, prefix, f"expected a table, got {raw!r}")
        b = check_table(raw, BODY, file, prefix, ignore=("motion", "hydro"))
        origin = np.array(b["position"])
        mass, initial, motion = None, None, None
        if b["dynamics"] == "free":
            if "motion" in raw:
                raise CaseError(file, f"{prefix}.motion", "a free body has no prescribed motion")
            mass = _mass(b, file, prefix, path.parent)
            deg = np.array([1, 1, 1, np.pi / 180, np.pi / 180, np.pi / 180])
            initial = np.concatenate([np.array(b["initial"]) * deg, np.array(b["initial_velocity"]) * deg])
        else:
            motion = _motion(raw.get("motion", {}), file, f"{prefix}.motion", origin)
        hydro = _sub_choice("hydro", raw, "hydro", file, prefix)
        bodies.append(Body(b["name"], origin, motion, hydro, mass, initial))
    names = [b.name for b in bodies]
    if len(set(names)) != len(names):
        raise CaseError(file, "bodies", f"body names must be unique, got {names}")

    turbines = []
    for i, raw in enumerate(data.get("turbines", [])):
        prefix = f"turbines[{i}]"
        if not isinstance(raw, dict):
            raise CaseError(file, prefix, f"expected a table, got {raw!r}")
        base = {k: raw[k] for k in TURBINE if k in raw}
        t = check_table(base, TURBINE, file, prefix)
        base = dict(t)
        if t["body"] not in names:
            raise CaseError(file, f"{prefix}.body", f"no body named {t['body']!r} (bodies: {', '.join(names)})")
        controller = _sub_choice("controller", raw, "controller", file, prefix)
        base["controller"] = None  # handled above, not a turbine-backend option
        turbine = _choice("turbine", raw, file, prefix, base)
        turbines.append(Turbine(t["name"], t["body"], turbine, controller))
    for raw, body in zip(raw_bodies, bodies):
        if body.mass is not None and raw.get("platform"):  # the turbines standing on it
            for t in (t for t in turbines if t.body == body.name):
                body.mass = body.mass + _turbine_mass(t, path.parent)
    moorings = []
    raw_moorings = data.get("mooring", [])
    for i, raw in enumerate([raw_moorings] if isinstance(raw_moorings, dict) else raw_moorings):
        prefix = "mooring" if isinstance(raw_moorings, dict) else f"mooring[{i}]"
        if not isinstance(raw, dict):
            raise CaseError(file, prefix, f"expected a table, got {raw!r}")
        base = check_table({k: raw[k] for k in MOORING if k in raw}, MOORING, file, prefix)
        moorings.append(Mooring(base["name"], _choice("mooring", raw, file, prefix, base)))
    if len({m.name for m in moorings}) != len(moorings):
        raise CaseError(file, "mooring", "several moorings need distinct names")
    out = check_table(data.get("output", {}), OUTPUT, file, "output")

    resolved = copy.deepcopy(data)
    resolved["simulation"] = sim
    resolved["output"] = out
    return Case(
        path,
        resolved,
        sim["tmax"],
        sim["dt_global"],
        sim["dt_turbine"],
        wind,
        bodies,
        turbines,
        out["file"],
        out["channels"],
        file,
        sim["integrator"],
        sim["spectral_radius"],
        sim["newton_tolerance"],
        sim["turbine_loads"],
        sim["kinematics"],
        environment["gravity"],
        environment["water_density"],
        sea,
        moorings,
        out["plots"],
    )


def load_case(path: str | Path, overrides: list[str] | tuple[str, ...] = ()) -> Case:
    """Read, override and check a case file."""
    path = Path(path)
    file = str(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise CaseError(file, "", "no such case file") from None
    except OSError as exc:
        raise CaseError(file, "", f"cannot read: {exc.strerror}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(file, "", f"not valid TOML: {exc}") from None
    for assignment in overrides:
        apply_override(data, assignment, file)
    return parse_case(data, path.resolve(), file)
