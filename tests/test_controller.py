"""The turbine in closed loop: drivetrain, pitch actuator, and the real ROSCO through DISCON."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from casebuild import cli, run_case, write_case
from conftest import REFERENCE, fixed_kinematics, reference_series
from orcawind_control_rosco import prepare_infile

import orcawind
from orcawind.errors import LibfastError
from orcawind.io.data import discon_library
from orcawind.libfast import Turbine, library_path

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "iea15_fixed_rosco" / "case.toml"
RATED_POWER, RATED_RPM = 15000.0, 7.56  # kW, rpm: the IEA 15 MW definition (Gaertner et al. 2020)
# The OpenFAST fixed-platform runs start from these (their ElastoDyn patches, ../shared/reference/openfast/inputs).
REFERENCE_START = {8: (5.75, 0.0), 12: (7.56, 6.0), 18: (7.56, 14.5)}


def closed_loop(speed, rpm=7.56, pitch=0.0, tmax=300.0, extra=()):
    overrides = [
        f"environment.wind.speed={speed}",
        f"turbines.T1.rotor_speed={rpm}",
        f"turbines.T1.pitch={pitch}",
        f"simulation.tmax={tmax}",
        "output.channels=[]",
        *extra,
    ]
    return orcawind.simulate(orcawind.load_case(EXAMPLE, overrides))


def settled(result, name, after=200.0):
    return result[name][result["Time"] >= after]


@pytest.fixture(scope="module")
def summary():
    return json.loads((REFERENCE / "summary.json").read_text())


@pytest.mark.parametrize("speed", [8, 12, 18])
def test_rosco_fixed_platform_against_openfast(summary, speed):
    """Mean GenPwr within 2 %, RotSpeed within 2 %, BldPitch1 within 0.5 deg, thrust within 3 % (t >= 200 s).

    At 8 m/s the rigid rotor's power is 2.2 % low: it is as low with OpenFAST's own rotor speed and
    pitch prescribed (test_validation_openfast), so the gap is aerodynamic (OpenFAST's blades bend
    about 10 m downwind, undoing part of the upwind prebend and cone), not the controller's; with the
    flexible blades it is 1.2 % low (README). So 8 m/s is held to 3 % here."""
    ref = summary[f"fixed_steady_{speed}"]["stats"]
    result = closed_loop(speed, *REFERENCE_START[speed])
    power_tolerance = 0.03 if speed == 8 else 0.02
    assert abs(settled(result, "GenPwr").mean() / ref["GenPwr"]["mean"] - 1) < power_tolerance
    assert abs(settled(result, "RotSpeed").mean() / ref["RotSpeed"]["mean"] - 1) < 0.02
    assert abs(settled(result, "BldPitch1").mean() - ref["BldPitch1"]["mean"]) < 0.5
    assert abs(settled(result, "RtAeroFxh").mean() / ref["RtFldFxh"]["mean"] - 1) < 0.03


def test_floating_feedback_integrates_the_towers_nod():
    """ROSCO's floating feedback (Fl_Mode 2) integrates the nacelle's nodding acceleration (avrSWAP record
    83, ElastoDyn's NcIMURAys), on a fixed platform the tower top's alone. Its filters are forced to zero
    at t = 0, so the start's first nod is left out of the integral: at 8 m/s the blades leave fine pitch
    for minutes. At the reference's controller interval (0.01 s) BldPitch1 follows fixed_steady_8's:
    measured peak 0.923 against 0.921 deg, within 0.003 deg over 20-150 s (asserted: 3 %, 0.02 deg).
    Without the tower's part of the record the pitch stays at 0; at 0.02 s the transient is twice as
    large, as ROSCO's first-sample omission is."""
    ours = closed_loop(8, *REFERENCE_START[8], tmax=150.0, extra=["simulation.dt_turbine=0.01"])
    theirs = reference_series("fixed_steady_8")
    t, pitch = ours["Time"], ours["BldPitch1"]
    expected = np.interp(t, theirs["Time"], theirs["BldPitch1"])
    assert pitch.max() == pytest.approx(expected.max(), rel=0.03)
    assert np.abs(pitch - expected)[t >= 20.0].max() < 0.02  # deg


def test_rosco_power_curve():
    """5-25 m/s: rated power and speed above rated, power rising below it, pitch rising above it."""
    speeds = [5, 7, 9, 10.59, 12, 15, 18, 21, 25]
    power, rpm, pitch = [], [], []
    for v in speeds:
        r = closed_loop(v, RATED_RPM if v > 10 else 5.0 + 0.2 * v, 0.0 if v < 12 else 2.0 * (v - 10))
        power.append(settled(r, "GenPwr").mean())
        rpm.append(settled(r, "RotSpeed").mean())
        pitch.append(settled(r, "BldPitch1").mean())
        speed, time = settled(r, "RotSpeed"), settled(r, "Time")
        # no limit cycle: steady but for the tower's 3P, or (at 12 m/s, just above rated) the pitch loop's
        # 14 s oscillation from the start still decaying. It decays more slowly than OpenFAST's does from
        # the same start (RotSpeed std over 50 s windows from 0 s, rpm: 0.27, 0.21, 0.15, 0.10, 0.07
        # against fixed_steady_12's 0.20, 0.07, 0.03, 0.014, 0.008), since the dynamic-stall filter of
        # the angle of attack is AeroDyn v3+'s (a reduced frequency); with UA off it is 0.19, 0.05, 0.013.
        assert speed.std() < 0.02 or speed[time >= 250.0].std() < 0.8 * speed[time < 250.0].std(), v
    power, rpm, pitch = map(np.array, (power, rpm, pitch))
    above = np.array(speeds) >= 12
    assert np.all(np.abs(power[above] / RATED_POWER - 1) < 0.02)
    assert np.all(np.abs(rpm[above] / RATED_RPM - 1) < 0.02)
    assert np.all(np.diff(power[~above]) > 0) and np.all(np.diff(pitch[above]) > 0)
    # ROSCO's peak shaving (PS_Mode 1) pitches early near rated: 10.59 m/s stays a little under 15 MW
    assert 0.9 < power[speeds.index(10.59)] / RATED_POWER < 1.0
    assert np.all(rpm >= 5.0 - 0.05)  # ROSCO's minimum rotor speed, VS_MinOMSpd


def test_wind_step_8_to_14(tmp_path):
    """An instantaneous step from 8 to 14 m/s at 60 s: the pitch runs at ROSCO's rate limit (2 deg/s) while
    the rotor overspeeds (about 40 % here, for so abrupt a step), then settles at rated without a limit cycle."""
    text = EXAMPLE.read_text().replace(
        "speed = 12.0             # m/s at reference_height",
        'kind = "uniform"\ntimes = [0, 60, 60.02, 400]\nspeeds = [8, 8, 14, 14]',
    )
    rigid = ["turbines.T1.tower_flexible=false", "turbines.T1.blade_flexible=false"]  # the figures above are its
    result = run_case(
        tmp_path, text, ["simulation.tmax=300", "turbines.T1.rotor_speed=5.69", "turbines.T1.pitch=0", *rigid]
    )
    t, rpm, pitch = result["Time"], result["RotSpeed"], result["BldPitch1"]
    after = t > 60
    assert 1.2 * RATED_RPM < rpm[after].max() < 1.5 * RATED_RPM  # overshoot
    settled_by = t[after][np.abs(rpm[after] / RATED_RPM - 1) > 0.01].max()
    assert settled_by < 60 + 60  # within 1 % of rated for good less than a minute after the step
    tail = t > 200
    assert abs(rpm[tail].mean() / RATED_RPM - 1) < 0.01 and rpm[tail].std() < 0.01  # settled, no limit cycle
    assert abs(result["GenPwr"][tail].mean() / RATED_POWER - 1) < 0.01
    rate = np.abs(np.diff(pitch) / np.diff(t))
    assert rate.max() < 2.0 * 1.01  # ROSCO's PC_MaxRat = 0.0349 rad/s
    assert pitch[tail].std() < 0.05


def rosco_turbine(model, folder, name, speed):
    t = Turbine(model.to_text())
    fixed_kinematics(t, model.tower_base_height)
    t.set_wind_steady(speed, 150.0, 0.14)
    t.set_rotor_speed(7.0 * math.pi / 30)
    t.set_blade_pitch([0.05] * 3)
    infile = prepare_infile(Path(model.controller_infile), folder, 0)
    t.set_controller_bladed(discon_library(), infile, folder / name, 0.0)
    t.start(0.0)
    return t


def test_two_rosco_turbines_keep_their_own_state(iea_model, tmp_path):
    """Two turbines, each with its ROSCO, stepped alternately, give exactly what each gives alone."""
    alone = {}
    for name, speed in (("A", 9.0), ("B", 16.0)):
        t = rosco_turbine(iea_model, tmp_path, name, speed)
        alone[name] = []
        for k in range(1, 301):
            t.step(0.2 * k)
            alone[name].append(t.outputs.copy())
        t.end()
    a, b = rosco_turbine(iea_model, tmp_path, "A", 9.0), rosco_turbine(iea_model, tmp_path, "B", 16.0)
    for k in range(1, 301):
        a.step(0.2 * k)
        b.step(0.2 * k)
        assert np.array_equal(a.outputs, alone["A"][k - 1]) and np.array_equal(b.outputs, alone["B"][k - 1])
    assert not np.allclose(a.output("BldPitch1"), b.output("BldPitch1"))


def test_missing_library_is_reported(iea_model, tmp_path):
    t = Turbine(iea_model.to_text())
    with pytest.raises(LibfastError, match="controller library '.*nothere.so' does not exist") as exc:
        t.set_controller_bladed(tmp_path / "nothere.so", iea_model.controller_infile, tmp_path / "x", 0.0)
    assert exc.value.status == 9


def test_library_without_discon_is_reported(iea_model, tmp_path):
    t = Turbine(iea_model.to_text())
    with pytest.raises(LibfastError, match="is not a Bladed-style controller: it has no DISCON function"):
        t.set_controller_bladed(library_path(), iea_model.controller_infile, tmp_path / "x", 0.0)
    junk = tmp_path / "junk.so"
    junk.write_bytes(b"\x7fELF not really")
    with pytest.raises(LibfastError, match="cannot load controller library"):
        t.set_controller_bladed(junk, iea_model.controller_infile, tmp_path / "x", 0.0)


def test_controller_error_flag_stops_the_run_with_its_message(iea_model, tmp_path):
    """ROSCO refuses an input file (aviFAIL < 0): the run stops with ROSCO's own message."""
    bad = tmp_path / "bad"
    bad.mkdir()
    infile = prepare_infile(Path(iea_model.controller_infile), bad, 0)
    infile.write_text(infile.read_text().replace("2                   ! F_LPFType", "7                   ! F_LPFType"))
    t = Turbine(iea_model.to_text())
    fixed_kinematics(t, 15.0)
    t.set_wind_steady(10.0, 150.0, 0.0)
    t.set_controller_bladed(discon_library(), infile, tmp_path / "bad", 0.0)
    with pytest.raises(LibfastError, match="controller stopped the run at t = 0.* s: .*F_LPFType") as exc:
        t.start(0.0)
    assert exc.value.status == 9


def test_bad_controller_in_a_case_is_one_line(tmp_path):
    text = EXAMPLE.read_text().replace('backend = "rosco"', 'backend = "rosco"\nlibrary = "missing/libdiscon.so"')
    done = cli("validate", str(write_case(tmp_path, text)))
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1
    assert "missing/libdiscon.so' does not exist" in done.stderr


def test_python_controller_errors_propagate(iea_model):
    t = Turbine(iea_model.to_text())
    fixed_kinematics(t, 15.0)
    t.set_wind_steady(10.0, 150.0, 0.0)

    def broken(io):
        if io.time > 0.5:
            raise ValueError("sensor out of range")
        io.generator_torque_demand = 1e7
        return 0

    t.set_controller(broken)
    t.start(0.0)
    with pytest.raises(ValueError, match="sensor out of range"):
        t.step(1.0)


def spin_turbine(model, control, dt=0.0):
    t = Turbine(model.to_text())
    fixed_kinematics(t, model.tower_base_height)
    t.set_wind_steady(10.0, 150.0, 0.0)
    t.set_rotor_speed(0.5)
    t.set_blade_pitch([0.0] * 3)
    t.set_controller(control, dt)
    return t


def test_drivetrain_accelerates_with_the_torque_balance(iea_model):
    """No generator torque: J dOmega/dt = aerodynamic torque, J from the blade masses, hub and generator."""

    def free(io):
        io.generator_torque_demand = 0.0
        io.pitch_demand[0] = io.pitch_demand[1] = io.pitch_demand[2] = 0.0
        return 0

    t = spin_turbine(iea_model, free)
    t.start(0.0)
    inertia = 3 * iea_model.blade_inertia + iea_model.hub_inertia + iea_model.generator_inertia
    torque, omega0 = [t.output("RtAeroMxh")], t.output("RotSpeed") * math.pi / 30
    for k in range(1, 51):  # the torque's impulse over 1 s, trapezoidal at the 0.02 s sub-steps
        t.step(0.02 * k)
        torque.append(t.output("RtAeroMxh"))
    omega1 = t.output("RotSpeed") * math.pi / 30
    impulse = 0.02 * (sum(torque) - 0.5 * (torque[0] + torque[-1]))
    assert abs((omega1 - omega0) * inertia / impulse - 1.0) < 0.01
    assert 3.0e8 < inertia < 4.0e8  # kg m^2: the IEA 15 MW rotor


def test_flexible_shaft_settles_where_the_rigid_one_does(iea_model):
    """DrTrDOF: the same steady state, and the shaft twist carries the generator torque."""

    def hold(io):
        io.generator_torque_demand = 1.2e7
        io.pitch_demand[0] = io.pitch_demand[1] = io.pitch_demand[2] = 0.0
        return 0

    results = []
    for flexible in (False, True):
        model = iea_model
        model.drivetrain_dof = flexible
        t = spin_turbine(model, hold)
        t.start(0.0)
        t.step(60.0)
        results.append((t.output("RotSpeed"), t.output("GenSpeed")))
    (rigid, _), (flex_rotor, flex_gen) = results
    assert abs(flex_rotor / rigid - 1) < 1e-3 and abs(flex_gen / flex_rotor - 1) < 1e-3


@pytest.mark.parametrize("kind", ["first-order", "second-order"])
def test_pitch_actuator_step_response(iea_model, kind):
    """A 5 deg pitch step through the actuator: first order reaches 63.2 % at the time constant;
    second order (zeta 0.5) overshoots by exp(-pi zeta / sqrt(1 - zeta^2)) = 16.3 %."""

    def step_demand(io):
        io.generator_torque_demand = 1.0e7
        io.pitch_demand[0] = io.pitch_demand[1] = io.pitch_demand[2] = math.radians(5.0) if io.time > 0 else 0.0
        return 0

    t = spin_turbine(iea_model, step_demand)
    t.set_time_step(0.001)
    if kind == "first-order":
        t.set_pitch_actuator(1, 0.5)
        t.start(0.0)
        t.step(0.5 + 0.001)  # the demand applies from the first call after t = 0
        assert abs(t.output("BldPitch1") / (5.0 * (1 - math.exp(-1))) - 1) < 0.01
    else:
        t.set_pitch_actuator(2, 5.0, 0.5)
        t.start(0.0)
        peak = 0.0
        for k in range(1, 3001):
            t.step(0.001 * k)
            peak = max(peak, t.output("BldPitch1"))
        assert abs(peak / 5.0 - 1.163) < 0.01
        assert abs(t.output("BldPitch1") / 5.0 - 1) < 0.01


def test_pitch_rate_limit(iea_model):
    def jump(io):
        io.generator_torque_demand = 1.0e7
        io.pitch_demand[0] = io.pitch_demand[1] = io.pitch_demand[2] = math.radians(20.0)
        return 0

    t = spin_turbine(iea_model, jump)
    t.set_pitch_actuator(2, 20.0, 0.9, math.radians(2.0))
    t.start(0.0)
    t.step(2.0)
    assert abs(t.output("BldPitch1") - 2.0 * 2.0) < 0.1  # 2 deg/s for 2 s, from 0


def test_baseline_controller_holds_rated_and_balances_torque(tmp_path):
    """The Python baseline (through the callback ABI): rated speed and power above rated; below rated the
    rotor settles where the aerodynamic torque equals k * speed^2."""
    text = EXAMPLE.read_text().replace('backend = "rosco"', 'backend = "baseline"')
    above = run_case(tmp_path, text, ["environment.wind.speed=16", "turbines.T1.pitch=12"])
    assert abs(settled(above, "RotSpeed").mean() / RATED_RPM - 1) < 0.02
    assert abs(settled(above, "GenPwr").mean() / RATED_POWER - 1) < 0.02
    below = run_case(tmp_path, text, ["environment.wind.speed=7", "turbines.T1.pitch=0", "turbines.T1.rotor_speed=5"])
    k = 3.43357e5  # N m / rpm^2, the backend's default (ServoDyn VS_Rgn2K)
    rpm = settled(below, "RotSpeed").mean()
    assert abs(settled(below, "RtAeroMxh").mean() / (k * rpm**2) - 1) < 0.01
    assert settled(below, "RotSpeed").std() < 0.01


def test_rosco_leaves_no_files_behind(tmp_path):
    done = cli("run", str(EXAMPLE), "--tmax", "2", "--quiet", "--out", str(tmp_path / "r.mcap"), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.mcap"]


def test_rosco_debug_files_are_named_as_under_openfast(tmp_path):
    """logging_level 2 and 3 write ROSCO's .RO.dbg, .dbg2 and .dbg3 beside the run, named after the turbine as
    OpenFAST names them after the case (ROSCO strips avcOUTNAME's last extension: OpenFAST passes
    "<case>.SrvD"). Given the bare name, ROSCO opened .dbg and .dbg2 as one file and its Fortran runtime
    stopped the process."""
    sets = ["--set", "turbines.T1.controller.logging_level=3"]
    done = cli("run", str(EXAMPLE), "--tmax", "2", "--quiet", "--out", str(tmp_path / "r.mcap"), *sets, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["T1.RO.dbg", "T1.RO.dbg2", "T1.RO.dbg3", "r.mcap"]
    rows = (tmp_path / "T1.RO.dbg2").read_text().splitlines()
    assert "WE_Vw" in rows[1] and len(rows) > 100  # a header, units, then a row every 0.02 s
