"""The flexible blades in libfast (ElastoDyn's flap 1, flap 2 and edge 1 modes per blade) against
independent references: natural frequencies parked and at rated speed (a finite-element beam of the
same distributed data, with the centrifugal tension; the IEA 15 MW documentation; ElastoDyn's, rung
in OpenFAST's parked pitch decay), the steady
deflection and root moment at rated wind (OpenFAST's fixed_steady_12), bit-identity with the DOFs off,
and the model reader's refusal of malformed blade data."""

from __future__ import annotations

import copy
import json
import re

import numpy as np
import pytest
import scipy.linalg
from conftest import REFERENCE, ROOT, moving_base_run, spectral_peak, welch_peak

from orcawind.errors import LibfastError
from orcawind.libfast import Turbine

RATED_RPM = 7.56
# Gaertner et al. (2020), "Definition of the IEA 15-Megawatt Offshore Reference Wind Turbine",
# NREL/TP-5000-75698, Table 2.1: the isolated blade's first flapwise natural frequency (Hz).
DOCUMENTED_FLAP1 = 0.555


def beam_frequencies(m, rpm: float, elements: int = 80) -> np.ndarray:
    """Lowest four bending frequencies (Hz) of the blade as a clamped, twisted Euler-Bernoulli beam of
    Hermite elements bending in two planes (EI tensor turned by the structural twist), spinning at
    `rpm` in a plane without cone or pitch: geometric stiffness of the centrifugal tension and the
    in-plane spin softening. The deck's distributed data, not its mode shapes."""
    st, length = m.blade_stations, m.tip_radius - m.hub_radius
    s = np.linspace(0.0, length, elements + 1)
    ds, x = np.diff(s), 0.5 * (s[1:] + s[:-1]) / length
    mu, ei_flap, ei_edge = (np.interp(x, st[:, 0], st[:, i]) for i in (2, 3, 4))
    twist = np.radians(np.interp(x, st[:, 0], st[:, 1]))
    spin = rpm * np.pi / 30.0
    radius = m.hub_radius + x * length
    first = mu * ds * radius
    tension = spin**2 * (np.cumsum(first[::-1])[::-1] - 0.5 * first)
    n = 4 * (elements + 1)
    K, M = np.zeros((n, n)), np.zeros((n, n))
    for e in range(elements):
        h = ds[e]
        kb = np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h**2, -6 * h, 2 * h**2],
                       [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h**2, -6 * h, 4 * h**2]]) / h**3  # fmt: skip
        kg = np.array([[36, 3 * h, -36, 3 * h], [3 * h, 4 * h**2, -3 * h, -(h**2)],
                       [-36, -3 * h, 36, -3 * h], [3 * h, -(h**2), -3 * h, 4 * h**2]]) / (30 * h)  # fmt: skip
        mb = h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h**2, 13 * h, -3 * h**2],
                                 [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h**2, -22 * h, 4 * h**2]])  # fmt: skip
        flap = np.array([np.cos(twist[e]), -np.sin(twist[e])])
        edge = np.array([np.sin(twist[e]), np.cos(twist[e])])
        stiffness = ei_flap[e] * np.outer(flap, flap) + ei_edge[e] * np.outer(edge, edge)
        planes = ([4 * e, 4 * e + 1, 4 * e + 4, 4 * e + 5], [4 * e + 2, 4 * e + 3, 4 * e + 6, 4 * e + 7])
        for a in range(2):
            for b in range(2):
                block = np.ix_(planes[a], planes[b])
                K[block] += stiffness[a, b] * kb
                if a == b:
                    K[block] += tension[e] * kg - (spin**2 * mu[e] * mb if a == 1 else 0.0)
                    M[block] += mu[e] * mb
    free = slice(4, n)
    w = np.sqrt(np.sort(scipy.linalg.eigvals(K[free, free], M[free, free]).real))
    return w[:4] / (2 * np.pi)


def free_vibration(model, rpm: float, seconds: float = 100.0, dt: float = 0.005):
    """libfast's blades, undamped, in vacuum (air density 1e-9) and without gravity or cone, blade 1
    horizontal at the start, the rotor at `rpm`: a short pulse of the base acceleration in every
    direction excites them. Returns OoPDefl1 and IPDefl1 every 0.05 s."""
    m = copy.deepcopy(model)
    m.blade_dof, m.blade_damping = (True, True, True), (0.0, 0.0, 0.0)
    m.gravity, m.air_density, m.precone_deg, m.time_step = 0.0, 1e-9, 0.0, dt
    t = Turbine(m.to_text())
    t.kinematics[2] = 15.0
    t.set_wind_steady(0.0, 150.0, 0.0)
    t.set_rotor_speed(rpm * np.pi / 30.0)
    t.set_blade_pitch([0.0] * 3)
    t.set_azimuth(np.pi / 2)
    t.start(0.0)
    step, out = 0.05, []
    for i in range(1, int(round(seconds / step)) + 1):
        time = i * step
        t.kinematics[18:21] = 0.5 * np.sin(np.pi * time / 0.2) ** 2 if time <= 0.2 else 0.0
        t.step(time)
        out.append((t.output("OoPDefl1"), t.output("IPDefl1")))
    return np.array(out), step


def test_natural_frequencies(iea_model):
    """First flap and first edge frequencies, parked (0 rpm) and at rated speed (7.56 rpm), of one
    blade clamped to a hub spinning at constant speed: libfast's free vibration against the
    finite-element beam of the same data within 3 %, the centrifugal stiffening of the first flap
    mode (its frequency ratio rated / parked, +4.5 %) within 1 %, and the parked first flap frequency
    against the IEA 15 MW documentation (0.555 Hz) within 3 %.

    Why not the OpenFAST linearizations of the rosco wheel: the 240 files of
    IEA-15-240-RWT-UMaineSemi/linearizations (20 wind speeds from 5 to 24 m/s, all rotating, 12
    azimuths each) hold no blade states, only platform surge, heave and pitch, tower fore-aft 1 and the
    generator (with the AeroDyn/HydroDyn states), so their A matrices have no blade mode to compare.
    A full-turbine linearization would also couple the blades into collective and cyclic rotor modes;
    what is compared here is the isolated blade's mode on a hub spinning at a constant speed. The
    documented first edge frequency (0.642 Hz) comes from the full structural model; the ElastoDyn
    blade file's own EdgStff and BMassDen give 0.73 Hz in the beam, so the edge mode is checked against
    the beam only."""
    rated_beam, parked_beam = beam_frequencies(iea_model, RATED_RPM), beam_frequencies(iea_model, 0.0)
    ours = {}
    for rpm in (0.0, RATED_RPM):
        xy, step = free_vibration(iea_model, rpm)
        ours[rpm] = (spectral_peak(xy[:, 0], step, 0.3, 1.0), spectral_peak(xy[:, 1], step, 0.6, 1.0))
    print(f"libfast flap 1, edge 1 (Hz): parked {np.round(ours[0.0], 4)}, rated {np.round(ours[RATED_RPM], 4)}; "
          f"beam: parked {parked_beam[:2].round(4)}, rated {rated_beam[:2].round(4)}")  # fmt: skip
    for rpm, beam in ((0.0, parked_beam), (RATED_RPM, rated_beam)):
        flap, edge = ours[rpm]
        assert flap == pytest.approx(beam[0], rel=0.03), f"flap 1 at {rpm} rpm"
        assert edge == pytest.approx(beam[1], rel=0.03), f"edge 1 at {rpm} rpm"
    stiffening = ours[RATED_RPM][0] / ours[0.0][0]
    assert stiffening == pytest.approx(rated_beam[0] / parked_beam[0], rel=0.01)
    assert stiffening > 1.03
    assert ours[0.0][0] == pytest.approx(DOCUMENTED_FLAP1, rel=0.03)


def fixed_case(tmp_path, blades: bool) -> str:
    """examples/iea15_fixed_steady (rated 12 m/s, 7.56 rpm, 6.33 deg prescribed) for 80 s with the tower
    flexible, the blade channels recorded."""
    text = (ROOT / "examples" / "iea15_fixed_steady" / "case.toml").read_text()
    text = text.replace("tmax = 60.0", "tmax = 80.0")
    text = re.sub(r"channels = \[", 'channels = ["OoPDefl1", "IPDefl1", "RootMyc1", "TTDspFA", ', text)
    path = tmp_path / f"fixed_{blades}.toml"
    path.write_text(text)
    return str(path)


def test_static_deflection_rated(tmp_path):
    """Fixed platform, steady 12 m/s: the mean OoPDefl1, RootMyc1 and the tower-top deflection under the
    rated thrust (TTDspFA) over the last 40 s against OpenFAST's fixed_steady_12 (t >= 200 s) within 5 %,
    and the mean IPDefl1 (the in-plane deflection of the aerodynamic torque, about -1.2 m) within 10 %."""
    import orcawind

    stats = json.loads((REFERENCE / "summary.json").read_text())["fixed_steady_12"]["stats"]
    case = orcawind.load_case(fixed_case(tmp_path, True), ["turbines.T1.blade_flexible=true",
                                                           "turbines.T1.tower_flexible=true"])  # fmt: skip
    r = orcawind.simulate(case)
    late = r["Time"] >= 40.0
    for name, tolerance in (("OoPDefl1", 0.05), ("RootMyc1", 0.05), ("TTDspFA", 0.05), ("IPDefl1", 0.10)):
        ours, expected = float(np.mean(r[name][late])), stats[name]["mean"]
        print(f"{name}: libfast {ours:.3f}, OpenFAST {expected:.3f} ({100 * (ours / expected - 1):+.1f} %)")
        assert ours == pytest.approx(expected, rel=tolerance), name


def test_newmark_converges_with_the_sub_step(tmp_path):
    """The fixed rated case at dt_turbine 0.01 and 0.05 s: the blade coordinates (implicit, with the
    aerodynamic forces of the previous sub-step) give the same mean and standard deviation of OoPDefl1
    within 1 % and 2 %, and nothing grows (the largest deflection within 2 %)."""
    import orcawind

    path = fixed_case(tmp_path, True)
    runs = []
    for dt in (0.01, 0.05):
        sets = ["turbines.T1.blade_flexible=true", "turbines.T1.tower_flexible=true", f"simulation.dt_turbine={dt}"]
        r = orcawind.simulate(orcawind.load_case(path, sets))
        late = r["Time"] >= 40.0
        runs.append((np.mean(r["OoPDefl1"][late]), np.std(r["OoPDefl1"][late]), np.max(np.abs(r["OoPDefl1"]))))
    print("OoPDefl1 mean, std, max at dt 0.01 / 0.05 s:", np.round(runs, 4))
    for fine, coarse, tolerance in zip(runs[0], runs[1], (0.01, 0.02, 0.02)):
        assert coarse == pytest.approx(fine, rel=tolerance)


def test_steady12_floating():
    """examples/iea15_volturnus_steady12 (floating, steady 12 m/s, still water, 600 s from the deck's initial
    state, tower and blades flexible) against OpenFAST's steady12: the means over t >= 400 s of TwrBsMyt,
    RtAeroFxh and PtfmPitch within 3 %, OoPDefl1 within 5 % (the coupled issue's targets), IPDefl1 within
    10 %; the standard deviations of RtAeroFxh and RtAeroMxh within 3 % (the unsteady-aerodynamics issue's
    target; measured -1.9 % and -2.4 %: mostly the start-up's surge oscillation still decaying, whose
    damping the radiation memory's low-frequency part sets, and the once-per-blade-passage ripple)."""
    import orcawind

    stats = json.loads((REFERENCE / "summary.json").read_text())["steady12"]["stats"]
    r = orcawind.simulate(orcawind.load_case(ROOT / "examples" / "iea15_volturnus_steady12" / "case.toml"))
    late = r["Time"] >= 400.0
    targets = (("TwrBsMyt", 0.03), ("RtAeroFxh", 0.03), ("PtfmPitch", 0.03), ("OoPDefl1", 0.05), ("IPDefl1", 0.10))
    for name, tolerance in targets:
        ours, expected = float(np.mean(r[name][late])), stats[name]["mean"]
        print(f"steady12 {name}: libfast {ours:.4g}, OpenFAST {expected:.4g} ({100 * (ours / expected - 1):+.1f} %)")
        assert ours == pytest.approx(expected, rel=tolerance), name
    for name in ("RtAeroFxh", "RtAeroMxh"):
        ours, expected = float(np.std(r[name][late])), stats[name]["std"]
        print(f"steady12 {name} std: {ours:.4g}, OpenFAST {expected:.4g} ({100 * (ours / expected - 1):+.1f} %)")
        assert ours == pytest.approx(expected, rel=0.03), name


def test_dofs_off_bit_identical(iea_model):
    """With every blade DOF off the loads and the channels up to the blade ones are bit-identical to a
    model without any blade structure data, under a moving base and with the tower flexible (the blade
    channels differ: without the data RootM*c1 lack the blade's gravity and inertia)."""
    bare = copy.deepcopy(iea_model)
    bare.blade_stations = np.zeros((0, 5))
    runs = []
    for m in (iea_model, bare):
        m.time_step = 0.02
        m.tower_dof = m.deck_tower_dof
        loads, outputs, channels = moving_base_run(m)
        n = channels.index("OoPDefl1")
        runs.append(np.hstack([loads, outputs[:, : n + 4]]))
    assert np.array_equal(runs[0], runs[1])
    assert np.all(runs[0][:, 6 + n : 6 + n + 4] == 0.0)  # OoPDefl1, IPDefl1, TipDxc1, TipDyc1


@pytest.mark.parametrize(
    "change, expected",
    [
        (lambda t: t.replace("blade_flap_dof1 1", "blade_flap_dof1 2"), "blade_flap_dof1: expected 0 or 1"),
        (lambda t: re.sub(r"(blade_stations \d+\n#[^\n]*\n)(\S+ \S+ \S+) \S+", r"\1\2 -1.0", t), "stiffnesses > 0"),
        (lambda t: re.sub(r"blade_flap_mode1 \S+", "blade_flap_mode1 0.5", t), "add up to 1"),
        (lambda t: t.replace("blade_damping 0.48", "blade_damping nan"), "expected a finite number"),
        (lambda t: re.sub(r"blade_stations (\d+)", lambda g: f"blade_stations {int(g[1]) + 1}", t), "blade station"),
    ],
)
def test_malformed_blade_data_is_refused_with_the_line(iea_model, change, expected):
    """The model reader names the line and what it expected for bad blade keys and tables."""
    iea_model.blade_dof = (True, True, True)
    text = change(iea_model.to_text())
    with pytest.raises(LibfastError, match=r"line \d+: .*" + re.escape(expected)):
        Turbine(text)


def test_parked_blade_modes_against_openfast_decay():
    """OpenFAST's pitch decay (parked, feathered at 90 deg, still air and water, the platform released
    from 5 deg pitch) rings the blades; feathered, the flap mode moves them in the rotor plane (IPDefl1)
    and the edge mode out of it (OoPDefl1). The same decay here, blades and tower flexible: the largest
    spectral peaks of IPDefl1 (0.5-0.65 Hz) and OoPDefl1 (0.6-0.95 Hz) within 3 % of OpenFAST's, that
    is of ElastoDyn's first flap and edge modes at 0 rpm from the same blade file. (Its edge peak, 0.725
    Hz, confirms the file's edge stiffness; the 0.642 Hz of the IEA report belongs to another model.)"""
    from conftest import reference_series

    import orcawind

    case = orcawind.load_case(
        ROOT / "examples" / "volturnus_decay" / "parked.toml",
        ["bodies.platform.initial=[0, 0, 0, 0, 5.0, 0]", 'output.channels=["OoPDefl1", "IPDefl1", "PtfmPitch"]'],
    )
    ours = orcawind.simulate(case)
    theirs = reference_series("decay_pitch")

    # IPDefl1's band starts above the floating tower modes' 0.45 Hz, which the blades' coupling to the tower
    # top shows in it (OpenFAST's too).
    for channel, mode, lo, hi in (("IPDefl1", "flap 1", 0.5, 0.65), ("OoPDefl1", "edge 1", 0.6, 0.95)):
        mine, openfast = (welch_peak(r["Time"], r[channel], lo, hi) for r in (ours, theirs))
        print(f"{mode} parked: {mine:.4f} Hz, OpenFAST {openfast:.4f} Hz ({100 * (mine / openfast - 1):+.1f} %)")
        assert mine == pytest.approx(openfast, rel=0.03), mode
