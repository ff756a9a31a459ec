"""The lumped-mass mooring (liblumped and the `lumped` backend) against the analytic elastic catenary,
MoorPy (statics, stiffness), MoorDyn (dynamics) and OpenFAST (platform decays with the full mooring)."""

from pathlib import Path

import numpy as np
import pytest
from casebuild import cli, run_case, write_case
from conftest import reference_series
from orcawind_mooring_lumped.groups import LineGroups
from orcawind_mooring_lumped.native import COUPLED, FIXED, Environment, LineSpec, LumpedSystem, MooringError, PointSpec
from scipy.optimize import fsolve

import orcawind
from orcawind.bodies import BodyState
from orcawind.coupling import Simulation
from orcawind.errors import DeckError
from orcawind.io.data import rosco_deck
from orcawind.io.moordyn import read_moordyn

G_MOORDYN = 9.80665  # MoorDyn's and MoorPy's default gravity, used wherever they are the peer
DECK = "IEA-15-240-RWT-UMaineSemi"
FAIRLEADS = np.array([[-58.0, 0.0, -14.0], [29.0, 50.229, -14.0], [29.0, -50.229, -14.0]])


def moordyn_file() -> str:
    return str(rosco_deck(DECK).parent / f"{DECK}_MoorDyn.dat")


def standalone_copy(tmp_path) -> str:
    """The deck's MoorDyn file as MoorDyn and MoorPy read it alone: the depth OpenFAST passes written
    in, no output list, no per-step output."""
    text = open(moordyn_file()).read()
    head, rest = text.split("------------------------ OUTPUTS", 1)
    head = head.replace("0.001    dtM", "200      WtrDpth   - water depth (m)\n1        disableOutput\n0.001    dtM")
    tail = rest[rest.index("END") :]
    path = tmp_path / "standalone.dat"
    path.write_text(head + "------------------------ OUTPUTS -----------\n" + tail)
    return str(path)


# --- statics ---------------------------------------------------------------------------------------


def elastic_catenary(span: float, height: float, length: float, w: float, ea: float, seabed: bool):
    """Fairlead and anchor tension of an elastic catenary (no seabed friction), solved here from the
    textbook equations (e.g. Jonkman 2007, NREL/TP-500-41958, eqs. 2-1, 2-2 and 2-5)."""

    def equations(p):
        h, v = np.exp(p)
        if seabed and v < w * length:  # a grounded length L - V / w
            x = length - v / w + h / w * np.arcsinh(v / h) + h * length / ea
            z = h / w * (np.sqrt(1 + (v / h) ** 2) - 1) + v**2 / (2 * ea * w)
        else:
            va = v - w * length
            x = h / w * (np.arcsinh(v / h) - np.arcsinh(va / h)) + h * length / ea
            z = h / w * (np.sqrt(1 + (v / h) ** 2) - np.sqrt(1 + (va / h) ** 2)) + (v * length - w * length**2 / 2) / ea
        return [x - span, z - height]

    h, v = np.exp(fsolve(equations, np.log([w * length / 4, w * length / 2]), xtol=1e-13))
    anchor = h if seabed and v < w * length else np.hypot(h, v - w * length)
    return np.hypot(h, v), anchor


@pytest.mark.parametrize(
    "span, height, length, depth",
    [(400.0, 100.0, 420.0, 1000.0), (800.0, 186.0, 850.0, 200.0), (600.0, 150.0, 700.0, 150.0)],
    ids=["suspended", "grounded", "mostly-grounded"],
)
def test_single_line_matches_the_elastic_catenary(span, height, length, depth):
    diameter, mass, ea, rho, g = 0.1, 120.0, 1.0e9, 1025.0, 9.81
    w = (mass - rho * np.pi / 4 * diameter**2) * g
    seabed = depth < 500
    anchor_z = -depth if seabed else -100.0
    points = [PointSpec(FIXED, (0.0, 0.0, anchor_z)), PointSpec(COUPLED, (span, 0.0, anchor_z + height))]
    line = LineSpec(0, 1, 100, length, diameter, mass, ea, 0.0, 1.0, 1.0, 0.1, 0.1)
    system = LumpedSystem(Environment(g, rho, depth), points, [line])
    assert system.statics(1e-9 * w * length) <= 1e-9 * w * length
    anchor, fairlead = (np.linalg.norm(f) for f in system.line_end_forces(0))
    expected_fairlead, expected_anchor = elastic_catenary(span, height, length, w, ea, seabed)
    assert abs(fairlead / expected_fairlead - 1) < 0.005
    assert abs(anchor / expected_anchor - 1) < 0.005


@pytest.fixture(scope="module")
def moorpy_semi(tmp_path_factory):
    """MoorPy's solution of the same MoorDyn file, the fairleads on a body at the origin."""
    mp = pytest.importorskip("moorpy")  # a declared test dependency; importorskip only for a clearer message
    system = mp.System(file=standalone_copy(tmp_path_factory.mktemp("moorpy")), depth=200, g=G_MOORDYN)
    body = system.addBody(-1, np.zeros(6))
    for p in system.pointList:
        if p.type == -1:
            body.attachPoint(p.number, p.r.copy())
            p.type = 1
    system.initialize()
    system.solveEquilibrium()
    return system


def semi_backend(tmp_path):
    text = f"""
[environment]
gravity = {G_MOORDYN}
[[bodies]]
name = "platform"
[mooring]
backend = "lumped"
"""
    sim = Simulation(orcawind.load_case(write_case(tmp_path, text)))
    backend = sim.body_backends[0][1]
    bodies = {"platform": BodyState()}
    backend.initialize(0.0, bodies)
    return backend, bodies


def test_umaine_mooring_statics_against_moorpy_and_openfast(tmp_path, moorpy_semi):
    """Zero offset: the fairlead tension and its horizontal part against MoorPy within 1 % (paper
    Table 1: 1348.17 kN horizontal pretension), and against the tension OpenFAST's MoorDyn starts
    from (steady12 at t = 0, the platform at rest at zero offset, g = 9.81) within 1 %."""
    backend, _ = semi_backend(tmp_path)
    outputs = backend.outputs()
    for i, line in enumerate(moorpy_semi.lineList):
        fairlead = backend.system.line_end_forces(i)[1]
        assert abs(outputs[f"FAIRTEN{i + 1}"] / line.TB - 1) < 0.01
        assert abs(np.hypot(*fairlead[:2]) / line.HF - 1) < 0.01
        assert abs(np.hypot(*fairlead[:2]) / 1348.17e3 - 1) < 0.01
    openfast = reference_series("steady12")
    text = '[[bodies]]\nname = "platform"\n[mooring]\nbackend = "lumped"\n[simulation]\ntmax = 0.2\n'
    ours = run_case(tmp_path, text)
    for i in (1, 2, 3):
        assert abs(ours[f"FAIRTEN{i}"][0] / openfast[f"FAIRTEN{i}"][0] - 1) < 0.01


def test_umaine_mooring_stiffness_against_moorpy(tmp_path, moorpy_semi):
    """The 6 x 6 stiffness of the mooring on the platform (secants over 4 m and 4 deg, see
    Lumped.static_stiffness) against MoorPy's analytic one: diagonal and the surge-pitch and sway-roll
    couplings within 1 %."""
    backend, bodies = semi_backend(tmp_path)
    ours = backend.static_stiffness("platform", bodies)
    theirs = moorpy_semi.getCoupledStiffnessA()
    for i in range(6):
        assert abs(ours[i, i] / theirs[i, i] - 1) < 0.01, (i, ours[i, i], theirs[i, i])
    for i, j in ((0, 4), (4, 0), (1, 3), (3, 1)):
        assert abs(ours[i, j] / theirs[i, j] - 1) < 0.01, (i, j, ours[i, j], theirs[i, j])


# --- dynamics --------------------------------------------------------------------------------------


def fairlead_motion(t: float) -> tuple[np.ndarray, np.ndarray]:
    """Surge 10 m / 100 s plus heave 2 m / 20 s, faded in over 20 s (no jump in velocity)."""
    ramp = 0.5 * (1 - np.cos(np.pi * min(t, 20.0) / 20.0))
    d_ramp = 0.5 * np.pi / 20.0 * np.sin(np.pi * t / 20.0) if t < 20.0 else 0.0
    w1, w2 = 2 * np.pi / 100.0, 2 * np.pi / 20.0
    x, v = FAIRLEADS.copy(), np.zeros_like(FAIRLEADS)
    x[:, 0] += ramp * 10 * np.sin(w1 * t)
    v[:, 0] = ramp * 10 * w1 * np.cos(w1 * t) + d_ramp * 10 * np.sin(w1 * t)
    x[:, 2] += ramp * 2 * np.sin(w2 * t)
    v[:, 2] = ramp * 2 * w2 * np.cos(w2 * t) + d_ramp * 2 * np.sin(w2 * t)
    return x, v


def moordyn_tensions(path: str, tmax: float, every: float) -> np.ndarray:
    """MoorDyn's fairlead end-node forces every `every` s, fed the motion at 0.01 s steps (it holds
    the coupled velocity over a step, so small steps keep its fairlead path exact)."""
    moordyn = pytest.importorskip("moordyn")
    system = moordyn.Create(path)
    x, v = fairlead_motion(0.0)
    moordyn.Init(system, x.ravel().tolist(), v.ravel().tolist())
    out, t, dt = [], 0.0, 0.01
    for k in range(int(round(tmax / dt))):
        x, v = fairlead_motion(t)
        moordyn.Step(system, x.ravel().tolist(), v.ravel().tolist(), t, dt)
        t = (k + 1) * dt
        if (k + 1) % int(round(every / dt)) == 0:
            lines = [moordyn.GetLine(system, i) for i in (1, 2, 3)]
            out.append([np.linalg.norm(moordyn.GetLineNodeForce(line, 50)) for line in lines])
    moordyn.Close(system)
    return np.array(out)


def umaine_system() -> LumpedSystem:
    """The deck's three lines as one liblumped system, its fairleads coupled."""
    md = read_moordyn(moordyn_file())
    ids = list(md.points)
    points = [PointSpec(FIXED if p.attachment == "fixed" else COUPLED, p.position) for p in md.points.values()]
    lines = []
    for line in md.lines:
        t = md.line_types[line.type]
        lines.append(
            LineSpec(
                ids.index(line.point_a), ids.index(line.point_b), line.segments, line.length, t.diameter,
                t.mass_per_length, t.ea, t.damping, t.cd, t.ca, t.cd_axial, t.ca_axial,
            )
        )  # fmt: skip
    return LumpedSystem(Environment(G_MOORDYN, 1025.0, 200.0), points, lines)


def lumped_tensions(tmax: float, h: float, scheme: str = "implicit") -> np.ndarray:
    from orcawind_mooring_lumped.native import EXPLICIT, IMPLICIT

    system = umaine_system()
    system.set_scheme(IMPLICIT, 0.8, 1e-6) if scheme == "implicit" else system.set_scheme(EXPLICIT, 1e-3, 1e-6)
    x, v = fairlead_motion(0.0)
    system.set_coupled(x, v)
    system.statics(1e-3)
    out = []
    for n in range(1, int(round(tmax / h)) + 1):
        system.set_coupled(*fairlead_motion(n * h))
        system.step(h, commit=True)
        out.append([np.linalg.norm(system.line_end_forces(i)[1]) for i in range(3)])
    return np.array(out)


def test_a_second_trial_of_a_step_starts_from_the_first():
    """The host's Newton iterates differ by micrometres: the lines' second trial of the same step starts
    from the first one's accelerations and needs fewer iterations than a trial from the committed state
    (the same system restored), with the same fairlead forces to within the Newton tolerance's reach
    (1e-6 m: 1 N of 2 MN)."""
    from orcawind_mooring_lumped.native import IMPLICIT

    warm, cold = umaine_system(), umaine_system()
    for system in (warm, cold):
        system.set_scheme(IMPLICIT, 0.8, 1e-6)
    warm.set_coupled(*fairlead_motion(0.0))
    warm.statics(1e-3)
    h = 0.2
    for n in range(1, 151):
        warm.set_coupled(*fairlead_motion(n * h))
        warm.step(h, commit=True)
    cold.restore_state(warm.save_state())
    x, v = fairlead_motion(151 * h)
    warm.set_coupled(x + 1e-4, v)  # the host's first iterate, 0.1 mm off
    warm.step(h, commit=False)
    warm.set_coupled(x, v)
    warm.step(h, commit=False)
    cold.set_coupled(x, v)
    cold.step(h, commit=False)
    assert warm.iterations < cold.iterations
    assert np.abs(warm.coupled_forces() - cold.coupled_forces()).max() < 1.0


def compare_with_moordyn(tmp_path, tmax: float, scheme: str = "implicit") -> None:
    theirs = moordyn_tensions(standalone_copy(tmp_path), tmax, 0.2)
    ours = lumped_tensions(tmax, 0.2, scheme)
    for i in range(3):
        assert np.corrcoef(ours[:, i], theirs[:, i])[0, 1] > 0.99
        assert abs(ours[:, i].max() / theirs[:, i].max() - 1) < 0.03


def test_fairlead_tensions_follow_moordyn(tmp_path):
    """Prescribed surge and heave of the three fairleads, 150 s here (600 s in the slow test): the
    implicit lines at the host's 0.2 s step against MoorDyn at its own 1 ms step."""
    compare_with_moordyn(tmp_path, 150.0)


@pytest.mark.slow
def test_fairlead_tensions_follow_moordyn_600s(tmp_path):
    compare_with_moordyn(tmp_path, 600.0)


def test_explicit_substeps_follow_moordyn(tmp_path):
    """The explicit scheme (RK2 at MoorDyn's 1 ms) is the same model: 40 s."""
    compare_with_moordyn(tmp_path, 40.0, "explicit")


@pytest.mark.parametrize("scheme, parameter, h", [("explicit", 5e-4, 0.2), ("implicit", 1.0, 0.002)])
def test_a_released_line_conserves_energy(scheme, parameter, h):
    """No drag, no internal damping, no seabed: a line hung between two anchors, released from a
    parabola (not its catenary), swings for 100 s; kinetic plus potential energy stays within 1 % of
    the largest kinetic energy (explicit RK2 at 0.5 ms; implicit generalized-alpha without
    dissipation, rho_inf = 1, at 2 ms)."""
    from orcawind_mooring_lumped.native import EXPLICIT, IMPLICIT

    points = [PointSpec(FIXED, (-200.0, 0.0, -50.0)), PointSpec(FIXED, (200.0, 0.0, -50.0))]
    line = LineSpec(0, 1, 20, 430.0, 0.1, 100.0, 5e7, 0.0, 0.0, 0.0, 0.0, 0.0)
    system = LumpedSystem(Environment(9.81, 1025.0, 1000.0), points, [line])
    system.set_scheme(IMPLICIT if scheme == "implicit" else EXPLICIT, parameter, 1e-8)
    system.set_coupled(np.zeros((0, 3)), np.zeros((0, 3)))
    start = sum(system.energy())
    drift, kinetic = [], []
    for _ in range(int(round(100.0 / h))):
        system.step(h, commit=True)
        k, p = system.energy()
        drift.append(k + p - start)
        kinetic.append(k)
    assert max(kinetic) > 1e7  # it does swing: 14 MJ at the bottom
    assert np.abs(drift).max() < 0.01 * max(kinetic)


def crossing_periods(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    x = x - np.median(x[len(x) // 2 :])
    i = np.where((x[:-1] < 0) & (x[1:] >= 0))[0]
    return np.diff(t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i]))


@pytest.mark.parametrize(
    "dof, initial, channel",
    [("surge", "[10, 0, 0, 0, 0, 0]", "PtfmSurge"), ("heave", "[0, 0, 2, 0, 0, 0]", "PtfmHeave"),
     ("pitch", "[0, 0, 0, 0, 5, 0]", "PtfmPitch")],
)  # fmt: skip
def test_platform_decays_with_the_mooring_match_openfast(tmp_path, dof, initial, channel):
    """The free-floating IEA 15 MW on the VolturnUS-S with the deck's mooring, parked in still water,
    released from the reference's offsets: decay periods within 3 % of OpenFAST's."""
    text = f"""
[simulation]
tmax = 300.0
[[bodies]]
name = "platform"
dynamics = "free"
structure = "rosco:{DECK}"
initial = {initial}
[bodies.hydro]
backend = "cummins"
[mooring]
backend = "lumped"
[output]
channels = ["{channel}", "FAIRTEN1"]
"""
    ours = run_case(tmp_path, text)
    theirs = reference_series(f"decay_{dof}")
    period, expected = (crossing_periods(r["Time"], r[channel]).mean() for r in (ours, theirs))
    assert abs(period / expected - 1) < 0.03, (period, expected)


# --- bad input -------------------------------------------------------------------------------------


def edited(tmp_path, old: str, new: str) -> str:
    text = open(moordyn_file()).read()
    assert old in text
    path = tmp_path / "edited.dat"
    path.write_text(text.replace(old, new, 1))
    return str(path)


@pytest.mark.parametrize(
    "old, new, expected",
    [
        ("main  0.333  685.00", "main  0.333  heavy", "mass_per_length must be a number"),
        ("1     main       2", "1     chain      2", "unknown line type 'chain'"),
        ("2   Fixed  -837.600", "2   Glued  -837.600", "type must be Fixed"),
        ("1     main       2         1", "1     main       9         1", "AttachA must name a point"),
        ("850.00      50", "850.00      0", "NumSegs >= 1"),
        ("---------------------- LINES", "---------------------- LIMES", "unknown section 'limes'"),
    ],
)
def test_malformed_moordyn_files_name_file_and_line(tmp_path, old, new, expected):
    path = edited(tmp_path, old, new)
    with pytest.raises(DeckError) as error:
        read_moordyn(path)
    assert expected in str(error.value) and path in str(error.value)
    assert ":" in str(error.value).split(path)[1][:3]  # file:line


def test_a_line_too_short_for_its_anchor_is_refused(tmp_path):
    path = edited(tmp_path, "850.00      50", "600.00      50")
    text = f'[[bodies]]\nname = "platform"\n[mooring]\nfile = "{path}"\ndepth = 200.0\n'
    run = cli("run", str(write_case(tmp_path, text)), "--tmax", "1")
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert "line 1 cannot reach between its ends" in run.stderr and path in run.stderr


def test_missing_mooring_file_is_a_case_error(tmp_path):
    text = '[[bodies]]\nname = "platform"\n[mooring]\nfile = "nowhere.dat"\n'
    run = cli("run", str(write_case(tmp_path, text)), "--tmax", "1")
    assert run.returncode == 2 and "mooring.file" in run.stderr and "nowhere.dat" in run.stderr


# --- winches ---------------------------------------------------------------------------------------

CLUMP_MASS, CLUMP_VOLUME = 5000.0, 0.5  # kg, m^3


def winch_system(mode: str = "fixed", value: float = 0.0):
    """A drum and two pulleys on a body (coupled points), a clump weight hanging from the last pulley
    on a winch wire; no lines."""
    from orcawind_mooring_lumped.native import FREE

    points = [
        PointSpec(COUPLED, (0.0, 0.0, -5.0)),
        PointSpec(COUPLED, (10.0, 0.0, -5.0)),
        PointSpec(COUPLED, (20.0, 0.0, -5.0)),
        PointSpec(FREE, (20.0, 0.0, -30.0), mass=CLUMP_MASS, volume=CLUMP_VOLUME),
    ]
    system = LumpedSystem(Environment(9.81, 1025.0, 500.0), points, [])
    winch = system.add_winch([0, 1, 2, 3], mode, ea=1e8, length=45.0, value=value)
    return system, winch, np.array([p.position for p in points[:3]])


def test_clump_weight_on_a_winch_over_two_pulleys():
    """Frictionless pulleys: the wire's tension is the clump's submerged weight; lifting drum and pulleys
    together lifts the clump by as much; lifting the pulleys alone lifts it by their rise plus what
    the wire's upper parts gained (its length is fixed)."""
    weight = (CLUMP_MASS - 1025.0 * CLUMP_VOLUME) * 9.81
    system, winch, base = winch_system()
    system.set_coupled(base, np.zeros((3, 3)))
    system.statics(1e-6)
    tension, unstretched, length = system.winch_state(winch)
    assert abs(tension / weight - 1) < 1e-9
    assert abs(length - unstretched * (1 + weight / 1e8)) < 1e-9
    start = system.point_state(3)[0]
    for lift in (2.0, 5.0):
        system.set_coupled(base + [0.0, 0.0, lift], np.zeros((3, 3)))
        system.statics(1e-6)
        assert abs(system.point_state(3)[0][2] - start[2] - lift) < 1e-6
        assert abs(system.winch_state(winch)[0] / weight - 1) < 1e-9
    system.set_coupled(base + [[0, 0, 0], [0, 0, 3.0], [0, 0, 3.0]], np.zeros((3, 3)))
    system.statics(1e-6)
    gained = np.hypot(10.0, 3.0) - 10.0  # drum to first pulley; the pulleys' span is unchanged
    assert abs(system.point_state(3)[0][2] - start[2] - (3.0 + gained)) < 1e-6


def test_constant_tension_and_payout_winches():
    """A constant-tension winch holds its tension whatever the clump does (here: lighter than the
    tension, the clump rises to the pulley's level and the wire's tension is still the set one); a
    payout winch lowers the clump at its rate."""
    system, winch, base = winch_system("tension", 1.0e4)
    system.set_coupled(base, np.zeros((3, 3)))
    system.step(0.2, commit=True)
    assert system.winch_state(winch)[0] == 1.0e4
    system, winch, base = winch_system("payout", 0.5)  # m/s
    system.set_coupled(base, np.zeros((3, 3)))
    system.statics(1e-6)
    start = system.point_state(3)[0][2]
    for _ in range(100):  # 20 s: 10 m paid out, slowly enough to stay quasi-static
        system.set_coupled(base, np.zeros((3, 3)))
        system.step(0.2, commit=True)
    assert abs(start - system.point_state(3)[0][2] - 10.0) < 0.05


def test_a_damped_wire_snaps_taut_without_a_jump():
    """A wire with internal damping, both ends driven: taut and slow, its tension is EA e + c e'; as it
    snaps taut the damping's share is bounded by the stretch's, so the tension grows from zero with
    the stretch (a Kelvin-Voigt wire would jump to c e' at first contact); unloading fast, it goes
    slack (the wire cannot push)."""
    ea, damping, length = 1.0e9, 1.0e7, 80.0
    points = [PointSpec(COUPLED, (0.0, 0.0, -5.0)), PointSpec(COUPLED, (0.0, 0.0, -5.0 - length))]
    system = LumpedSystem(Environment(9.81, 1025.0, 500.0), points, [])
    winch = system.add_winch([0, 1], "fixed", ea=ea, damping=damping, length=length)

    def tension(stretch: float, rate: float) -> float:
        ends = np.array([[0.0, 0.0, -5.0], [0.0, 0.0, -5.0 - length - stretch]])
        system.set_coupled(ends, np.array([[0.0, 0.0, 0.0], [0.0, 0.0, -rate]]))
        system.step(0.01, commit=True)
        return system.winch_state(winch)[0]

    elastic = ea * 0.05 / length  # 5 cm of stretch: 625 kN
    assert tension(0.05, 1.0) == pytest.approx(elastic + damping * 1.0 / length, rel=1e-9)  # 125 kN damping
    assert tension(0.05, -1.0) == pytest.approx(elastic - damping * 1.0 / length, rel=1e-9)
    assert tension(0.05, 10.0) == pytest.approx(2 * elastic, rel=1e-9)  # bounded by the stretch's pull
    assert tension(0.05, -10.0) == 0.0
    snaps = [tension(s, 2.0) for s in (1e-2, 1e-4, 1e-6)]  # 2 m/s, closing in on first contact
    assert snaps == pytest.approx([2 * ea * s / length for s in (1e-2, 1e-4, 1e-6)], rel=1e-6)  # not 250 kN
    assert tension(-1e-6, 2.0) == 0.0


def test_winch_from_a_case_file(tmp_path):
    """The case file's [[mooring.winches]]: over the deck's mooring, a clump on a wire from a drum over
    two pulleys on the platform; WINCHTEN1 is its submerged weight, POINT9PZ its depth, and the
    platform heaving 2 m up lifts it by 2 m."""
    text = open(moordyn_file()).read()
    extra = (
        "7   Vessel   0.0  0.0  -5.0   0 0 0 0\n8   Vessel  10.0  0.0  -5.0   0 0 0 0\n"
        f"9   Vessel  20.0  0.0  -5.0   0 0 0 0\n10  Free    20.0  0.0 -30.0   {CLUMP_MASS} {CLUMP_VOLUME} 0 0\n"
    )
    anchor = "6   Fixed   418.800 -725.383 -200.000    0    0    0    0\n"
    text = text.replace(anchor, anchor + extra)
    (tmp_path / "winch.dat").write_text(text)
    case = """
[simulation]
tmax = 0.4
[[bodies]]
name = "platform"
[bodies.motion]
offset = [0, 0, {heave}, 0, 0, 0]
[mooring]
file = "winch.dat"
depth = 200.0
[[mooring.winches]]
path = [7, 8, 9, 10]
length = 45.0
"""
    weight = (CLUMP_MASS - 1025.0 * CLUMP_VOLUME) * 9.81
    down = run_case(tmp_path, case.format(heave=0.0))
    up = run_case(tmp_path, case.format(heave=2.0))
    assert abs(down["WINCHTEN1"][0] / weight - 1) < 1e-6
    assert abs(up["POINT10PZ"][0] - down["POINT10PZ"][0] - 2.0) < 1e-6


@pytest.mark.parametrize(
    "path, expected",
    [("[1, 42, 3]", "no point 42"), ("[1]", "the drum and the end at least"), ("[1, 1]", "appears twice")],
)
def test_bad_winch_paths_are_case_errors(tmp_path, path, expected):
    text = f'[[bodies]]\nname = "platform"\n[mooring]\n[[mooring.winches]]\npath = {path}\n'
    run = cli("run", str(write_case(tmp_path, text)), "--tmax", "1")
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert expected in run.stderr and "mooring.winches[0]" in run.stderr


def test_moordyn_backend_agrees_with_the_lumped_one(tmp_path):
    """The `moordyn` backend (MoorDyn itself, loosely coupled: its loads lag one host step) and `lumped`
    on the same deck: a heave decay with the platform free, 150 s: periods within 1 %, heave
    correlating > 0.99, fairlead tensions within 1 % once the release's first 20 s are past."""
    text = f"""
[simulation]
tmax = 150.0
[[bodies]]
name = "platform"
dynamics = "free"
structure = "rosco:{DECK}"
initial = [0, 0, 2, 0, 0, 0]
[bodies.hydro]
backend = "cummins"
[mooring]
backend = "{{backend}}"
[output]
channels = ["PtfmHeave", "FAIRTEN1", "FAIRTEN2"]
"""
    lumped = run_case(tmp_path, text.format(backend="lumped"))
    moordyn = run_case(tmp_path, text.format(backend="moordyn"))
    periods = [crossing_periods(r["Time"], r["PtfmHeave"]).mean() for r in (lumped, moordyn)]
    assert abs(periods[1] / periods[0] - 1) < 0.01
    late = lumped["Time"] > 20.0
    assert np.corrcoef(lumped["PtfmHeave"], moordyn["PtfmHeave"])[0, 1] > 0.99
    for channel in ("FAIRTEN1", "FAIRTEN2"):
        assert np.abs(moordyn[channel] - lumped[channel])[late].max() < 0.01 * lumped[channel].mean()


# --- seabed: slope and friction --------------------------------------------------------------------

D, MASS, RHO, G = 0.1, 120.0, 1025.0, 9.81
WET = (MASS - RHO * np.pi / 4 * D**2) * G  # N/m


def test_a_line_on_a_sloped_seabed_hangs_its_weight_on_the_anchor():
    """A line on a frictionless 10 deg slope, anchored at its top, its lower end free: in equilibrium it
    lies straight down the slope and the anchor takes the whole down-slope weight w L sin(10 deg)."""
    from orcawind_mooring_lumped.native import FREE

    theta, depth, length = np.radians(10.0), 100.0, 200.0
    down = np.array([-np.cos(theta), 0.0, -np.sin(theta)])
    top = np.array([0.0, 0.0, -depth])
    points = [PointSpec(FIXED, tuple(top)), PointSpec(FREE, tuple(top + 0.99 * length * down))]
    line = LineSpec(0, 1, 40, length, D, MASS, 1e9, 0.0, 1.0, 1.0, 0.1, 0.1)
    system = LumpedSystem(Environment(G, RHO, depth, seabed_slope=(np.tan(theta), 0.0)), points, [line])
    system.statics(1e-9 * WET * length, 2000)
    anchor = system.line_end_forces(0)[0]
    assert abs(anchor @ down / (WET * length * np.sin(theta)) - 1) < 1e-6
    end = system.point_state(1)[0]
    assert np.linalg.norm(np.cross(end - top, down)) < 1e-3 * length  # straight down the slope


def test_seabed_friction_on_a_dragged_chain():
    """A chain lying on the seabed, dragged along its axis at 0.1 m/s (ten times the slip velocity):
    the pull is the axial Coulomb friction of the whole chain, mu_axial w L, within 1.5 % (the tug's
    own half segment, held on the plane, bears less than its weight); the transverse coefficient
    plays no part."""
    from orcawind_mooring_lumped.native import FREE

    mu_across, mu_along, length, depth, speed = 0.3, 0.6, 100.0, 50.0, 0.1
    from orcawind_mooring_lumped.native import EXPLICIT

    points = [PointSpec(COUPLED, (0.0, 0.0, -depth)), PointSpec(FREE, (-length, 0.0, -depth))]
    line = LineSpec(0, 1, 50, length, D, MASS, 1e9, -1.0, 0.0, 0.0, 0.0, 0.0)  # no drag; BA: critical
    env = Environment(G, RHO, depth, friction=(mu_across, mu_along), slip_velocity=0.01)
    system = LumpedSystem(env, points, [line])
    system.set_scheme(EXPLICIT, 2e-4, 1e-6)  # a chain at rest on the bed jerked taut: sub-steps cope best
    system.set_coupled(np.array([[0.0, 0.0, -depth]]), np.zeros((1, 3)))
    h = 0.2
    for n in range(1, 151):  # 30 s, the speed faded in over the first 5 s
        t = n * h
        x = speed * t * t / 10 if t < 5 else speed * (t - 2.5)
        system.set_coupled(np.array([[x, 0.0, -depth]]), np.array([[speed * min(t / 5, 1.0), 0.0, 0.0]]))
        system.step(h, commit=True)
    pull = np.linalg.norm(system.coupled_forces()[0])
    assert abs(pull / (mu_along * WET * length) - 1) < 0.015
    assert abs(system.point_state(1)[1][0] - speed) < 1e-3  # the whole chain slides with the tug


# --- nonlinear axial stiffness ---------------------------------------------------------------------


def test_tension_strain_table():
    """A taut single-segment line stretched to 1.5 % between table points (1 %: 10 MN, 2 %: 30 MN)
    pulls with the table's 20 MN; a linear table gives the same catenary as the constant EA."""
    strain, tension = (0.0, 0.01, 0.02), (0.0, 1.0e7, 3.0e7)
    points = [PointSpec(FIXED, (0.0, 0.0, -100.0)), PointSpec(COUPLED, (101.5, 0.0, -100.0))]
    line = LineSpec(0, 1, 1, 100.0, D, 1e-6, 1.5e9, 0.0, 0.0, 0.0, 0.0, 0.0, strain, tension)
    system = LumpedSystem(Environment(G, RHO, 1000.0), points, [line])
    system.statics(1e-6)
    assert abs(system.line_tensions(0)[0] / 2.0e7 - 1) < 1e-9
    catenary = [PointSpec(FIXED, (0.0, 0.0, -200.0)), PointSpec(COUPLED, (800.0, 0.0, -14.0))]
    results = []
    for table in (((), ()), ((0.0, 0.1), (0.0, 1e8))):  # EA 1e9 either way
        line = LineSpec(0, 1, 50, 850.0, D, MASS, 1e9, 0.0, 1.0, 1.0, 0.1, 0.1, *table)
        system = LumpedSystem(Environment(G, RHO, 200.0), catenary, [line])
        system.statics(1e-9 * WET * 850.0)
        results.append(np.linalg.norm(system.line_end_forces(0)[1]))
    assert abs(results[1] / results[0] - 1) < 1e-9


def strain_catenary(span: float, height: float, length: float, w: float, table: np.ndarray) -> float:
    """Fairlead tension of an elastic catenary whose strain follows a tension-strain table (linear past its
    last point), grounded from the anchor on a rigid seabed (no friction) or lifted off it: the shape
    integrated along the unstretched length from the anchor's horizontal tension H and vertical pull V."""
    strain, tension = table
    tail = (strain[-1] - strain[-2]) / (tension[-1] - tension[-2])

    def strain_of(t):
        return np.where(t <= tension[-1], np.interp(t, tension, strain), strain[-1] + (t - tension[-1]) * tail)

    def ends(p):
        h, v = 1e6 * p  # MN: fsolve's steps in round numbers
        grounded = min(max(0.0, -v / w), length)
        s = np.linspace(grounded, length, 200001)
        vertical = w * (s - grounded) + max(v, 0.0)
        t = np.hypot(h, vertical)
        x = grounded * (1 + strain_of(h)) + np.trapezoid((1 + strain_of(t)) * h / t, s)
        z = np.trapezoid((1 + strain_of(t)) * vertical / t, s)
        return np.array([x - span, z - height]), t[-1]

    p = fsolve(lambda p: ends(p)[0], [1.0, 0.0], xtol=1e-13)
    assert np.abs(ends(p)[0]).max() < 1e-6
    return ends(p)[1]


@pytest.mark.parametrize("offset, segments", [(0.0, 100), (10.0, 50)], ids=["at-rest", "offset-10m"])
def test_statics_with_a_softening_tension_strain_table(offset, segments):
    """Line 1 of the simplified CTMS alone (651 m of chain, its softening table: EA to 2.94 MN, 1/650 of it
    to 3 % strain, EA again beyond) from its anchor to the fairlead of the platform at rest (heave +0.43 m),
    and 10 m downwind of it, where the line runs over both kinks of the table (2.95 MN at the anchor,
    3.13 MN at the fairlead). Statics converges from the start shape to 1e-9 of the line's wet weight (it
    cycled between the table's branches, the residual at 6e8 N) and the fairlead pulls with the tension
    of the continuous catenary with the table's strain law to 3e-4 (50 segments at rest: 1 %, the
    touchdown's discretisation)."""
    table = np.loadtxt(Path(__file__).resolve().parents[1] / "examples" / "ctms" / "line1_tension_strain.dat").T
    diameter, mass, length = 0.333, 685.0, 651.0
    w = (mass - RHO * np.pi / 4 * diameter**2) * G
    anchor, fairlead = np.array([-698.8, 0.0, -45.0]), np.array([-58.0 + offset, 0.0, -14.0 + 0.43])
    points = [PointSpec(FIXED, tuple(anchor)), PointSpec(FIXED, tuple(fairlead))]
    line = LineSpec(0, 1, segments, length, diameter, mass, 3.27e9, -1.0, 2.0, 0.82, 0.4, 0.27, *table)
    system = LumpedSystem(Environment(G, RHO, 45.0), points, [line])
    assert system.statics(1e-9 * w * length, 1000) <= 1e-9 * w * length
    expected = strain_catenary(fairlead[0] - anchor[0], fairlead[2] - anchor[2], length, w, table)
    assert abs(np.linalg.norm(system.line_end_forces(0)[1]) / expected - 1) < 3e-4


def test_moordyn_line_type_with_a_tension_strain_file(tmp_path):
    """EA given as a file name in the line types: the reader takes the table (skipping its header) and
    MoorDyn's convention for EA (the last point's secant); a bad row names its file and line."""
    (tmp_path / "poly.txt").write_text("strain  tension\n(-)  (N)\n0.0 0\n0.01 1.0e7\n0.05 9.0e7\n")
    Path(edited(tmp_path, "main  0.333  685.00  3.27E+09", "main  0.333  685.00  poly.txt")).rename(
        tmp_path / "poly.dat"
    )
    line_type = read_moordyn(tmp_path / "poly.dat").line_types["main"]
    assert line_type.table == ((0.0, 0.01, 0.05), (0.0, 1.0e7, 9.0e7))
    assert abs(line_type.ea - 9.0e7 / 0.05) < 1e-3
    (tmp_path / "poly.txt").write_text("0.0 0\n0.02 1.0e7\n0.01 2.0e7\n")
    with pytest.raises(DeckError) as error:
        read_moordyn(tmp_path / "poly.dat")
    assert "poly.txt:3" in str(error.value) and "increasing strains" in str(error.value)


def test_wave_kinematics_on_a_held_point():
    """A point held 20 m deep in a regular wave (T 10 s, H 2 m, 100 m of water, travelling at 30 deg):
    the force on its holder is Morison's, rho V (1 + Ca) times the Airy acceleration (finite depth),
    plus drag 1/2 rho CdA |u| u on the Airy velocity, against the closed forms to 1e-9."""
    depth, z, period, amplitude, phase, heading = 100.0, -20.0, 10.0, 1.0, 0.3, np.radians(30.0)
    volume, ca, cda = 2.0, 0.8, 1.5
    omega = 2 * np.pi / period
    k = omega**2 / G
    for _ in range(100):
        k = omega**2 / (G * np.tanh(k * depth))
    position = np.array([12.0, -5.0, z])
    points = [PointSpec(COUPLED, tuple(position), mass=volume * RHO, volume=volume, drag_area=cda, added_mass=ca)]
    system = LumpedSystem(Environment(G, RHO, depth), points, [])
    system.set_waves(np.array([omega]), np.array([amplitude]), np.array([phase]), heading)
    system.set_coupled(position[None, :], np.zeros((1, 3)))
    direction = np.array([np.cos(heading), np.sin(heading), 0.0])
    ch, sh = (np.cosh(k * (z + depth)) / np.sinh(k * depth), np.sinh(k * (z + depth)) / np.sinh(k * depth))
    h = 0.1
    for n in range(1, 101):
        system.set_coupled(position[None, :], np.zeros((1, 3)))
        system.step(h, commit=True)
        theta = omega * n * h - k * position @ direction + phase
        velocity = amplitude * omega * (ch * np.cos(theta) * direction + [0, 0, sh * np.sin(theta)])
        acceleration = amplitude * omega**2 * (-ch * np.sin(theta) * direction + [0, 0, sh * np.cos(theta)])
        expected = RHO * volume * (1 + ca) * acceleration + 0.5 * RHO * cda * np.linalg.norm(velocity) * velocity
        assert np.abs(system.coupled_forces()[0] - expected).max() < 1e-9 * np.abs(expected).max()


def test_waves_on_the_lines_from_a_case_file(tmp_path):
    """`wave_kinematics = true` puts the case's waves on the lines: under a regular wave, with the
    platform held still, the fairlead tensions oscillate at the wave period (and not without it);
    `node_channels` records the node positions."""
    text = """
[simulation]
tmax = 100.0
[environment.waves]
kind = "regular"
height = 6.0
period = 8.0
[[bodies]]
name = "platform"
[mooring]
wave_kinematics = {waves}
node_channels = true
"""
    calm = run_case(tmp_path, text.format(waves="false"))
    waves = run_case(tmp_path, text.format(waves="true"))
    late = waves["Time"] > 20
    assert calm["FAIRTEN1"][late].std() < 100.0  # N: statics residue only
    swing = waves["FAIRTEN1"][late] - waves["FAIRTEN1"][late].mean()
    assert swing.std() > 1e3
    spectrum = np.abs(np.fft.rfft(swing))
    frequencies = np.fft.rfftfreq(len(swing), 0.2)
    assert abs(frequencies[np.argmax(spectrum)] - 1 / 8.0) <= 1 / 80.0  # one bin of the 80 s record
    assert abs(waves["LINE1N50PX"][0] - (-58.0)) < 1e-9 and "LINE3N0PZ" in waves.channels


def test_lines_are_solved_in_connected_groups():
    """Points joined by a line, a winch path or one body share a group; each group is a system of its
    own whose numbers are those of the same lines alone (bit for bit); liblumped's messages keep the
    whole file's numbering."""
    from orcawind_mooring_lumped.native import (
        COUPLED,
        FIXED,
        Environment,
        LineSpec,
        LumpedSystem,
        PointSpec,
    )

    env = Environment(9.81, 1025.0, 100.0)
    chain = (20, 90.0, 0.1, 50.0, 1e8, 0.0, 1.0, 1.0, 0.0, 0.0)
    points = [PointSpec(COUPLED, (0.0, 0.0, -10.0)), PointSpec(FIXED, (80.0, 0.0, -100.0)),
              PointSpec(COUPLED, (500.0, 0.0, -10.0)), PointSpec(FIXED, (420.0, 0.0, -100.0)),
              PointSpec(COUPLED, (0.0, 5.0, -10.0)), PointSpec(FIXED, (0.0, 85.0, -100.0))]  # fmt: skip
    lines = [LineSpec(1, 0, *chain), LineSpec(3, 2, *chain), LineSpec(5, 4, *chain)]
    rides = {0: "A", 2: "B", 4: "A"}
    whole = LineGroups(env, points, lines, rides)
    assert [(g.lines, g.bodies) for g in whole.groups] == [([0, 2], {"A"}), ([1], {"B"})]
    alone = LumpedSystem(env, [points[2], points[3]], [LineSpec(1, 0, *chain)])
    x = np.array([p.position for p in points if p.kind == COUPLED]) + [1.0, 0.0, 0.5]
    whole.set_coupled(x, np.zeros_like(x))
    alone.set_coupled(x[1:2], np.zeros((1, 3)))
    for system in (whole, alone):
        system.statics(1e-3, 500)
        system.step(0.2, commit=True)
    assert np.array_equal(whole.line_end_forces(1)[1], alone.line_end_forces(0)[1])
    assert np.array_equal(whole.coupled_forces()[1], alone.coupled_forces()[0])
    assert len(LineGroups(env, points, lines, rides, links=[[0, 2]]).groups) == 1  # a winch over both
    bad = [*lines[:2], LineSpec(5, 4, 0, *chain[1:])]
    with pytest.raises(MooringError, match="^line 3: segments"):
        LineGroups(env, points, bad, rides)
