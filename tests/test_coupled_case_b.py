"""The coupled IEA 15 MW on the VolturnUS-S against OpenFAST in the paper's Case B conditions, with the
reference's own wind box and wave record (caseB_dev, 1200 s): free platform (Cummins hydrodynamics,
full QTF), the deck's mooring (lumped lines), ROSCO, the turbine sub-stepping at 0.01 s (the
reference's DT) inside the host's 0.2 s steps. Statistics over t >= 200 s (the reference's second window)."""

import json

import numpy as np
from conftest import REFERENCE, ROOT, reference_series

import orcawind

CASE = ROOT / "validation" / "openfast_case_b.toml"  # the reference's wind box and wave record

# channel: (tolerance on the mean, on the standard deviation; relative). The targets are 3 %
# (docs/validation.md marks every miss). Here a standard deviation is held to 4 % (RotSpeed's to 5 %,
# the thrust's to its own issue's 3 %):
# a perturbation at the rounding parts this run from its neighbours after a few hundred seconds
# (ROSCO's switching), and the neighbours' standard deviations differ by up to 2.5 % (docs/
# validation.md, "How much the statistics move"): another compiler or BLAS is another neighbour. Here
# (numpy's BLAS on one thread, tests/conftest.py) it is the report's own run: RotSpeed's std -3.5 %.
CHECKS = {
    "RotSpeed": (0.01, 0.05),
    "GenPwr": (0.02, 0.04),
    "RtAeroFxh": (0.02, 0.03),  # the unsteady-aerodynamics issue's target
    "RtAeroMxh": (0.02, 0.04),
    "PtfmSurge": (0.02, 0.04),
    "PtfmHeave": (0.03, 0.04),
    "PtfmPitch": (0.02, 0.04),
    "FAIRTEN1": (0.01, 0.04),
    "FAIRTEN2": (0.02, 0.04),
    "FAIRTEN3": (0.02, 0.04),
}
# The same wind box and wave record: the time series themselves agree (correlation over t >= 200 s;
# measured 0.994, 0.998, 0.997, 0.998, 0.996, 0.991, 0.963; the last build's 0.992-0.997 and 0.981).
CORRELATION = {
    "RotSpeed": 0.98, "BldPitch1": 0.99, "GenPwr": 0.99, "PtfmSurge": 0.99, "PtfmPitch": 0.99, "FAIRTEN1": 0.98,
    "RtAeroFxh": 0.95,
}  # fmt: skip


def test_case_b_statistics_match_openfast():
    ours = orcawind.simulate(orcawind.load_case(CASE))
    theirs = json.loads((REFERENCE / "summary.json").read_text())["caseB_dev_from200"]["stats"]
    late = ours["Time"] >= 200.0
    for channel, (mean_tol, std_tol) in CHECKS.items():
        x, ref = ours[channel][late], theirs[channel]
        assert abs(x.mean() / ref["mean"] - 1) < mean_tol, (channel, x.mean(), ref["mean"])
        assert abs(x.std() / ref["std"] - 1) < std_tol, (channel, x.std(), ref["std"])
    pitch = ours["BldPitch1"][late]
    assert abs(pitch.mean() - theirs["BldPitch1"]["mean"]) < 0.1  # deg
    series = reference_series("caseB_dev")
    for channel, least in CORRELATION.items():
        theirs_at_ours = np.interp(ours["Time"][late], series["Time"], series[channel])
        r = np.corrcoef(ours[channel][late], theirs_at_ours)[0, 1]
        assert r > least, (channel, r)
