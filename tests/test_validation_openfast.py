"""The rigid rotor against OpenFAST's fixed-platform steady runs (../shared/reference/openfast).

Rotor speed and pitch are prescribed at OpenFAST's own mean operating point (no controller yet);
the aerodynamic loads are then compared. OpenFAST's blades are flexible (OoPDefl1 about 10 m at
8-12 m/s) and its AeroDyn adds tower potential flow, so a rigid BEM rotor agrees to a few percent.
"""

import functools
import json
import tempfile
from pathlib import Path

import numpy as np
import pytest
from casebuild import rotor_case, run_case
from conftest import REFERENCE, reference_series


@pytest.fixture(scope="module")
def summary():
    return json.loads((REFERENCE / "summary.json").read_text())


@pytest.mark.parametrize("speed", [8, 12, 18])
def test_fixed_steady_rotor_loads(tmp_path, summary, speed):
    ref = summary[f"fixed_steady_{speed}"]["stats"]
    case = rotor_case(
        float(speed),
        rpm=ref["RotSpeed"]["mean"],
        pitch=ref["BldPitch1"]["mean"],
        tmax=20.0,
        wind_extra="shear_exponent = 0.14",
    )
    ours = run_case(tmp_path, case)
    last = slice(-50, None)  # the last 10 s: about one rotor revolution
    for name, theirs, tolerance in (
        ("RtAeroFxh", "RtFldFxh", 0.03),
        ("RtAeroMxh", "RtFldMxh", 0.03),
        ("RtAeroPwr", "RtFldPwr", 0.03),
        # AeroDyn's rotor average includes the tower's influence on the wind, which slows it by 0.4 %
        # here: without it RtVAvgxh was that much high
        ("RtVAvgxh", "RtVAvgxh", 0.002),
    ):
        value = ours[name][last].mean()
        assert abs(value / ref[theirs]["mean"] - 1.0) < tolerance, (name, value, ref[theirs]["mean"])


def harmonic(azimuth_deg: np.ndarray, signal: np.ndarray, n: int = 1) -> complex:
    """The azimuth-locked n-per-revolution part of a signal, as c + i s of c cos(n psi) + s sin(n psi)."""
    psi = n * np.radians(azimuth_deg)
    basis = np.column_stack([np.ones_like(psi), np.cos(psi), np.sin(psi)])
    mean, c, s = np.linalg.lstsq(basis, signal, rcond=None)[0]
    return complex(c, s)


@functools.cache
def flexible_fixed_run(speed: int) -> dict[str, np.ndarray]:
    """The flexible turbine on the fixed platform at OpenFAST's fixed_steady operating point, 100 s."""
    ref = json.loads((REFERENCE / "summary.json").read_text())[f"fixed_steady_{speed}"]["stats"]
    case = rotor_case(
        float(speed),
        rpm=ref["RotSpeed"]["mean"],
        pitch=ref["BldPitch1"]["mean"],
        tmax=100.0,
        wind_extra="shear_exponent = 0.14",
        tower_flexible=True,
        blade_flexible=True,
    )
    with tempfile.TemporaryDirectory() as folder:
        return dict(run_case(Path(folder), case).channels)


@pytest.mark.parametrize("speed", [8, 12, 18])
def test_once_per_revolution_flap_moment(speed):
    """The flexible turbine on the fixed platform in sheared wind: the once-per-revolution part of blade 1's
    flap moment at the root (RootMyc1), from the shear, the tilted shaft's skewed inflow, the tower's
    potential flow and gravity, against OpenFAST's fixed_steady runs (t >= 200 s): amplitude within 5 %
    and phase within 5 deg. DBEMT filters each element's induction over a revolution, so where the
    skewed-wake correction is applied (to the filtered induction, as AeroDyn) shows here: on the
    quasi-steady induction, before the filter, the amplitude was 27 % high at 8 m/s and 10 % at 12 m/s."""
    ours = flexible_fixed_run(speed)
    late = ours["Time"] >= 40.0  # the start-up's blade vibration damped out
    mine = harmonic(ours["Azimuth"][late], ours["RootMyc1"][late])
    openfast = reference_series(f"fixed_steady_{speed}")
    window = openfast["Time"] >= 200.0
    theirs = harmonic(openfast["Azimuth"][window], openfast["RootMyc1"][window])
    ratio, phase = abs(mine) / abs(theirs), np.degrees(np.angle(mine / theirs))
    print(
        f"{speed} m/s: 1P RootMyc1 {abs(mine):.0f} kN m, OpenFAST {abs(theirs):.0f} ({100 * (ratio - 1):+.1f} %), "
        f"phase {phase:+.1f} deg"
    )
    assert ratio == pytest.approx(1.0, abs=0.05)
    assert abs(phase) < 5.0


@pytest.mark.parametrize("speed", [8, 12, 18])
def test_the_thrust_dips_as_each_blade_passes_the_tower(speed):
    """The flexible turbine on the fixed platform: the three-per-revolution part of the rotor thrust,
    mostly the dip as each blade passes in front of the tower, against OpenFAST's fixed_steady runs
    (t >= 200 s): amplitude within 10 % and phase within 8 deg (of the 3P cycle). Measured: 0.97, 0.95 and
    0.93 of OpenFAST's, -4, +2 and +5 deg. With the dynamic-stall filter of the angle of attack at 20 Hz
    (filtCutOff read as the airfoil files' comment says, not as AeroDyn v3+ reads it) the part was 0.86
    at 12 m/s and the dip came 7 deg of azimuth early."""
    ours = flexible_fixed_run(speed)
    late = ours["Time"] >= 40.0
    openfast = reference_series(f"fixed_steady_{speed}")
    window = openfast["Time"] >= 200.0
    mine = harmonic(ours["Azimuth"][late], ours["RtAeroFxh"][late], 3)
    theirs = harmonic(openfast["Azimuth"][window], openfast["RtFldFxh"][window], 3)
    ratio, phase = abs(mine) / abs(theirs), np.degrees(np.angle(mine / theirs))
    print(f"{speed} m/s: 3P RtAeroFxh {abs(mine):.0f} N, OpenFAST {abs(theirs):.0f} ({100 * (ratio - 1):+.1f} %), "
          f"phase {phase:+.1f} deg")  # fmt: skip
    assert ratio == pytest.approx(1.0, abs=0.10)
    assert abs(phase) < 8.0


@pytest.mark.parametrize("speed", [8, 12, 18])
def test_the_rotor_averaged_wind_sees_the_tower(speed):
    """AeroDyn averages the inflow over the rotor (RtVAvgxh, and from it DBEMT's tau1 and the skew angle)
    with the tower's potential flow in it: a dip each time a blade passes the tower. Its three-per-
    revolution part against OpenFAST's fixed_steady runs within 10 % (the blades' deflection sets how
    close they pass), its mean within 0.2 %. Averaging the undisturbed wind instead gave a 3P part a
    quarter of OpenFAST's."""
    ours = flexible_fixed_run(speed)
    late = ours["Time"] >= 40.0
    openfast = reference_series(f"fixed_steady_{speed}")
    window = openfast["Time"] >= 200.0
    mine, theirs = (
        abs(harmonic(r["Azimuth"][keep], r["RtVAvgxh"][keep], 3)) for r, keep in ((ours, late), (openfast, window))
    )
    mean, expected = ours["RtVAvgxh"][late].mean(), openfast["RtVAvgxh"][window].mean()
    print(f"{speed} m/s: 3P RtVAvgxh {mine:.4f} m/s, OpenFAST {theirs:.4f}; mean {mean:.4f}, OpenFAST {expected:.4f}")
    assert mine == pytest.approx(theirs, rel=0.10)
    assert mean == pytest.approx(expected, rel=0.002)


def revolutions_mean(time: np.ndarray, signal: np.ndarray, start: float, rpm: float) -> float:
    """The mean over the whole revolutions from `start`: a partial turn would leave in a share of the
    blade's once-per-revolution gravity and shear loads."""
    period = 60.0 / rpm
    turns = int((time[-1] - start) / period)
    keep = (time >= start) & (time < start + turns * period - 1e-9)
    return float(signal[keep].mean())


@pytest.mark.parametrize(("speed", "deflection_tolerance"), [(8, 0.015), (12, 0.015), (18, 0.03)])
def test_flexible_rotor_at_openfast_operating_point(summary, speed, deflection_tolerance):
    """The flexible turbine on the fixed platform at OpenFAST's own rotor speed and pitch: mean thrust
    within 1 % and aerodynamic power within 1.5 % of OpenFAST's fixed_steady runs, the mean flap and
    in-plane tip deflections (OoPDefl1, IPDefl1) within 1.5 % at 8 and 12 m/s, 3 % at 18 m/s, where the
    tip carries little load. Means over whole revolutions. Three parts of AeroDyn's and ElastoDyn's
    models decide these figures, each within this test's tolerances: AeroDyn holds the induction at
    a = 1, a' = 0 at the tip node (an ordinary momentum balance there gave 1.9 % more thrust and 9 %
    more flap deflection at 18 m/s), and the aerodynamic force along the bent blade softens it in
    ElastoDyn's partial velocities (without it the flap deflection was 1.9 % short at 8 m/s)."""
    ref = summary[f"fixed_steady_{speed}"]["stats"]
    rpm = ref["RotSpeed"]["mean"]
    ours, openfast = flexible_fixed_run(speed), reference_series(f"fixed_steady_{speed}")
    for name, theirs, tolerance in (
        ("RtAeroFxh", "RtFldFxh", 0.01),
        ("RtAeroPwr", "RtFldPwr", 0.015),
        ("OoPDefl1", "OoPDefl1", deflection_tolerance),
        ("IPDefl1", "IPDefl1", 2 * deflection_tolerance),
    ):
        mine = revolutions_mean(ours["Time"], ours[name], 40.0, rpm)
        expected = revolutions_mean(openfast["Time"], openfast[theirs], 200.0, rpm)
        print(f"{speed} m/s {name}: {mine:.5g}, OpenFAST {expected:.5g} ({100 * (mine / expected - 1):+.2f} %)")
        assert mine == pytest.approx(expected, rel=tolerance), name
