"""The rigid rotor against OpenFAST's fixed-platform steady runs (../shared/reference/openfast).

Rotor speed and pitch are prescribed at OpenFAST's own mean operating point (no controller yet);
the aerodynamic loads are then compared. OpenFAST's blades are flexible (OoPDefl1 about 10 m at
8-12 m/s) and its AeroDyn adds tower potential flow, so a rigid BEM rotor agrees to a few percent.
"""

import json

import pytest
from casebuild import rotor_case, run_case
from conftest import REFERENCE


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
        ("RtVAvgxh", "RtVAvgxh", 0.01),
    ):
        value = ours[name][last].mean()
        assert abs(value / ref[theirs]["mean"] - 1.0) < tolerance, (name, value, ref[theirs]["mean"])
