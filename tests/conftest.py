import copy
import csv
import gzip
import os
import tempfile
from pathlib import Path

# numpy's BLAS on one thread, as the benchmarks and validation/report.py run it: the coupled runs here are
# then the report's own (on more threads each is a neighbouring run: docs/validation.md, "How much the
# statistics move"), and pytest's workers do not share a core with idle BLAS threads.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from orcawind.io.data import rosco_deck  # noqa: E402
from orcawind.io.openfast import read_turbine_model  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT.parent / "shared" / "reference" / "openfast"
DECK = "IEA-15-240-RWT-UMaineSemi"


def reference_series(name: str) -> dict[str, np.ndarray]:
    """An OpenFAST reference time series: gzip'd CSV, a line of names, a line of units, then rows."""
    with gzip.open(REFERENCE / f"{name}.csv.gz", "rt") as f:
        rows = csv.reader(f)
        names = next(rows)
        next(rows)
        data = np.array([[float(x) for x in row] for row in rows])
    return {n: data[:, i] for i, n in enumerate(names)}


def pytest_xdist_auto_num_workers(config) -> int:
    """`-n auto`: a worker per core the process may use, at most 4 (a worker's coupled runs take up to
    ~1 GB, and beyond 4 the longest test files set the wall time anyway)."""
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    return max(1, min(4, cores))


# Generated inputs (Kaimal boxes) go to a cache of the test session's own, inherited by subprocesses.
os.environ["ORCAWIND_CACHE"] = tempfile.mkdtemp(prefix="orcawind-test-cache-")


@pytest.fixture(scope="session")
def _iea_model():
    return read_turbine_model(rosco_deck(DECK))


@pytest.fixture
def iea_model(_iea_model):
    """A fresh copy of the IEA 15 MW turbine model read from the rosco wheel's deck."""
    return copy.deepcopy(_iea_model)


def fixed_kinematics(turbine, base_height: float) -> None:
    turbine.kinematics[:] = 0.0
    turbine.kinematics[2] = base_height
    turbine.kinematics[3:12] = np.eye(3).ravel()


def spectral_peak(signal, dt: float, lo: float, hi: float) -> float:
    """The frequency of a signal's largest spectral peak between lo and hi (Hz), zero-padded 32 times."""
    s = signal - signal.mean()
    n = len(s)
    f = np.fft.rfftfreq(32 * n, dt)
    amp = np.abs(np.fft.rfft(s * np.hanning(n), 32 * n))
    band = (f > lo) & (f < hi)
    return f[band][np.argmax(amp[band])]


def welch_peak(time, signal, lo: float, hi: float, after: float = 0.0, harmonics_of: float = 0.0) -> float:
    """The frequency of a signal's largest Welch peak (102.4 s windows, 8x padded) between lo and hi (Hz),
    from `after` s on; with harmonics_of, at least 0.02 Hz from every harmonic of that frequency (a
    rotor's: forced, not resonant), which is beyond the main lobe (2 / 102.4 s) of its Hann window."""
    from scipy.signal import welch

    late = time >= after
    dt = time[1] - time[0]
    x = signal[late] - signal[late].mean()
    f, power = welch(x, fs=1.0 / dt, nperseg=round(102.4 / dt), nfft=round(819.2 / dt))
    keep = (f > lo) & (f < hi)
    for k in range(1, 20 if harmonics_of > 0.0 else 1):
        keep &= np.abs(f - k * harmonics_of) > 0.02
    return float(f[keep][np.argmax(power[keep])])


def moving_base_run(model) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """10 s of the turbine at 7 rpm in 11 m/s sheared wind on a base surging (0.3 m/s) and pitching
    (0.05 rad) sinusoidally: its loads and output channels every 0.1 s, and the channels' names."""
    from orcawind.libfast import Turbine

    t = Turbine(model.to_text())
    t.set_wind_steady(11.0, 150.0, 0.14)
    t.set_rotor_speed(7.0 * np.pi / 30)
    t.set_blade_pitch([0.02] * 3)
    k = t.kinematics
    k[2] = 15.0
    t.start(0.0)
    loads, outputs = [], []
    for i in range(1, 101):
        time = 0.1 * i
        c, s = np.cos(0.05 * np.sin(time)), np.sin(0.05 * np.sin(time))
        k[3:12] = [c, 0, s, 0, 1, 0, -s, 0, c]
        k[16], k[22] = 0.05 * np.cos(time), -0.05 * np.sin(time)
        k[12], k[18] = 0.3 * np.cos(time), -0.3 * np.sin(time)
        t.step(time)
        loads.append(t.loads.copy())
        outputs.append(t.outputs.copy())
    return np.array(loads), np.array(outputs), t.channels
