"""Checkpoint and restart: a run of T seconds against T/2, a checkpoint, a restore into a fresh
simulation (or a fresh process) and T/2 more must agree bit for bit in every channel; a checkpoint of
another case, model or layout is refused with a message saying what differs."""

import copy
import ctypes
import math
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np
import pytest
from casebuild import cli
from conftest import ROOT
from orcawind_control_rosco import prepare_infile
from orcawind_hydro_cummins import Cummins

import orcawind
from orcawind.checkpoint import CheckpointError
from orcawind.coupling import Results, Simulation
from orcawind.errors import LibfastError
from orcawind.io.data import discon_library
from orcawind.io.recording import read_recording
from orcawind.libfast import Turbine

CASE_B = ROOT / "examples" / "iea15_volturnus_case_b" / "case.toml"
# Floating IEA 15 MW, ROSCO, turbulent wind (a 120 s periodic Kaimal box: quick to generate), irregular
# waves, lumped mooring; every channel recorded.
SHORT = ["simulation.tmax=40", "environment.wind.duration=120", "output.channels=[]"]
LF_ERR_STATE, LF_ERR_ARGUMENT = 5, 6


def halves(overrides, folder: Path, every: float | None = None, file: Path = CASE_B):
    """The straight run, and the first half + checkpoint + restore into a new Simulation + second half."""
    case = orcawind.load_case(file, overrides)
    straight = Simulation(case).run()
    first_sim = Simulation(case)
    first = first_sim.run(until=case.tmax / 2, checkpoint=folder / "half.ckpt", checkpoint_every=every)
    first_sim.finalize()
    second_sim = Simulation(orcawind.load_case(file, overrides))
    second_sim.restore(folder / "half.ckpt")
    return straight, first, second_sim.run()


def assert_identical(straight, first, second):
    assert first["Time"][-1] < second["Time"][0]
    differ = [n for n, x in straight.channels.items() if not np.array_equal(x, np.append(first[n], second[n]))]
    assert not differ, differ


def test_restart_of_case_b_is_bit_identical(tmp_path):
    straight, first, second = halves(SHORT, tmp_path, every=4.0)
    assert len(straight.channels) > 60  # bodies, hydro, mooring, turbine: all of them
    assert first["Time"][-1] == 20.0 and len(second["Time"]) == 100
    assert_identical(straight, first, second)
    assert [p.name for p in tmp_path.iterdir()] == ["half.ckpt"]  # the periodic writes left no temporary file


def test_restart_with_flexible_tower_and_blades_is_bit_identical(tmp_path):
    flexible = ["turbines.T1.tower_flexible=true", "turbines.T1.blade_flexible=true"]
    assert_identical(*halves([*SHORT, *flexible], tmp_path))


def test_restart_with_moordyn_is_bit_identical(tmp_path):
    assert_identical(*halves([*SHORT, "mooring.backend=moordyn"], tmp_path))


def test_restart_of_two_unconnected_fowts_is_bit_identical(tmp_path):
    """Two hulls on their own chains (examples/shared_mooring, independent.dat): two groups of bodies in
    the host and two of lines in the mooring, each group's state saved and restored."""
    shared = ROOT / "examples" / "shared_mooring" / "case.toml"
    overrides = ["simulation.tmax=20", "mooring.file=independent.dat"]
    straight, first, second = halves(overrides, tmp_path, file=shared)
    sim = Simulation(orcawind.load_case(shared, overrides))
    assert len(sim.system.groups) == 2 and len(sim.body_backends[-1][1].system.groups) == 2
    sim.finalize()
    assert_identical(straight, first, second)


@pytest.mark.slow
def test_restart_of_600_s_is_bit_identical(tmp_path):
    """The issue's test: 600 s straight against 300 s + restart + 300 s, the case's own 3660 s wind box."""
    assert_identical(*halves(["simulation.tmax=600", "output.channels=[]"], tmp_path))


def test_restart_in_a_fresh_process_from_the_command_line(tmp_path):
    args = [str(CASE_B), "--quiet", "--set", SHORT[0], "--set", SHORT[1]]
    assert cli("run", *args, "--out", str(tmp_path / "straight.mcap"), cwd=tmp_path).returncode == 0
    done = cli("run", *args, "--stop-at", "20", "--checkpoint", "half.ckpt", "--out", "first.mcap", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    done = cli("run", *args, "--restart", "half.ckpt", "--out", "second.mcap", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    straight, first, second = (read_recording(tmp_path / f"{n}.mcap") for n in ("straight", "first", "second"))
    assert len(straight.names) == 18  # the case's output.channels
    assert_identical(*(Results(r.channels, r.units) for r in (straight, first, second)))


def test_restart_of_another_case_is_refused(tmp_path):
    case = orcawind.load_case(CASE_B, SHORT)
    sim = Simulation(case)
    sim.run(until=1.0, checkpoint=tmp_path / "a.ckpt")
    sim.finalize()
    other = Simulation(orcawind.load_case(CASE_B, [*SHORT, "environment.wind.speed=11", "simulation.tmax=50"]))
    try:
        with pytest.raises(CheckpointError, match="environment.wind.speed: checkpoint 12.0, case 11;") as info:
            other.restore(tmp_path / "a.ckpt")
        assert "simulation.tmax: checkpoint 40.0, case 50.0" in str(info.value)
    finally:
        other.finalize()
    # on the command line: one line naming the key, no traceback
    args = [str(CASE_B), "--set", SHORT[1], "--set", "simulation.tmax=50", "--restart", str(tmp_path / "a.ckpt")]
    done = cli("run", *args, "--out", str(tmp_path / "x.mcap"))
    assert done.returncode == 2 and "simulation.tmax: checkpoint 40.0, case 50.0" in done.stderr
    assert "Traceback" not in done.stderr
    done = cli("run", str(CASE_B), "--restart", str(tmp_path / "missing.ckpt"))
    assert done.returncode == 2 and "no checkpoint file" in done.stderr


def test_a_backend_without_checkpoint_is_named(tmp_path, monkeypatch):
    monkeypatch.delattr(Cummins, "checkpoint")
    sim = Simulation(orcawind.load_case(CASE_B, SHORT))
    try:
        sim.run(until=0.4)
        with pytest.raises(CheckpointError, match=r"bodies\[0\]\.hydro \(cummins\): the backend Cummins cannot"):
            sim.checkpoint(tmp_path / "a.ckpt")
        assert not (tmp_path / "a.ckpt").exists()
    finally:
        sim.finalize()
    with pytest.raises(CheckpointError, match="has not started, or it has ended"):
        sim.checkpoint(tmp_path / "a.ckpt")


# --- libfast alone ---------------------------------------------------------------------------------


def platform(t: float) -> np.ndarray:
    """Tower-base kinematics of a surging and pitching platform."""
    k = np.zeros(24)
    theta, rate = 0.05 * math.sin(0.3 * t), 0.015 * math.cos(0.3 * t)
    c, s = math.cos(theta), math.sin(theta)
    k[0:3] = 2.0 * math.sin(0.1 * t), 0.0, 15.0
    k[3:12] = [c, 0, s, 0, 1, 0, -s, 0, c]
    k[12] = 0.2 * math.cos(0.1 * t)
    k[16] = rate
    k[18] = -0.02 * math.sin(0.1 * t)
    k[22] = -0.3 * 0.015 * math.sin(0.3 * t)
    return k


@pytest.fixture(scope="module")
def controller_files():
    folder = Path(tempfile.mkdtemp(prefix="orcawind-test-ckpt-"))
    yield folder
    shutil.rmtree(folder, ignore_errors=True)


def turbine(model, folder: Path, controller: bool = True, dt: float | None = None) -> Turbine:
    t = Turbine(model.to_text())
    if dt is not None:
        t.set_time_step(dt)
    t.set_wind_steady(11.0, 150.0, 0.14)
    t.set_rotor_speed(7.0 * math.pi / 30)
    t.set_blade_pitch([0.05] * 3)
    if controller:
        infile = prepare_infile(Path(model.controller_infile), folder, 0)
        t.set_controller_bladed(discon_library(), infile, folder / "T1", model.controller_dt)
    return t


def run(t: Turbine, times) -> list[np.ndarray]:
    out = []
    for time in times:
        t.kinematics[:] = platform(time)
        t.step(time)
        out.append(np.concatenate([t.loads, t.mean_loads, t.outputs]))
    return out


@pytest.fixture
def flexible_model(iea_model):
    """Every state libfast has: dynamic BEM and dynamic stall, a flexible shaft, tower and blades, ROSCO."""
    iea_model.bem.dbemt_mode = 2
    iea_model.bem.ua_mode = 3
    iea_model.drivetrain_dof = True
    iea_model.tower_dof = (True, True, True, True)
    iea_model.blade_dof = iea_model.deck_blade_dof
    iea_model.time_step = 0.02
    return iea_model


def test_libfast_state_restores_bit_for_bit(flexible_model, controller_files):
    a = turbine(flexible_model, controller_files)
    a.kinematics[:] = platform(0.0)
    a.start(0.0)
    run(a, 0.2 * np.arange(1, 51))
    state = a.save_state()
    later = 10.0 + 0.2 * np.arange(1, 51)
    expected = run(a, later)
    b = turbine(flexible_model, controller_files)
    b.restore_state(state)  # a fresh ROSCO, brought to the saved state by replaying its calls
    assert b.time == 10.0
    got = run(b, later)
    assert all(np.array_equal(x, y) for x, y in zip(expected, got))
    assert np.ptp([x[12 + b.channels.index("TTDspFA")] for x in got]) > 1e-3  # the tower moves: states matter
    calls = 10.0 / (flexible_model.controller_dt or 0.02)
    assert len(state) > 42 * 8 * calls  # the controller's log: 42 doubles per call
    with pytest.raises(LibfastError, match="cannot be rewound") as info:
        a.restore_state(state)
    assert info.value.status == LF_ERR_STATE


def test_libfast_refuses_a_foreign_or_damaged_state(flexible_model, controller_files):
    a = turbine(flexible_model, controller_files, controller=False)
    a.kinematics[:] = platform(0.0)
    a.start(0.0)
    run(a, [0.2, 0.4])
    state = a.save_state()
    cases = {
        "another turbine model": (dict(model_change=True), state),
        "truncated": ({}, state[:-1]),
        "corrupted": ({}, state[:100] + bytes([state[100] ^ 1]) + state[101:]),
        "not a libfast state": ({}, b"\0" * len(state)),
        "time step 0.020000 s, this instance has 0.010000": (dict(dt=0.01), state),
        "this instance has one": (dict(controller=True), state),
    }
    for message, (options, blob) in cases.items():
        model = flexible_model
        if options.pop("model_change", False):
            model = copy.deepcopy(flexible_model)
            model.tip_radius += 1.0
        b = turbine(model, controller_files, controller=options.get("controller", False), dt=options.get("dt"))
        b.kinematics[:] = platform(0.4)
        with pytest.raises(LibfastError, match=message) as info:
            b.restore_state(blob)
        assert info.value.status == LF_ERR_ARGUMENT, message
        with pytest.raises(LibfastError, match="call lf_start first"):
            b.step(0.6)  # left unstarted
    b = turbine(flexible_model, controller_files, controller=False)
    b.restore_state(state)  # the same state restores once it is whole
    assert b.time == 0.4


def test_rosco_own_restart_is_not_continuous(controller_files, iea_model):
    """Why libfast replays the controller's calls instead of using ROSCO's restart files: ROSCO writes
    its checkpoint (avrSWAP(1) = -8) after filtering the call's measurements and reads it (-9) before
    filtering them again, so the restarted controller's demands differ from the straight run's, while
    the -8 call itself leaves the writing run undisturbed."""
    ctypes.CDLL(str(discon_library()), mode=os.RTLD_LOCAL)  # its libraries, for the private copies
    infile = str(prepare_infile(Path(iea_model.controller_infile), controller_files, 0)).encode()
    root = str(controller_files / "native.x").encode()

    def controller():
        copy = shutil.copy(discon_library(), controller_files / f"discon-{os.urandom(4).hex()}.so")
        return ctypes.CDLL(str(copy), mode=os.RTLD_LOCAL).DISCON, np.zeros(2048, np.float32)

    def call(discon, swap, status: int, k: int) -> tuple[float, float]:
        t = 0.01 * k
        speed = 0.79 + 0.02 * math.sin(0.5 * t)  # rad/s
        wind = 11.0 + math.sin(0.3 * t)
        swap[[0, 1, 2, 3, 32, 33, 19, 20, 22, 26]] = status, t, 0.01, 0.07, 0.07, 0.07, speed, speed, 1.9e7, wind
        swap[[48, 49, 50, 60]] = 1024, len(infile) + 1, len(root) + 1, 3
        fail, message = ctypes.c_int(0), ctypes.create_string_buffer(1025)
        pointer = swap.ctypes.data_as(ctypes.POINTER(ctypes.c_float))
        discon(pointer, ctypes.byref(fail), infile, root, message)
        assert fail.value >= 0, message.value
        return float(swap[46]), float(swap[44])  # torque and collective pitch demands

    n, k = 600, 300
    straight = controller()
    expected = [call(*straight, 0 if i == 0 else 1, i) for i in range(n)]
    writer = controller()
    assert [call(*writer, 0 if i == 0 else -8 if i == k else 1, i) for i in range(n)] == expected
    restarted = controller()
    got = np.array([call(*restarted, -9 if i == k else 1, i) for i in range(k, n)])
    differ = np.abs(got - expected[k:]).max(axis=1) > 0
    assert differ.mean() > 0.9, differ.mean()  # nearly every call after the restart (measured: 299 of 300)
