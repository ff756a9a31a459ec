"""The turbine as an FMI 3.0 co-simulation FMU, run by FMPy (a third-party FMI host): it validates,
reproduces orcawind's own run of the same prescribed motion, and refuses misuse with an error status."""

import ctypes
import inspect
import shutil
import subprocess
import zipfile

import fmpy
import numpy as np
import pytest
from casebuild import cli, rotor_case, write_case
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu
from orcawind_aero_bem import turbine_model

import orcawind
from orcawind.coupling import Simulation
from orcawind.io.fmu import shim_library
from orcawind.libfast import Turbine

H = 0.2  # s, the communication step = orcawind's dt_global
TMAX = 20.0  # s
TOWER_BASE = 15.0  # m above the platform origin (the UMaineSemi deck's TowerBsHt)
SURGE, SURGE_PERIOD = 2.0, 60.0  # m, s
PITCH, PITCH_PERIOD = np.radians(2.0), 30.0  # rad, s
MOTION = f"""
[bodies.motion]
amplitude = [{SURGE}, 0, 0, 0, 2.0, 0]
period = [{SURGE_PERIOD}, 0, 0, 0, {PITCH_PERIOD}, 0]
"""
ROSCO = 'azimuth = 30.0\npitch_actuator = "first-order"\n[turbines.controller]\nbackend = "rosco"'
CASE = rotor_case(12.0, MOTION, rpm=7.56, pitch=6.0, tmax=TMAX, turbine_extra=ROSCO)
KAIMAL = """kind = "kaimal"
turbulence_intensity = 12.0
shear_exponent = 0.14
grid = [7, 7]
duration = 80.0
cache = false"""
# turbulent wind from a box (resources/wind.f32), a flexible tower, prescribed rotor speed and pitch
FIELD_CASE = rotor_case(10.0, MOTION, rpm=7.0, pitch=0.0, tmax=10.0, wind_extra=KAIMAL, tower_flexible=True)
UNIFORM = 'kind = "uniform"\ntimes = [0.0, 4.0, 6.0]\nspeeds = [8.0, 11.0, 9.5]\nshear_exponent = 0.2'
UNIFORM_CASE = rotor_case(8.0, MOTION, rpm=6.5, pitch=1.0, tmax=10.0, wind_extra=UNIFORM)
INPUTS = (
    [f"base_position_{a}" for a in "xyz"]
    + [f"base_R{i}{j}" for i in "123" for j in "123"]
    + [f"base_{kind}_{a}" for kind in ("velocity", "angular_velocity", "acceleration", "angular_acceleration")
       for a in "xyz"]
)  # fmt: skip


LOAD_NAMES = [f"base_{mean}{kind}_{a}" for mean in ("", "mean_") for kind in ("force", "moment") for a in "xyz"]


def tower_base_kinematics(t: float) -> np.ndarray:
    """libfast's 24 kinematics of the tower base of a platform surging and pitching about its origin,
    written out here independently of orcawind's bodies module."""
    ws, wp = 2 * np.pi / SURGE_PERIOD, 2 * np.pi / PITCH_PERIOD
    x, xd, xdd = SURGE * np.sin(ws * t), SURGE * ws * np.cos(ws * t), -SURGE * ws**2 * np.sin(ws * t)
    th, thd, thdd = PITCH * np.sin(wp * t), PITCH * wp * np.cos(wp * t), -PITCH * wp**2 * np.sin(wp * t)
    c, s, h = np.cos(th), np.sin(th), TOWER_BASE
    k = np.zeros(24)
    k[0], k[2] = x + h * s, h * c
    k[3:12] = [c, 0, s, 0, 1, 0, -s, 0, c]  # R = Ry(theta)
    k[12], k[14], k[16] = xd + h * c * thd, -h * s * thd, thd
    k[18], k[20], k[22] = xdd + h * (c * thdd - s * thd**2), -h * (s * thdd + c * thd**2), thdd
    return k


def fmpy_input_table(times: np.ndarray) -> np.ndarray:
    """FMPy sets an input table's value at t_n before doStep(t_n, h), but the FMU takes it as the
    kinematics at t_n + h: the table is shifted by one step. Initialization Mode needs those at t_0;
    the first doStep, at t_0 too, those at t_1: two rows at t_0 (a time event: FMPy uses the first in
    initialization, the second in the step), behind a row before t_0 that keeps FMPy's search off
    the table's first row."""
    kin = [tower_base_kinematics(t) for t in times]
    t = np.concatenate([[times[0] - H, times[0]], times[:-1]])
    values = [kin[0], kin[0], *kin[1:]]
    table = np.zeros(len(t), dtype=[("time", float)] + [(n, float) for n in INPUTS])
    table["time"] = t
    for i, name in enumerate(INPUTS):
        table[name] = [v[i] for v in values]
    return table


class LoadsWatcher:
    """Keeps libfast's loads arrays (what the FMU's base_force/moment and base_mean_force/moment give) at
    every output time of orcawind's run: the recording has the AeroF*i/AeroM*i channels, without the
    spin reaction."""

    def start(self, sim, names, units):
        self.turbine = sim.turbines[0][1].lib
        self.loads = []

    def sample(self, t, states, row):
        self.loads.append(np.concatenate([self.turbine.loads, self.turbine.mean_loads]))

    def close(self):
        pass


def orcawind_run(folder, text=CASE):
    """orcawind's own run of a case: its channels and the loads libfast returned."""
    watcher = LoadsWatcher()
    results = Simulation(orcawind.load_case(write_case(folder, text))).run(observers=[watcher])
    loads = np.array(watcher.loads)
    return results.channels | {name: loads[:, i] for i, name in enumerate(LOAD_NAMES)}


def export(folder, text=CASE):
    fmu = folder / "iea15.fmu"
    done = cli("export-fmu", str(write_case(folder, text)), "-o", str(fmu))
    assert done.returncode == 0, done.stderr
    return fmu


def largest_difference(result, ours, outputs) -> float:
    """The largest |FMU - orcawind| over the outputs, each relative to the signal's largest magnitude."""
    worst = 0.0
    for name in outputs:
        scale = float(np.abs(ours[name]).max()) or 1.0
        worst = max(worst, float(np.abs(result[name] - ours[name]).max()) / scale)
    return worst


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    return export(tmp_path_factory.mktemp("fmu"))


def test_fmu_contents_and_validation(exported):
    """FMPy's validator finds no problem; the archive holds the shim, the model, ROSCO and its inputs."""
    assert validate_fmu(str(exported)) == []
    names = zipfile.ZipFile(exported).namelist()
    for name in (
        "modelDescription.xml",
        "binaries/x86_64-linux/iea15.so",
        "resources/turbine.txt",
        "resources/orcawind-fmu.txt",
        "resources/rosco/lib/libdiscon.so",
        "resources/controller/IEA-15-240-RWT-UMaineSemi_DISCON.IN",
        "resources/controller/Cp_Ct_Cq.IEA15MW.txt",
    ):
        assert name in names
    md = fmpy.read_model_description(str(exported))
    assert md.fmiVersion == "3.0" and md.coSimulation.modelIdentifier == "iea15"
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    assert inputs == INPUTS
    units = {v.name: v.unit for v in md.modelVariables}
    assert units["RotSpeed"] == "rpm" and units["GenPwr"] == "kW" and units["base_moment_y"] == "N-m"


def test_fmpy_reproduces_orcawind(exported, tmp_path):
    """The FMU under FMPy, fed the tower-base motion, against orcawind's own run of the same case:
    every output equal within 1e-9 of the signal's largest magnitude."""
    times = np.arange(round(TMAX / H) + 1) * H
    result = fmpy.simulate_fmu(
        str(exported), start_time=0.0, stop_time=TMAX, output_interval=H, input=fmpy_input_table(times)
    )
    ours = orcawind_run(tmp_path)
    assert np.allclose(result["time"], ours["Time"], rtol=0, atol=1e-12)
    outputs = [n for n in result.dtype.names if n != "time"]
    channels = Turbine(turbine_model({"model": "rosco:IEA-15-240-RWT-UMaineSemi"}, tmp_path, 0.02).to_text()).channels
    assert outputs == LOAD_NAMES + channels  # every libfast channel, in libfast's order
    assert {"RtAeroFxh", "RotSpeed", "GenPwr", "BldPitch1", "TwrBsMyt"} <= set(outputs)
    for name in outputs:
        assert largest_difference(result, ours, [name]) <= 1e-9, name
    assert np.ptp(ours["BldPitch1"]) > 0.1  # ROSCO acted: the comparison covers the controller
    print(f"largest difference over {len(outputs)} outputs: {largest_difference(result, ours, outputs):.1e}")


def test_a_plain_input_table_lags_one_step(exported, tmp_path):
    """The documented semantics, seen from the other side: the motion table given as is (value at t_n
    applied before doStep(t_n, h)) reaches libfast one step late, which shows at the percent level."""
    times = np.arange(round(TMAX / H) + 1) * H
    table = np.zeros(len(times), dtype=[("time", float)] + [(n, float) for n in INPUTS])
    table["time"] = times
    for i, name in enumerate(INPUTS):
        table[name] = [tower_base_kinematics(t)[i] for t in times]
    result = fmpy.simulate_fmu(str(exported), start_time=0.0, stop_time=TMAX, output_interval=H, input=table)
    ours = orcawind_run(tmp_path)
    assert largest_difference(result, ours, ["RtAeroFxh", "base_moment_y"]) > 1e-3


@pytest.mark.parametrize(
    "text, box",
    [(FIELD_CASE, True), (UNIFORM_CASE, False)],
    ids=["kaimal-box-flexible-tower", "uniform-wind-in-time"],
)
def test_other_winds(tmp_path, text, box):
    """A Kaimal box (carried in the FMU's resources) with the flexible tower, and a uniform wind that
    varies in time: FMPy's run equals orcawind's within 1e-9 of every signal too."""
    fmu = export(tmp_path, text)
    assert ("resources/wind.f32" in zipfile.ZipFile(fmu).namelist()) == box
    times = np.arange(round(10.0 / H) + 1) * H
    result = fmpy.simulate_fmu(str(fmu), stop_time=10.0, output_interval=H, input=fmpy_input_table(times))
    ours = orcawind_run(tmp_path, text)
    outputs = [n for n in result.dtype.names if n != "time"]
    worst = largest_difference(result, ours, outputs)
    assert worst <= 1e-9
    print(f"largest difference over {len(outputs)} outputs: {worst:.1e}")
    assert np.std(ours["Wind1VelX"]) > 0.3  # the wind does vary
    if box:
        assert np.abs(ours["TTDspFA"]).max() > 0.01  # m: the tower flexes


def _slave(exported, folder, token=None):
    unzipped = fmpy.extract(str(exported), unzipdir=str(folder))
    md = fmpy.read_model_description(unzipped)
    messages = []

    def log(_env, status, _category, message):
        messages.append((status, message.decode()))

    fmu = FMU3Slave(
        guid=token or md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="misuse",
    )  # fmt: skip
    return fmu, messages, log


def test_misuse_gives_error_status(exported, tmp_path):
    """Calls out of order or with bad arguments return fmi3Error with a message; nothing crashes."""
    fmu, messages, log = _slave(exported, tmp_path)
    fmu.instantiate(logMessage=log)
    with pytest.raises(FMICallException, match="status 3"):
        fmu.doStep(0.0, H)
    assert "fmi3DoStep is not allowed in Instantiated" in messages[-1][1]
    with pytest.raises(FMICallException, match="status 3"):
        fmu.getFloat64([77])
    assert "no variable has value reference 77" in messages[-1][1]
    with pytest.raises(FMICallException, match="status 3"):
        fmu.setFloat64([1001], [1.0])  # an output
    fmu.enterInitializationMode(startTime=0.0)
    fmu.setFloat64([7], [2.0])  # R11 = 2: not a rotation
    with pytest.raises(FMICallException, match="status 3"):
        fmu.exitInitializationMode()
    assert "lf_start failed" in messages[-1][1] and "not a rotation matrix" in messages[-1][1]
    with pytest.raises(FMICallException, match="status 3"):
        fmu.doStep(0.0, H)  # the instance is in its error state now
    fmu.terminate()
    fmu.freeInstance()
    assert all(status == 3 for status, _ in messages)


def test_step_mode_checks_and_reset(exported, tmp_path):
    """A step from the wrong time, or of zero length, is refused; after fmi3Reset the FMU runs again."""
    fmu, messages, log = _slave(exported, tmp_path)
    fmu.instantiate(logMessage=log)
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    with pytest.raises(FMICallException, match="status 3"):
        fmu.doStep(1.0, H)
    assert "is not the FMU's time" in messages[-1][1]
    with pytest.raises(FMICallException, match="status 3"):
        fmu.doStep(0.0, 0.0)
    fmu.doStep(0.0, H)
    speed = fmu.getFloat64([1002])[0]  # RotSpeed, rpm
    assert 7.0 < speed < 8.0
    fmu.reset()
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    fmu.doStep(0.0, H)
    assert fmu.getFloat64([0, 1002]) == [H, speed]  # the same run again, to the bit
    fmu.terminate()
    fmu.freeInstance()


def test_outputs_read_in_initialization_mode_follow_later_inputs(exported, tmp_path):
    """Reading an output in Initialization Mode starts the turbine with the inputs set so far; inputs
    set after that restart it, so the outputs are those of the last inputs, as a fresh instance gives."""
    pitched = tower_base_kinematics(7.5)  # the platform pitched 2 deg, surging
    values = []
    for early in (True, False):
        fmu, _, log = _slave(exported, tmp_path / str(early))
        fmu.instantiate(logMessage=log)
        fmu.enterInitializationMode(startTime=0.0)
        if early:
            values.append(fmu.getFloat64([101, 1009]))  # base_force_x, RtAeroFxh at rest
        fmu.setFloat64(list(range(1, 25)), list(pitched))
        values.append(fmu.getFloat64([101, 1009]))
        fmu.exitInitializationMode()
        fmu.doStep(0.0, H)
        values.append(fmu.getFloat64([101, 1009]))
        fmu.terminate()
        fmu.freeInstance()
    at_rest, early_pitched, early_step, pitched_once, pitched_step = values
    assert early_pitched == pitched_once and early_step == pitched_step
    assert abs(at_rest[1] - pitched_once[1]) > 1e3  # N: the pitch changed the thrust, so the check can fail


def test_wrong_token_and_null_instance(exported, tmp_path):
    fmu, messages, log = _slave(exported, tmp_path, token="{not-this-fmu}")
    with pytest.raises(Exception, match="instantiate"):
        fmu.instantiate(logMessage=log)
    assert "does not match this FMU's" in messages[-1][1]
    lib = ctypes.CDLL(str(tmp_path / "binaries" / "x86_64-linux" / "iea15.so"))
    flag, last = ctypes.c_bool(), ctypes.c_double()
    lib.fmi3DoStep.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_bool] + [ctypes.c_void_p] * 4
    assert lib.fmi3DoStep(None, 0.0, H, False, ctypes.byref(flag), ctypes.byref(flag), ctypes.byref(flag),
                          ctypes.byref(last)) == 3  # fmt: skip
    lib.fmi3FreeInstance.argtypes = [ctypes.c_void_p]
    lib.fmi3FreeInstance(None)
    lib.fmi3GetVersion.restype = ctypes.c_char_p
    assert lib.fmi3GetVersion() == b"3.0"


@pytest.mark.parametrize(
    "extra, message",
    [
        ("", "has no [[turbines]]"),
        ("two", "pick one with --turbine NAME"),
        ("baseline", "cannot go into an FMU"),
    ],
)
def test_cases_that_cannot_be_exported(tmp_path, extra, message):
    text = rotor_case(8.0, tmax=1.0)
    if extra == "":
        text = text[: text.index("[[turbines]]")]
    elif extra == "two":
        text += '\n[[turbines]]\nname = "T2"\nbody = "platform"\nposition = [300.0, 0, 15.0]\n'
    else:
        text += '[turbines.controller]\nbackend = "baseline"\n'
    done = cli("export-fmu", str(write_case(tmp_path, text)), "-o", str(tmp_path / "x.fmu"))
    assert done.returncode == 2 and message in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "x.fmu").exists()


def test_turbine_picked_by_name(tmp_path):
    """Of two turbines, --turbine picks one: the inputs start at its tower base."""
    text = rotor_case(8.0, tmax=1.0) + '\n[[turbines]]\nname = "T2"\nbody = "platform"\nposition = [300.0, 0, 15.0]\n'
    fmu = tmp_path / "t2.fmu"
    done = cli("export-fmu", str(write_case(tmp_path, text)), "-o", str(fmu), "--turbine", "T2")
    assert done.returncode == 0 and "turbine T2" in done.stdout, done.stderr
    start = {v.name: float(v.start) for v in fmpy.read_model_description(str(fmu)).modelVariables if v.start}
    assert (start["base_position_x"], start["base_position_z"], start["base_R11"]) == (300.0, 15.0, 1.0)


def test_the_shim_exports_the_fmi_api_only():
    """Every function FMPy binds, and nothing else: libfast is linked in privately, so no lf_* symbol
    can clash with another libfast in the importer's process."""
    nm = shutil.which("nm")
    if nm is None:
        pytest.fail("nm (binutils) is needed to list the shim's symbols")
    listing = subprocess.run([nm, "-D", "--defined-only", str(shim_library())], capture_output=True, text=True)
    exported = {line.split()[-1] for line in listing.stdout.splitlines() if line.strip()}
    bound = {name for name, _ in inspect.getmembers(FMU3Slave) if name.startswith("fmi3")}
    assert exported == bound
