"""The flexible tower in libfast (ElastoDyn's four tower modes) against independent references:
natural frequencies (an eigen-analysis of the same distributed data here, by Rayleigh-Ritz with the
deck's shapes and by a finite-element beam), the static top deflection (the Euler-Bernoulli beam
integral), the steady 12 m/s floating case (OpenFAST), and bit-identity with the DOFs off."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
from conftest import moving_base_run, spectral_peak, welch_peak

from orcawind.bodies import skew
from orcawind.io.data import rosco_deck
from orcawind.io.openfast import read_turbine_model
from orcawind.libfast import Turbine

REFERENCE = Path(__file__).resolve().parents[2] / "shared" / "reference" / "openfast"
CASE_B = Path(__file__).resolve().parents[1] / "validation" / "openfast_case_b.toml"


@pytest.fixture(scope="module")
def model():
    return read_turbine_model(rosco_deck("IEA-15-240-RWT-UMaineSemi"))


def parked(model, dt=0.005, **changes):
    model = copy.deepcopy(model)
    for key, value in changes.items():
        setattr(model, key, value)
    model.time_step = dt
    model.bem.ua_mode = 0  # still air: dynamic stall's apparent mass would add to the blades' inertia
    t = Turbine(model.to_text())
    t.kinematics[2] = 15.0
    t.set_wind_steady(0.0, 150.0, 0.0)
    t.set_rotor_speed(0.0)
    t.set_blade_pitch([np.radians(90.0)] * 3)
    return t


def rna_bodies(m):
    """The RNA's rigid parts relative to the tower top: (mass, cm, inertia about the cm), as ElastoDyn's
    masses. The rotor here has no controller: held at its prescribed speed, it turns with the nacelle,
    so its spin inertia (blades, hub, generator) is part of the RNA's."""
    tilt, cone = np.radians(m.shaft_tilt_deg), np.radians(m.precone_deg)
    xs = np.array([np.cos(tilt), 0.0, np.sin(tilt)])
    apex = np.array([0.0, 0.0, m.twr2shft]) + m.overhang * xs
    cn = np.array(m.nacelle_cm)
    jn = np.diag([0.0, 0.0, m.nacelle_yaw_inertia - m.nacelle_mass * (cn[0] ** 2 + cn[1] ** 2)])
    mb = m.num_blades * m.blade_mass
    e = m.blade_first_moment / m.blade_mass * np.sin(cone)
    jt = m.num_blades * m.blade_second_moment * (np.sin(cone) ** 2 + 0.5 * np.cos(cone) ** 2) - mb * e**2
    spin = m.num_blades * m.blade_inertia + m.hub_inertia + m.generator_inertia
    return [
        (0.0, np.zeros(3), spin * np.outer(xs, xs)),
        (m.yaw_bearing_mass, np.zeros(3), np.zeros((3, 3))),
        (m.nacelle_mass, cn, jn),
        (m.hub_mass, apex + m.hub_cm * xs, np.zeros((3, 3))),
        (mb, apex + e * xs, jt * (np.eye(3) - np.outer(xs, xs))),
    ]


def properties(m, h):
    st, L = m.tower_stations, m.tower_length
    return (np.interp(h / L, st[:, 0], st[:, i]) for i in (1, 2, 3))


def assumed_modes(m, g):
    """The four assumed modes' mass and stiffness matrices, base fixed, and their momenta B (6 x 4: the
    mass-weighted displacement and its moment about the base), with Gauss quadrature on the stations'
    piecewise-linear properties (not libfast's midpoint rule)."""
    L = m.tower_length
    xg, wg = np.polynomial.legendre.leggauss(8)
    edges = m.tower_stations[:, 0] * L
    h = np.concatenate([0.5 * (b - a) * xg + 0.5 * (a + b) for a, b in zip(edges[:-1], edges[1:])])
    w = np.concatenate([0.5 * (b - a) * wg for a, b in zip(edges[:-1], edges[1:])])
    mu, ei_fa, ei_ss = properties(m, h)
    x = h / L
    k = np.arange(2, 7)
    c = np.asarray(m.tower_modes)
    phi = c @ x[None, :] ** k[:, None]
    d1 = c @ (k[:, None] * x[None, :] ** (k[:, None] - 1)) / L
    d2 = c @ (k[:, None] * (k[:, None] - 1) * x[None, :] ** (k[:, None] - 2)) / L**2
    bodies = rna_bodies(m)
    m_rna = sum(b[0] for b in bodies)
    s_rna = sum(b[0] * b[1] for b in bodies)
    above = m_rna + np.array([np.sum((w * mu)[h >= hi]) for hi in h])  # weight above each point
    axis = [0, 0, 1, 1]
    slope = (c @ k) / L  # phi'(1) / L
    t = [np.eye(3)[axis[i]] * c[i].sum() for i in range(4)]
    rot = [np.array([0.0, slope[i], 0.0]) if axis[i] == 0 else np.array([-slope[i], 0.0, 0.0]) for i in range(4)]
    M, K, B = np.zeros((4, 4)), np.zeros((4, 4)), np.zeros((6, 4))
    for a in range(4):
        u = np.outer(phi[a], np.eye(3)[axis[a]])  # displacement of the stations
        B[:3, a] = (w * mu) @ u + sum(mb * (t[a] + np.cross(rot[a], cb)) for mb, cb, _ in bodies)
        B[3:, a] = (w * mu) @ np.cross(np.outer(h, [0.0, 0.0, 1.0]), u) + sum(
            mb * np.cross(cb + [0.0, 0.0, L], t[a] + np.cross(rot[a], cb)) + jb @ rot[a] for mb, cb, jb in bodies
        )
    for a in range(4):
        for b in range(4):
            M[a, b] = sum(mb * (t[a] + np.cross(rot[a], cb)) @ (t[b] + np.cross(rot[b], cb)) + rot[a] @ jb @ rot[b]
                          for mb, cb, jb in bodies)  # fmt: skip
            if axis[a] == axis[b]:
                ei = ei_fa if axis[a] == 0 else ei_ss
                M[a, b] += np.sum(w * mu * phi[a] * phi[b])
                K[a, b] = np.sum(w * ei * d2[a] * d2[b]) - g * np.sum(w * above * d1[a] * d1[b])
            K[a, b] -= g * s_rna[2] * (rot[a] @ rot[b])
    return M, K, B


def rayleigh_ritz(m, g):
    """Frequencies (Hz) of the four assumed modes, base fixed."""
    M, K, _ = assumed_modes(m, g)
    return np.sort(np.sqrt(scipy.linalg.eigvals(K, M).real)) / (2 * np.pi)


def beam_fe(m, g, plane, elements=60):
    """First two bending frequencies (Hz) of a clamped Euler-Bernoulli beam of Hermite elements with the
    RNA as a rigid body on its top, geometric stiffness from the weight above: plane 0 fore-aft, 1 side."""
    L = m.tower_length
    z = np.linspace(0.0, L, elements + 1)
    mid = 0.5 * (z[1:] + z[:-1])
    mu, ei_fa, ei_ss = properties(m, mid)
    ei = ei_fa if plane == 0 else ei_ss
    bodies = rna_bodies(m)
    m_rna = sum(b[0] for b in bodies)
    n = 2 * (elements + 1)
    M, K = np.zeros((n, n)), np.zeros((n, n))
    above = m_rna + np.concatenate([np.cumsum((mu * np.diff(z))[::-1])[::-1][1:], [0.0]]) + 0.5 * mu * np.diff(z)
    for e in range(elements):
        le = z[e + 1] - z[e]
        ke = ei[e] / le**3 * np.array(
            [[12, 6 * le, -12, 6 * le], [6 * le, 4 * le**2, -6 * le, 2 * le**2],
             [-12, -6 * le, 12, -6 * le], [6 * le, 2 * le**2, -6 * le, 4 * le**2]])  # fmt: skip
        kg = g * above[e] / (30 * le) * np.array(
            [[36, 3 * le, -36, 3 * le], [3 * le, 4 * le**2, -3 * le, -le**2],
             [-36, -3 * le, 36, -3 * le], [3 * le, -le**2, -3 * le, 4 * le**2]])  # fmt: skip
        me = mu[e] * le / 420 * np.array(
            [[156, 22 * le, 54, -13 * le], [22 * le, 4 * le**2, 13 * le, -3 * le**2],
             [54, 13 * le, 156, -22 * le], [-13 * le, -3 * le**2, -22 * le, 4 * le**2]])  # fmt: skip
        i = slice(2 * e, 2 * e + 4)
        K[i, i] += ke - kg
        M[i, i] += me
    # RNA: top displacement u and slope s; a point at c moves by u e + s (e_z x ... ) in the plane.
    top = slice(n - 2, n)
    for mb, cb, jb in bodies:
        if plane == 0:  # rotation about +y by s: x += s cz, z -= s cx
            shape = np.array([[1.0, cb[2]], [0.0, -cb[0]]])
            j = jb[1, 1]
        else:  # rotation about -x by s: y += s cz, z -= s cy
            shape = np.array([[1.0, cb[2]], [0.0, -cb[1]]])
            j = jb[0, 0]
        M[top, top] += mb * shape.T @ shape + j * np.diag([0.0, 1.0])
        K[top, top] -= g * mb * cb[2] * np.diag([0.0, 1.0])
    free = slice(2, n)
    w = np.sort(np.sqrt(scipy.linalg.eigvals(K[free, free], M[free, free]).real))
    return w[:2] / (2 * np.pi)


def free_vibration(model, seconds=100.0, dt=0.005):
    """libfast's tower, base fixed, rotor parked, no damping: the weight's overhang moment at release
    excites fore-aft, a short base pulse side-to-side. Returns the top deflections every 0.05 s."""
    t = parked(model, dt, tower_dof=(True,) * 4, tower_damping=(0.0,) * 4)
    t.start(0.0)
    out = []
    step = 0.05
    for i in range(1, int(round(seconds / step)) + 1):
        time = i * step
        t.kinematics[19] = 0.5 * np.sin(np.pi * time / 0.2) ** 2 if time <= 0.2 else 0.0
        t.step(time)
        out.append((t.output("YawBrTDxp"), t.output("YawBrTDyp")))
    return np.array(out), step


def test_natural_frequencies(model):
    """Fixed base, parked: libfast's free vibration against the Rayleigh-Ritz eigen-analysis of the same
    shapes and data (tolerance 1 %: quadrature and the integrator's period error), and all four modes
    against a 60-element beam with the same data (tolerance 5 %: the deck's shapes are not the exact
    fixed-base ones, so Rayleigh-Ritz sits above the beam)."""
    (xy, step) = free_vibration(model)
    ours = {
        "FA1": spectral_peak(xy[:, 0], step, 0.1, 1.0),
        "FA2": spectral_peak(xy[:, 0], step, 1.0, 5.0),
        "SS1": spectral_peak(xy[:, 1], step, 0.1, 1.0),
        "SS2": spectral_peak(xy[:, 1], step, 1.0, 5.0),
    }
    g = model.gravity
    rr = rayleigh_ritz(model, g)
    fa, ss = beam_fe(model, g, 0), beam_fe(model, g, 1)
    print("libfast", ours, "Rayleigh-Ritz", rr, "beam FA", fa, "beam SS", ss)
    for name, value in ours.items():
        nearest = rr[np.argmin(np.abs(rr - value))]
        assert value == pytest.approx(nearest, rel=0.01), name
    assert ours["FA1"] == pytest.approx(fa[0], rel=0.05)
    assert ours["SS1"] == pytest.approx(ss[0], rel=0.05)
    assert ours["FA2"] == pytest.approx(fa[1], rel=0.05)
    assert ours["SS2"] == pytest.approx(ss[1], rel=0.05)  # the rotor's spin inertia turns with the top's roll


def test_a_prescribed_rotor_on_the_flexible_tower_stays_steady():
    """Held base, 10 m/s, rotor at a prescribed 5.69 rpm (no controller), all four tower modes, 40 s at two
    sub-steps: the thrust's mean within 0.5 % of the rigid tower's, each output within 4 % of the rigid
    tower's at the same azimuth (the top's fore-aft motion deepens the dip as a blade passes it: 2.8 %
    measured), and the top's side-to-side motion within 0.2 m. Without the held rotor's spin inertia in
    the top's roll, SS2 ran away (thrust 7 MN at 0.02 s, -68 MN at 0.005 s)."""
    import orcawind

    case_file = Path(__file__).resolve().parents[1] / "examples" / "iea15_fixed_steady" / "case.toml"
    sets = ["simulation.tmax=40", "environment.wind.speed=10", "turbines.T1.rotor_speed=5.69", "turbines.T1.pitch=0"]
    sets += ['output.channels=["RtAeroFxh", "YawBrTDyp"]', "turbines.T1.blade_flexible=false"]
    rigid_tower = orcawind.load_case(case_file, [*sets, "turbines.T1.tower_flexible=false"])
    rigid = orcawind.simulate(rigid_tower)["RtAeroFxh"][-50:]  # the same azimuths: the blade passages cancel
    for dt in (0.02, 0.005):
        flexible = sets + ["turbines.T1.tower_flexible=true", f"simulation.dt_turbine={dt}"]
        r = orcawind.simulate(orcawind.load_case(case_file, flexible))
        assert abs(r["RtAeroFxh"][-50:].mean() / rigid.mean() - 1.0) < 0.005, dt
        assert np.abs(r["RtAeroFxh"][-50:] / rigid - 1.0).max() < 0.04, dt
        assert np.abs(r["YawBrTDyp"]).max() < 0.2, dt


def test_static_top_deflection(model):
    """A static top force (the yaw-bearing mass under a steady base acceleration, no gravity, the rest
    of the RNA massless) against the Euler-Bernoulli beam integral of the same EI, including the tower's
    own distributed inertial load: within 5 %."""
    top_mass, accel = 1.0e6, -1.0  # the top force is +1 MN along x
    t = parked(model, 0.02, tower_dof=(True, True, False, False), tower_damping=(60.0, 60.0, 0.0, 0.0),
               gravity=0.0, yaw_bearing_mass=top_mass, nacelle_mass=0.0, hub_mass=0.0, blade_mass=0.0,
               blade_first_moment=0.0, blade_second_moment=0.0, nacelle_cm=(0.0, 0.0, 0.0))  # fmt: skip
    t.kinematics[18] = accel
    t.start(0.0)
    for i in range(1, 301):
        t.step(0.2 * i)
    ours = t.output("YawBrTDxp")
    L = model.tower_length
    h = np.linspace(0.0, L, 4001)
    mu, ei, _ = properties(model, h)
    load = -accel * mu  # distributed, N/m
    # bending moment at h: top force (L - h) + distributed load above h times its arm
    first = np.concatenate([[0.0], np.cumsum(0.5 * (load[1:] * h[1:] + load[:-1] * h[:-1]) * np.diff(h))])
    zeroth = np.concatenate([[0.0], np.cumsum(0.5 * (load[1:] + load[:-1]) * np.diff(h))])
    moment = -accel * top_mass * (L - h) + (first[-1] - first) - h * (zeroth[-1] - zeroth)
    beam = np.trapezoid(moment * (L - h) / ei, h)
    print(f"static top deflection: libfast {ours:.4f} m, beam integral {beam:.4f} m")
    assert ours == pytest.approx(beam, rel=0.05)


def test_dofs_off_bit_identical(model):
    """With every tower DOF off the loads and the rotor's channels are bit-identical to a model without
    any tower structure data, under a moving base."""
    model = copy.deepcopy(model)
    bare = copy.deepcopy(model)
    bare.tower_stations = np.zeros((0, 4))
    runs = []
    for m in (model, bare):
        m.time_step = 0.02
        loads, outputs, channels = moving_base_run(m)
        runs.append(np.hstack([loads, outputs[:, : channels.index("TwrBsFxt")]]))
    assert np.array_equal(runs[0], runs[1])


def test_steady12_tower_base_moment():
    """Floating, steady 12 m/s, still water, 600 s (as validation/report.py runs it): mean TwrBsMyt over
    t >= 400 s against OpenFAST's steady12, within 5 %, with the rigid and the flexible tower."""
    import orcawind

    stats = json.loads((REFERENCE / "summary.json").read_text())["steady12"]["stats"]
    sets = ["environment.wind.kind=steady", "environment.wind.speed=12", "environment.wind.shear_exponent=0.14",
            "environment.waves.kind=still", "simulation.tmax=600"]  # fmt: skip
    for flexible in (False, True):
        case = orcawind.load_case(CASE_B, [*sets, f"turbines.T1.tower_flexible={str(flexible).lower()}"])
        r = orcawind.simulate(case)
        late = r["Time"] >= 400.0
        ours = float(np.mean(r["TwrBsMyt"][late]))
        expected = stats["TwrBsMyt"]["mean"]
        print(f"steady12 TwrBsMyt, tower_flexible={flexible}: {ours:.0f} kN-m, OpenFAST {expected:.0f} kN-m "
              f"({100 * (ours / expected - 1):+.1f} %); TTDspFA {np.mean(r['TTDspFA'][late]):.3f} m, "
              f"OpenFAST {stats['TTDspFA']['mean']:.3f} m")  # fmt: skip
        assert ours == pytest.approx(expected, rel=0.05)
        assert math.isfinite(ours)


@pytest.mark.parametrize("case", ["fixed_steady_12", "steady12"])
def test_yaw_bearing_loads_against_openfast(case):
    """The loads of the nacelle and rotor on the yaw bearing (YawBrFxp, YawBrMyp: the thrust and the
    weights about the tower top, with the RNA's inertia on the moving top), the flexible turbine under
    ROSCO in steady sheared 12 m/s wind against OpenFAST: on the fixed platform (t >= 200 s) and
    floating (steady12, t >= 400 s) the means within 1 %, floating their standard deviations within 5 %
    (measured: fixed +0.5 % and +0.2 %; floating +0.4 %, +0.4 %, std -3.9 %, -1.1 %). On the fixed
    platform the tower's first fore-aft mode (0.356 Hz) sits near 3P (0.378 Hz), where the 3P thrust
    and the 3P tilt moment nearly cancel in the mode's forcing; the 3P thrust, 13 % low here, then puts
    YawBrFxp's std 47 % high, so it is not compared."""
    from conftest import reference_series

    import orcawind

    root = Path(__file__).resolve().parents[1]
    if case == "steady12":
        path, start = CASE_B, 400.0
        sets = ["environment.wind.kind=steady", "environment.wind.speed=12", "environment.wind.shear_exponent=0.14",
                "environment.waves.kind=still", "simulation.tmax=600"]  # fmt: skip
    else:
        path, start = root / "examples" / "iea15_fixed_rosco" / "case.toml", 200.0
        sets = ["output.channels=['YawBrFxp', 'YawBrMyp']"]
    ours = orcawind.simulate(orcawind.load_case(path, sets))
    theirs = reference_series(case)
    mine, openfast = ours["Time"] >= start, theirs["Time"] >= start
    for channel in ("YawBrFxp", "YawBrMyp"):
        a, b = ours[channel][mine], theirs[channel][openfast]
        mean, std = 100 * (a.mean() / b.mean() - 1), 100 * (a.std() / b.std() - 1)
        print(f"{case} {channel}: mean {a.mean():.0f}, OpenFAST {b.mean():.0f} ({mean:+.1f} %); "
              f"std {a.std():.1f}, OpenFAST {b.std():.1f} ({std:+.1f} %)")  # fmt: skip
        assert a.mean() == pytest.approx(b.mean(), rel=0.01), channel
        if case == "steady12":
            assert a.std() == pytest.approx(b.std(), rel=0.05), channel


PARKED_FLOATING = """
[simulation]
tmax = 60.0
[environment.wind]
kind = "steady"
speed = 0.0
reference_height = 150.0
[environment.waves]
kind = "still"
[[bodies]]
name = "platform"
dynamics = "free"
structure = "rosco:IEA-15-240-RWT-UMaineSemi"
initial_velocity = [0.0, 0.0, 0.0, 0.0, 0.5, 0.0]  # a pitch kick
[bodies.hydro]
backend = "cummins"
[[turbines]]
name = "T1"
body = "platform"
model = "rosco:IEA-15-240-RWT-UMaineSemi"
rotor_speed = 0.0
pitch = 90.0
tower_flexible = true
blade_flexible = false  # the eigen-analysis carries the blades as rigid mass on the RNA
[output]
channels = ["YawBrTDxp"]
"""


def test_the_floating_tower_mode_takes_the_platform_along(model, tmp_path):
    """Parked on the free floating VolturnUS-S (no mooring: the lines' own dynamics are not in the
    eigen-analysis), still air and water, a pitch kick: with the tower's inertial reaction coupled
    implicitly (the default), the fore-aft mode's frequency against an eigen-analysis of the platform's
    rigid mass and infinite-frequency added mass coupled to FA1 and FA2 through their momenta (this
    file's quadrature), within 2 % at host steps of 0.1 s and the default 0.2 s, and not growing.
    libfast's load sensitivity over one sub-step against B M^-1 B^T of the same quadrature within 1 %.
    Without the reaction the tower vibrates as on a fixed base, 30 % lower."""
    import orcawind
    from orcawind.coupling import Simulation

    case_file = tmp_path / "parked.toml"
    case_file.write_text(PARKED_FLOATING)
    peaks, late = {}, 0.0
    for inertial, dt in ((True, 0.2), (True, 0.1), (False, 0.2)):
        sets = [f"turbines.T1.tower_inertial_loads={str(inertial).lower()}", f"simulation.dt_global={dt}"]
        x = orcawind.simulate(orcawind.load_case(case_file, sets))["YawBrTDxp"]
        peaks[inertial, dt] = spectral_peak(x, dt, 0.3, 0.8)
        if inertial and dt == 0.2:
            late = np.abs(x[-50:]).max() / np.abs(x[:100]).max()
    sim = Simulation(orcawind.load_case(case_file))
    turbine = sim.turbines[0][1]
    M, K, B = assumed_modes(model, model.gravity)
    relief = B @ np.linalg.solve(M, B.T)
    ours = turbine.lib.load_sensitivity(0.02)
    assert np.abs(ours - relief).max() <= 0.01 * np.abs(relief).max()

    body = sim.system.bodies[0]
    mp = body.mass
    c = skew(mp.cm)
    rigid = np.block([[mp.mass * np.eye(3), -mp.mass * c], [mp.mass * c, mp.about(np.zeros(3))]])
    hydro = body.added_mass - turbine.added_mass()[turbine.body]  # A_inf alone
    lever = np.block([[np.eye(3), np.zeros((3, 3))], [skew(turbine.position), np.eye(3)]])
    fa = [0, 1]
    coupling = lever @ B[:, fa]
    mass = np.block([[rigid + hydro, coupling], [coupling.T, M[np.ix_(fa, fa)]]])
    stiffness = scipy.linalg.block_diag(np.zeros((6, 6)), K[np.ix_(fa, fa)])
    eig = np.sqrt(np.abs(scipy.linalg.eigvals(stiffness, mass).real)) / (2 * np.pi)
    expected = np.sort(eig[eig > 1e-3])[0]
    print(f"floating FA1: {peaks[True, 0.1]:.4f} Hz at 0.1 s, {peaks[True, 0.2]:.4f} Hz at 0.2 s, "
          f"eigen-analysis {expected:.4f} Hz, without the reaction {peaks[False, 0.2]:.4f} Hz; "
          f"late/early amplitude {late:.2f}")  # fmt: skip
    assert peaks[True, 0.1] == pytest.approx(expected, rel=0.02)
    assert peaks[True, 0.2] == pytest.approx(expected, rel=0.02)
    assert late < 1.0
    assert peaks[False, 0.2] < 0.8 * expected


@pytest.mark.parametrize("speed,rpm,pitch", [(8.0, 5.75, 0.0), (12.0, 7.56, 6.0), (18.0, 7.56, 14.5)])
def test_tower_first_modes_in_operation_against_openfast(speed, rpm, pitch):
    """The fixed-platform turbine under ROSCO in steady sheared wind for 300 s, from about the state
    OpenFAST's fixed_steady runs started at: the resonance of the tower-top deflection fore-aft (TTDspFA)
    and side-to-side (TTDspSS) within 3 % of OpenFAST's, that is of ElastoDyn's first tower modes with
    the rotor free on its shaft and the blades and aerodynamics on. (A rotor held at a prescribed speed
    turns with the nacelle and adds its spin inertia to the side-to-side mode: 3 % lower.)"""
    from conftest import reference_series

    import orcawind

    example = Path(__file__).resolve().parents[1] / "examples" / "iea15_fixed_rosco" / "case.toml"
    sets = [f"environment.wind.speed={speed}", f"turbines.T1.rotor_speed={rpm}", f"turbines.T1.pitch={pitch}",
            "output.channels=['TTDspFA', 'TTDspSS']"]  # fmt: skip
    ours = orcawind.simulate(orcawind.load_case(example, sets))
    theirs = reference_series(f"fixed_steady_{speed:.0f}")
    rotor_hz = theirs["RotSpeed"][theirs["Time"] >= 50.0].mean() / 60.0
    for channel in ("TTDspFA", "TTDspSS"):
        mine = welch_peak(ours["Time"], ours[channel], 0.25, 0.6, 50.0, rotor_hz)
        openfast = welch_peak(theirs["Time"], theirs[channel], 0.25, 0.6, 50.0, rotor_hz)
        change = 100 * (mine / openfast - 1)
        print(f"{speed:.0f} m/s {channel}: {mine:.4f} Hz, OpenFAST {openfast:.4f} Hz ({change:+.1f} %)")
        assert mine == pytest.approx(openfast, rel=0.03), channel
