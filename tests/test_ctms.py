"""The constant-tension mooring system of examples/ctms (paper section 4): the clump weight on winch wires
holds the windward line's tension near its submerged weight, rises as the platform drifts, and stops
short of the platform and the seabed. Expectations come from statics and the file's own numbers, not
from the runs: the clump's weight (M - rho V) g, the wires' shared tension, the tension a fixed-length
chain would reach at the same offset."""

from pathlib import Path

import numpy as np
import pytest
from casebuild import run_case

from orcawind.io.moordyn import read_moordyn

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "ctms"
RHO, G = 1025.0, 9.81
FULL = read_moordyn(EXAMPLE / "ctms_full.dat")
CLUMP = FULL.points[6]
WEIGHT = (CLUMP.mass - RHO * CLUMP.volume) * G  # submerged weight, N
CHAIN = FULL.line_types["chain"]
CHAIN_WET = (CHAIN.mass_per_length - RHO * np.pi / 4 * CHAIN.diameter**2) * G  # N/m
AUX = FULL.lines[3]  # the auxiliary chain, Fairlead 5 to the clump
PULLEY_Z = FULL.points[4].position[2]  # the centre pulley, body frame (m)
CLUMP_HALF_HEIGHT = CLUMP.volume / (np.pi / 4 * 5.0**2) / 2  # a 5 m diameter steel cylinder (README.md)
SEABED = -45.0


def winch_tables() -> str:
    """The [[mooring.winches]] tables of the example's case, verbatim."""
    text = (EXAMPLE / "ctms_full.toml").read_text()
    return "[[mooring.winches]]" + text.split("[[mooring.winches]]", 1)[1].split("[[turbines]]")[0]


def mooring(extra: str = "") -> str:
    return f"""
[mooring]
file = "{EXAMPLE / "ctms_full.dat"}"
depth = 45.0
scheme = "explicit"
{extra}
{winch_tables()}
"""


def test_the_clump_is_the_papers():
    """Table 3: 300 t submerged; the auxiliary chain 22 m; the chains 650 m to anchors 698.8 m out."""
    assert WEIGHT == pytest.approx(300e3 * G, rel=1e-4)
    assert AUX.length == 22.0
    assert all(line.length == 650.0 for line in FULL.lines[:3])
    anchors = [np.hypot(*FULL.points[i].position[:2]) for i in (10, 11, 12)]
    assert anchors == pytest.approx([698.8] * 3, abs=1e-3)


@pytest.fixture(scope="module")
def ramp(tmp_path_factory):
    """The platform pushed downwind quasi-statically, surge 0 -> 34 m over 150 s (at most 0.36 m/s),
    mooring alone: past the clump's lift-off, along the plateau and onto the stroke limiters."""
    case = f"""
[simulation]
tmax = 150.0
[[bodies]]
name = "platform"
[bodies.motion]
offset = [17, 0, 0, 0, 0, 0]
amplitude = [17, 0, 0, 0, 0, 0]
period = [300, 0, 0, 0, 0, 0]
phase = [-90, 0, 0, 0, 0, 0]
{mooring()}
"""
    return run_case(tmp_path_factory.mktemp("ramp"), case)


def smooth(x: np.ndarray, seconds: float = 5.0, dt: float = 0.2) -> np.ndarray:
    """Running mean over a few seconds: the clump bouncing on its three wires (about 1 s) filtered out."""
    n = int(round(seconds / dt))
    return np.convolve(x, np.ones(n) / n, mode="same")


def fixed_chain_tension(surge: float) -> float:
    """A lower bound of what the same 650 m chain with a fixed length would pull with at this offset: its
    elastic stretch to the straight chord (its sag only adds to it)."""
    anchor, fairlead = np.array([-698.8, -45.0]), np.array([-59.0 + surge, -14.0])
    chord = np.linalg.norm(fairlead - anchor)
    return CHAIN.ea * max(chord - 650.0, 0.0) / 650.0


def test_clump_rises_when_the_wires_carry_its_weight(ramp):
    """The clump hangs on its auxiliary chain (22 m below Fairlead 5) until the three wires together pull
    with its submerged weight; it then rises, and while it is up the wires share that weight: their
    tensions sum to W plus at most the slack auxiliary chain's own weight (clump statics), within 3 % once
    the clump's bouncing on the wires (about 1 s) is averaged out over 5 s."""
    z, surge = ramp["POINT6PZ"], ramp["PtfmSurge"]
    wires = smooth(ramp["WINCHTEN1"] + ramp["WINCHTEN2"] + ramp["WINCHTEN3"])
    hanging = FULL.points[5].position[2] - AUX.length
    resting = surge < 3.0
    assert np.abs(z[resting] - hanging).max() < 0.05  # held by the auxiliary chain (1 cm of stretch)
    assert wires[resting].max() < 0.8 * WEIGHT
    up = (z - hanging > 0.5) & (smooth(ramp["WINCHTEN4"], 10.0) < 1.0)  # lifted, the stroke limiter slack
    assert up.sum() > 200
    assert wires[up].min() > 0.97 * WEIGHT
    assert wires[up].max() < 1.03 * (WEIGHT + CHAIN_WET * AUX.length)
    lift_off = surge[np.argmax(z - hanging > 0.5)]
    assert 5.0 < lift_off < 12.0


def test_line1_tension_plateaus_instead_of_climbing(ramp):
    """With the clump up, Line 1 holds W less what the leeward wires take: between 12 and 25 m of surge its
    tension (5 s means) stays within 80-102 % of W, where the same chain at a fixed length would pull with
    4-26 times W."""
    surge, tension = ramp["PtfmSurge"], smooth(ramp["FAIRTEN1"])
    plateau = (surge > 12.0) & (surge < 25.0)
    assert tension[plateau].min() > 0.80 * WEIGHT
    assert tension[plateau].max() < 1.02 * WEIGHT
    assert fixed_chain_tension(12.0) > 4 * WEIGHT and fixed_chain_tension(25.0) > 25 * WEIGHT
    # what the leeward wires do not take, Line 1 does (the clump's statics again), within 3 %
    leeward = smooth(ramp["WINCHTEN2"] + ramp["WINCHTEN3"])
    share = (tension[plateau] + leeward[plateau]) / WEIGHT
    assert share.min() > 0.97 and share.max() < 1.03 * (1 + CHAIN_WET * AUX.length / WEIGHT)


def test_stroke_limiter_stops_the_clump_below_the_pulley(ramp):
    """The limiters take the load once 19.5 m of wire have run out: the clump has risen by the stroke
    (within the wires' stretch) and stops with at least 1 m between its top and the centre pulley; it never
    reaches the seabed."""
    z = ramp["POINT6PZ"]
    hanging = FULL.points[5].position[2] - AUX.length
    stopped = ramp["WINCHTEN4"] > 1e6
    assert stopped.any()
    assert abs(z[stopped].max() - hanging - 19.5) < 0.5
    assert (z + CLUMP_HALF_HEIGHT).max() < PULLEY_Z - 1.0
    assert (z - CLUMP_HALF_HEIGHT).min() > SEABED + 1.0


def test_coupled_strong_wind(tmp_path):
    """The free platform with ROSCO in steady 11 m/s wind (about the rotor's largest thrust), still water,
    90 s from rest: the thrust pushes it onto the plateau (surge peaks at 11.7 m at 45 s: ROSCO's floating
    feedback, as under OpenFAST, holds the blades off fine pitch for the first minutes after a start);
    the clump rises; Line 1 never exceeds W by more
    than 2 % and never goes slack (no zero-tension troughs: within 5 % of its pretension or above it after
    the first 2 s, within 10 % before);
    the clump stays between the seabed and the platform's centre pulley."""
    case = f"""
[simulation]
tmax = 90.0
[environment.wind]
speed = 11.0
reference_height = 150.0
[[bodies]]
name = "platform"
dynamics = "free"
structure = "rosco:IEA-15-240-RWT-UMaineSemi"
initial = [0.0, 0.0, 0.43, 0.0, 0.0, 0.0]
[bodies.hydro]
backend = "cummins"
{mooring()}
[[turbines]]
name = "T1"
body = "platform"
rotor_speed = 7.56
pitch = 0.0
[turbines.controller]
backend = "rosco"
[output]
channels = ["PtfmSurge", "PtfmHeave", "PtfmPitch", "FAIRTEN1", "WINCHTEN1", "WINCHTEN2", "WINCHTEN3", "POINT6PZ"]
"""
    r = run_case(tmp_path, case)
    z, heave, tension = r["POINT6PZ"], r["PtfmHeave"], r["FAIRTEN1"]
    hanging = heave + FULL.points[5].position[2] - AUX.length
    assert r["PtfmSurge"].max() > 11.0
    assert (z - hanging).max() > 3.0
    assert tension.max() < 1.02 * WEIGHT
    # the start (the rotor set at 7.56 rpm and 0 deg into 11 m/s) dips it by 5 % at 0.4 s
    assert tension.min() > 0.9 * tension[0]
    assert tension[r["Time"] >= 2.0].min() > 0.95 * tension[0]
    # the lifted clump's vertical equilibrium in time: the wires carry its weight, its inertia (with added
    # mass) and its drag; 5 s means, within 5 % of W (the slack auxiliary chain's share is at most 4 %)
    wires = smooth(r["WINCHTEN1"] + r["WINCHTEN2"] + r["WINCHTEN3"])
    velocity = np.gradient(z, r["Time"])
    inertia = (CLUMP.mass + RHO * CLUMP.added_mass * CLUMP.volume) * np.gradient(velocity, r["Time"])
    drag = 0.5 * RHO * CLUMP.drag_area * np.abs(velocity) * velocity
    expected = smooth(WEIGHT + inertia + drag)
    up = smooth((z - hanging > 0.5).astype(float)) > 0.999
    assert up.sum() > 100
    assert np.abs(wires[up] - expected[up]).max() < 0.05 * WEIGHT
    pitch = np.radians(r["PtfmPitch"])
    pulley = heave + PULLEY_Z * np.cos(pitch)  # the centre pulley on the platform's axis
    assert (z + CLUMP_HALF_HEIGHT - pulley).max() < -1.0
    assert (z - CLUMP_HALF_HEIGHT).min() > SEABED + 1.0


def test_simplified_line1_law_is_fig14():
    """The simplified model's Line 1 (paper Fig. 14): the chain's EA up to the clump's weight, a reduced
    stiffness above it up to 3 % strain, the chain's EA again beyond; Lines 2 and 3 the chain's constant EA."""
    simple = read_moordyn(EXAMPLE / "ctms_simplified.dat")
    strain, tension = (np.array(a) for a in simple.line_types["line1"].table)
    slopes = np.diff(tension) / np.diff(strain)
    assert np.interp(WEIGHT / CHAIN.ea, strain, tension) == pytest.approx(WEIGHT, rel=1e-3)
    assert slopes[0] == pytest.approx(CHAIN.ea, rel=1e-3)
    assert slopes[1] < 0.01 * CHAIN.ea and strain[2] == pytest.approx(0.03)
    assert slopes[2] == pytest.approx(CHAIN.ea, rel=1e-3)
    assert [simple.lines[i].type for i in range(3)] == ["line1", "chain", "chain"]


def test_the_implicit_scheme_runs_through_the_clump_lifting_off():
    """The full CTMS in its storm: the implicit step alone (whole steps, no splitting) runs through the
    clump's lift-offs (it stopped at about 11 s before its Newton iterations were globalised), and in 4
    pieces per step (the example's scheme) it agrees with the explicit reference, RK2 at 1 ms."""
    import orcawind
    from orcawind.errors import OrcawindError

    case = EXAMPLE / "ctms_full.toml"
    common = ["simulation.tmax=30", "output.channels=[]"]
    whole = orcawind.simulate(orcawind.load_case(case, [*common, "mooring.pieces=1", "mooring.max_pieces=1"]))
    assert whole["Time"][-1] == pytest.approx(30.0)
    split = orcawind.simulate(
        orcawind.load_case(case, [*common, "mooring.scheme=implicit", "mooring.pieces=4", "mooring.max_pieces=64"])
    )
    reference = orcawind.simulate(orcawind.load_case(case, [*common, "mooring.scheme=explicit"]))
    for channel in ("PtfmSurge", "PtfmPitch", "FAIRTEN1", "FAIRTEN2"):
        a, b = split[channel], reference[channel]
        assert abs(a.mean() / b.mean() - 1) < 0.01, channel
        assert abs(a.max() / b.max() - 1) < 0.05, channel
    with pytest.raises(OrcawindError, match="max_pieces"):
        orcawind.simulate(
            orcawind.load_case(case, [*common, "simulation.tmax=0.2", "mooring.scheme=implicit", "mooring.pieces=32"])
        )
    with pytest.raises(OrcawindError, match="max_pieces"):
        orcawind.load_case(case, ["mooring.max_pieces=3"])
