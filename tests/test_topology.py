"""Several bodies in one case: each hull sees the sea where it is; bodies that nothing connects move as
they would alone."""

import numpy as np
import pytest
from casebuild import run_case, write_case
from conftest import ROOT
from test_mooring import elastic_catenary

import orcawind
from orcawind.bodies import euler_to_matrix
from orcawind.environment.waves import wavenumbers

DEPTH = 200.0  # the UMaineSemi deck's WtrDpth
PERIOD, HEIGHT = 12.0, 2.0


def two_hulls(dx: float) -> str:
    """Two free VolturnUS-S hulls (turbine mass, no rotor) dx apart along the waves, in regular waves;
    a soft linear spring in surge, sway and yaw stands in for each one's mooring, and the quadratic
    damping is off so that the hulls are linear systems."""
    hull = """
[[bodies]]
name = "{name}"
position = [{x}, 0.0, 0.0]
dynamics = "free"
structure = "rosco:IEA-15-240-RWT-UMaineSemi"
[bodies.hydro]
backend = "cummins"
drift = "none"
additional_damping = false
extra_stiffness = [7.2e4, 7.2e4, 0, 0, 0, 2.5e8]
"""
    return (
        f"""
[simulation]
tmax = 300.0
[environment.waves]
kind = "regular"
height = {HEIGHT}
period = {PERIOD}
"""
        + hull.format(name="B1", x=0.0)
        + hull.format(name="B2", x=dx)
    )


def test_a_hull_half_a_wavelength_downstream_moves_in_antiphase(tmp_path):
    omega = 2 * np.pi / PERIOD
    half = np.pi / wavenumbers(np.array([omega]), DEPTH, 9.81)[0]  # half a finite-depth wavelength
    run = run_case(tmp_path, two_hulls(half))
    t = run["Time"]
    # the elevation each hull records is the incident wave at its own reference point
    np.testing.assert_allclose(run["B1.Wave1Elev"], 0.5 * HEIGHT * np.cos(omega * t), atol=1e-9)
    np.testing.assert_allclose(run["B2.Wave1Elev"], -0.5 * HEIGHT * np.cos(omega * t), atol=1e-9)
    # from the same start, a linear hull's response to the opposite forcing is the opposite motion: about
    # what each does in still water, the two mirror each other (to the small nonlinear terms)
    still = run_case(tmp_path, two_hulls(half).replace('kind = "regular"', 'kind = "still"'))
    for dof in ("PtfmHeave", "PtfmPitch", "PtfmSurge"):
        a, b = run[f"B1.{dof}"] - still[f"B1.{dof}"], run[f"B2.{dof}"] - still[f"B2.{dof}"]
        assert np.abs(a).max() > 0.1, dof  # the waves move it
        assert np.abs(a + b).max() < 0.01 * np.abs(a).max(), (dof, np.abs(a + b).max(), np.abs(a).max())  # 0.005-0.4 %


# --- two FOWTs, each on its own moorings or sharing a line (examples/shared_mooring) ------------------

SHARED = ROOT / "examples" / "shared_mooring" / "case.toml"
LINES = {"B1": (1, 2, 5), "B2": (3, 4, 6)}  # independent.dat's chains of each hull; alone_*.dat's are 1, 2, 3


def test_two_unconnected_fowts_run_as_two_single_ones():
    """The shared line replaced by a third anchored chain on each hull: one case with both hulls and
    both turbines (ROSCO twice) gives what each hull and turbine gives alone, bit for bit, in every
    channel: nothing couples the hulls, so the host solves each by itself (orcawind.topology), and the
    mooring each hull's chains by themselves, at the case's own Newton tolerances."""
    common = ["simulation.tmax=40"]
    pair = orcawind.simulate(orcawind.load_case(SHARED, [*common, "mooring.file=independent.dat"]))
    for body, turbine in (("B1", "T1"), ("B2", "T2")):
        single = orcawind.simulate(orcawind.load_case(SHARED.parent / f"alone_{body}.toml", common))
        compared = set()
        for theirs in single.channels:
            if theirs[:7] in ("FAIRTEN", "ANCHTEN"):
                ours = theirs[:7] + str(LINES[body][int(theirs[7:]) - 1])
            else:
                ours = next(c for c in (theirs, f"{body}.{theirs}", f"{turbine}.{theirs}") if c in pair.channels)
            assert np.array_equal(pair[ours], single[theirs]), (ours, np.abs(pair[ours] - single[theirs]).max())
            compared.add(theirs)
        needed = {"PtfmSurge", "PtfmPitch", "PtfmYaw", "Wave1Elev", "FAIRTEN1", "GenPwr", "RotSpeed", "BldPitch1"}
        assert needed <= compared and len(compared) > 70, sorted(compared)


def test_unconnected_fowts_step_apart_with_rk4_too():
    """The explicit reference scheme steps each group by itself as well: B2's motion in the pair is its
    motion alone, bit for bit (RK4 at 0.02 s, the explicit mooring)."""
    common = ["simulation.tmax=2", "simulation.integrator=rk4", "simulation.dt_global=0.02", "mooring.scheme=explicit"]
    pair = orcawind.simulate(orcawind.load_case(SHARED, [*common, "mooring.file=independent.dat"]))
    single = orcawind.simulate(orcawind.load_case(SHARED.parent / "alone_B2.toml", common))
    for dof in DOFS:
        assert np.array_equal(pair[f"B2.{dof}"], single[dof]), dof
    assert np.abs(single["PtfmSurge"]).max() > 0.01  # it moves


def fairlead(run, body: str, local: np.ndarray, origin: np.ndarray, late: np.ndarray) -> np.ndarray:
    """A fairlead's mean global position from the body's mean pose."""
    q = [run[f"{body}.{c}" if f"{body}.{c}" in run.channels else c][late].mean() for c in DOFS]
    rotation = euler_to_matrix(*np.radians(q[3:]))
    return origin + np.array(q[:3]) + rotation @ local


DOFS = ("PtfmSurge", "PtfmSway", "PtfmHeave", "PtfmRoll", "PtfmPitch", "PtfmYaw")
CHAIN = (850.0, 685.0 * 9.81 - 1025.0 * 9.81 * np.pi * 0.333**2 / 4, 3.27e9)  # shared_mooring's chains
ROPE = (1375.38, 43.0 * 9.81 - 1025.0 * 9.81 * np.pi * 0.2**2 / 4, 2.0e8)  # and its shared line


def chain_force(fair: np.ndarray, anchor: np.ndarray) -> np.ndarray:
    """Horizontal force of a grounded chain on its fairlead, from the elastic catenary."""
    span = np.hypot(*(anchor - fair)[:2])
    _, horizontal = elastic_catenary(span, fair[2] - anchor[2], *CHAIN[:1], *CHAIN[1:], seabed=True)
    return horizontal * (anchor - fair)[:2] / span


@pytest.mark.parametrize("speed", [8.0, 12.0])
def test_the_shared_line_follows_its_quasi_static_catenary(tmp_path, speed):
    """Steady wind along the line joining the hulls, still water: the shared line's mean tension is the
    elastic catenary's between the fairleads' mean positions (within 5 %), and the downwind hull's
    chains and shared line balance the same mean load as its three chains do when it is alone."""
    common = ["simulation.tmax=600", "environment.wind.kind=steady", f"environment.wind.speed={speed}",
              "environment.waves.kind=still"]  # fmt: skip
    pair = orcawind.simulate(orcawind.load_case(SHARED, common))
    single = orcawind.simulate(orcawind.load_case(SHARED.parent / "alone_B2.toml", common))
    late = pair["Time"] >= 300.0
    b1, b2 = np.zeros(3), np.array([1500.0, 0.0, 0.0])
    a = fairlead(pair, "B1", np.array([58.0, 0.0, -14.0]), b1, late)
    b = fairlead(pair, "B2", np.array([-58.0, 0.0, -14.0]), b2, late)
    at_b2, at_b1 = elastic_catenary(np.hypot(*(b - a)[:2]), b[2] - a[2], ROPE[0], ROPE[1], ROPE[2], seabed=False)
    tension = pair["FAIRTEN5"][late].mean()  # at B2's end
    assert abs(tension / max(at_b2, at_b1) - 1) < 0.05, (tension, at_b2, at_b1)
    # B2's mean x-force balance: its two chains and the shared line here, its three chains alone
    anchors = {(29.0, 50.229): (1918.8, 725.383), (29.0, -50.229): (1918.8, -725.383), (-58.0, 0.0): (662.4, 0.0)}

    def chains(run, points, origin):  # noqa: E306
        lateness = run["Time"] >= 300.0
        return sum(chain_force(fairlead(run, "B2", np.array([*p, -14.0]), origin, lateness),
                               np.array([*anchors[p], -200.0]))[0] for p in points)  # fmt: skip

    rope = tension * (a - b)[0] / np.linalg.norm(a - b)  # the shared line pulls B2 towards B1
    here = chains(pair, list(anchors)[:2], b2) + rope
    alone_ = chains(single, list(anchors), b2)
    thrust = single["RtAeroFxh"][single["Time"] >= 300.0].mean()
    assert abs(here - alone_) < 0.05 * thrust, (here, alone_, thrust)
    assert pair["B2.PtfmSurge"][late].mean() - single["PtfmSurge"][late].mean() > 1.0  # a softer hold downwind


def test_a_platform_body_carries_the_masses_of_the_turbines_standing_on_it(tmp_path):
    """`platform` (the hull alone) with its turbine on it is `structure` (hull and turbine); the same
    turbine moved and turned carries its mass there; ballast adds a point mass."""
    base = """
[[bodies]]
name = "hull"
dynamics = "free"
{body}
[[turbines]]
name = "T1"
body = "hull"
{turbine}
"""
    deck = 'structure = "rosco:IEA-15-240-RWT-UMaineSemi"'
    whole = orcawind.load_case(write_case(tmp_path, base.format(body=deck, turbine=""))).bodies[0].mass
    split = 'platform = "rosco:IEA-15-240-RWT-UMaineSemi"'
    parts = orcawind.load_case(write_case(tmp_path, base.format(body=split, turbine=""))).bodies[0].mass
    assert parts.mass == pytest.approx(whole.mass, rel=1e-12)
    np.testing.assert_allclose(parts.cm, whole.cm, atol=1e-9)
    np.testing.assert_allclose(parts.inertia, whole.inertia, rtol=1e-9, atol=1e-6 * np.abs(whole.inertia).max())
    moved = base.format(
        body=split + "\nballast = [1.0e6, 0.0, 0.0, -20.0]", turbine="position = [0.0, 40.0, 15.0]\nheading = 90.0"
    )
    m = orcawind.load_case(write_case(tmp_path, moved)).bodies[0].mass
    tower_mass = whole.mass - 17838000.0  # the deck's PtfmMass
    assert m.mass == pytest.approx(whole.mass + 1.0e6)
    # the turbine's centre, turned 90 deg (x -> y) and moved 40 m sideways; the ballast below the keel
    turbine_cm = (whole.mass * whole.cm - 17838000.0 * np.array([0.0, 0.0, -14.4])) / tower_mass
    expected = (17838000.0 * np.array([0.0, 0.0, -14.4]) + 1.0e6 * np.array([0.0, 0.0, -20.0])
                + tower_mass * (np.array([-turbine_cm[1], turbine_cm[0] + 40.0, turbine_cm[2]]))) / m.mass  # fmt: skip
    np.testing.assert_allclose(m.cm, expected, atol=1e-9)


DUAL = ROOT / "examples" / "dual_rotor" / "case.toml"
STEADY_STILL = ["environment.wind.kind=steady", "environment.wind.speed=11.4", "environment.waves.kind=still"]


def test_two_rosco_instances_on_one_hull_share_no_state():
    """The dual rotor on a held hull in steady wind: both rotors see the same inflow, so their
    controllers, separate ROSCO instances in one process, must return the same commands (to rounding:
    the two rotors' element positions differ by 140 m in y, the last bits of the tower offsets with
    them); any state the two shared would make the second one's calls differ at once and by much."""
    case = orcawind.load_case(DUAL, [*STEADY_STILL, "simulation.tmax=60", "bodies.hull.dynamics=prescribed"])
    run = orcawind.simulate(case)
    channels = [c.removeprefix("T1.") for c in run.channels if c.startswith("T1.")]
    assert {"RotSpeed", "BldPitch1", "GenPwr"} <= set(channels)
    for name in channels:
        scale = np.abs(run[f"T1.{name}"]).max()
        np.testing.assert_allclose(run[f"T2.{name}"], run[f"T1.{name}"], rtol=0, atol=1e-12 * scale, err_msg=name)
    assert run["T1.BldPitch1"].max() > 0.5  # ROSCO is working at rated, not idling


def test_unequal_thrust_yaws_the_dual_rotor_hull(tmp_path):
    """T2 parked and feathered, T1 at rated: the thrust difference over the 140 m between the rotors
    yaws the hull until its chains' yaw moment, from the elastic catenary at the mean pose, balances
    the rotors' mean yaw moment about the hull (within 10 %)."""
    head, t2 = DUAL.read_text().split('name = "T2"')
    t2 = t2.replace("rotor_speed = 12.1", "rotor_speed = 0.0").replace("pitch = 0.0", "pitch = 90.0")
    t2 = t2.replace('[turbines.controller]\nbackend = "rosco"\n', "")
    loads = [f"T{i}.{c}" for i in (1, 2) for c in ("AeroFxi", "AeroFyi", "AeroMzi")]
    channels = f"output.channels={[*loads, *DOFS, 'T1.BldPitch1']}".replace("'", '"')
    run = run_case(tmp_path, head + 'name = "T2"' + t2, [*STEADY_STILL, "simulation.tmax=900", channels])
    late = run["Time"] >= 600.0
    origin = np.zeros(3)
    centre = fairlead(run, "hull", np.zeros(3), origin, late)  # the hull's mean reference point
    rotation = euler_to_matrix(*np.radians([run[c][late].mean() for c in DOFS[3:]]))
    aero = 0.0
    for i, y in ((1, 70.0), (2, -70.0)):
        force = np.array([run[f"T{i}.AeroFxi"][late].mean(), run[f"T{i}.AeroFyi"][late].mean(), 0.0])
        base = centre + rotation @ np.array([0.0, y, 15.0])
        aero += run[f"T{i}.AeroMzi"][late].mean() + np.cross(base - centre, force)[2]
    # the deck's MoorDyn chains (the same line type as shared_mooring's, CHAIN)
    anchors = {(-58.0, 0.0): (-837.6, 0.0), (29.0, 50.229): (418.8, 725.383), (29.0, -50.229): (418.8, -725.383)}
    chains = 0.0
    for (fx, fy), anchor in anchors.items():
        fair = fairlead(run, "hull", np.array([fx, fy, -14.0]), origin, late)
        horizontal = chain_force(fair, np.array([*anchor, -200.0]))
        chains += np.cross(fair - centre, [*horizontal, 0.0])[2]
    yaw = run["PtfmYaw"][late].mean()
    assert aero < -2e7 and yaw < -1.0, (aero, yaw)  # N m, deg: T1's thrust on the port side turns it clockwise
    assert abs(chains + aero) < 0.1 * abs(aero), (chains, aero)


def test_connected_groups_join_what_couples():
    """The grouping rule on names: sets join their members, transitively; the order is the names'."""
    from orcawind.topology import connected_groups

    names = ["A", "B", "C", "D", "E"]
    assert connected_groups(names, []) == [["A"], ["B"], ["C"], ["D"], ["E"]]
    assert connected_groups(names, [["D", "B"], ["E"], ["B", "E", "X"]]) == [["A"], ["B", "D", "E"], ["C"]]
    assert connected_groups(names, [names]) == [names]
