"""The tower, the blades and the rotor's spin solved as one structure (libfast's structure.hpp), against
ElastoDyn, which solves all its degrees of freedom together, through OpenFAST's fixed-platform runs
(../shared/reference/openfast, fixed_steady_8/12/18): the turbine under ROSCO in steady sheared wind for
300 s from about OpenFAST's start, compared over 200-300 s.

Each figure here moved by far more than its tolerance when the coupling went in: solved apart, with the
blades' elastic reaction left out of the tower top and the rotor's speed integrated as absolute, the
side-to-side tower response was 17-29 % low, the once-per-blade-passage (3P) part of RotSpeed 37 % high
to 69 % low, and the edgewise vibration up to 23 times OpenFAST's in power."""

from pathlib import Path

import numpy as np
import pytest
from conftest import reference_series
from scipy.signal import welch

import orcawind
from orcawind.case import load_case

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "iea15_fixed_rosco" / "case.toml"
START = {8: (5.75, 0.0), 12: (7.56, 6.0), 18: (7.56, 14.5)}  # rpm, deg: where OpenFAST's runs start
CHANNELS = ["TwrBsMxt", "TTDspSS", "RotSpeed", "Azimuth", "IPDefl1"]
AFTER = 200.0


@pytest.fixture(scope="module", params=sorted(START), ids=lambda v: f"{v} m/s")
def runs(request):
    speed = request.param
    rpm, pitch = START[speed]
    sets = [f"environment.wind.speed={speed}", f"turbines.T1.rotor_speed={rpm}", f"turbines.T1.pitch={pitch}",
            f"output.channels={CHANNELS!r}"]  # fmt: skip
    ours = orcawind.simulate(load_case(EXAMPLE, sets))
    return speed, {c: ours[c] for c in ["Time", *CHANNELS]}, reference_series(f"fixed_steady_{speed}")


def late(series: dict, name: str) -> np.ndarray:
    return series[name][series["Time"] >= AFTER]


def locked_amplitude(series: dict, name: str, harmonic: int) -> float:
    """The amplitude of the part of a channel locked to the rotor's azimuth at `harmonic` per revolution."""
    azimuth, x = np.radians(late(series, "Azimuth")), late(series, name)
    return 2.0 * abs(np.mean((x - x.mean()) * np.exp(-1j * harmonic * azimuth)))


def band_power(series: dict, name: str, lo: float, hi: float) -> float:
    t, x = late(series, "Time"), late(series, name)
    f, p = welch(x - x.mean(), fs=1.0 / (t[1] - t[0]), nperseg=len(t) // 2)
    band = (f >= lo) & (f <= hi)
    return float(p[band].sum() * (f[1] - f[0]))


def test_side_to_side_response_against_openfast(runs):
    """The tower's side-to-side motion in operation is driven through the rotor: the blades' in-plane
    (edgewise) loads at the hub, which on a free rotor reach the nacelle only through the blades' elastic
    reaction and the generator. TwrBsMxt and TTDspSS standard deviations within 15 % of OpenFAST's
    (measured: -6, -7 and -13 % at 8, 12 and 18 m/s for both; -4, -1 and -11 % when the controller's nacelle
    acceleration also holds the tower top's turn, as ElastoDyn's does: docs/turbine-model.md)."""
    speed, ours, theirs = runs
    for name in ("TwrBsMxt", "TTDspSS"):
        mine, openfast = late(ours, name).std(), late(theirs, name).std()
        print(f"{speed} m/s {name} std: {mine:.5g}, OpenFAST {openfast:.5g} ({100 * (mine / openfast - 1):+.1f} %)")
        assert mine == pytest.approx(openfast, rel=0.15), name


def test_rotor_speed_is_measured_on_the_nacelle_as_openfast(runs):
    """RotSpeed (and the generator speed the controller reads) is the rotor's speed relative to the nacelle,
    as ElastoDyn's: it holds the nacelle's roll with the tower's side-to-side slope, which is most of its 3P
    part. That part within 15 % of OpenFAST's (measured: +8, -8 and -11 %)."""
    speed, ours, theirs = runs
    mine, openfast = locked_amplitude(ours, "RotSpeed", 3), locked_amplitude(theirs, "RotSpeed", 3)
    print(
        f"{speed} m/s RotSpeed 3P: {mine:.5f} rpm, OpenFAST {openfast:.5f} rpm ({100 * (mine / openfast - 1):+.1f} %)"
    )
    assert mine == pytest.approx(openfast, rel=0.15)


def test_edgewise_vibration_against_openfast(runs):
    """The blades' first edgewise mode in operation: coupled with the rotor's spin (the collective motion
    turns the hub) and with the tower top, and damped by the aerodynamics. The power of IPDefl1 in
    0.6-0.9 Hz within a factor 1.5 of OpenFAST's (measured: 0.73, 1.09 and 1.07 times)."""
    speed, ours, theirs = runs
    mine, openfast = band_power(ours, "IPDefl1", 0.6, 0.9), band_power(theirs, "IPDefl1", 0.6, 0.9)
    print(f"{speed} m/s IPDefl1 power in 0.6-0.9 Hz: {mine:.3g}, OpenFAST {openfast:.3g} m^2 ({mine / openfast:.2f} x)")
    assert 1 / 1.5 < mine / openfast < 1.5
