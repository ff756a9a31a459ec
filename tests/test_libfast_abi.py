"""The C ABI through cffi: misuse returns an error code and a message, never a crash."""

import math

import numpy as np
import pytest
from conftest import fixed_kinematics

from orcawind.errors import LibfastError
from orcawind.libfast import KIN_SIZE, LOADS_SIZE, Turbine, ffi_lib, version


@pytest.fixture(scope="module")
def text(_iea_model):
    return _iea_model.to_text()


@pytest.fixture(scope="module")
def abi():
    return ffi_lib()


def raw_turbine(abi, text):
    ffi, lib = abi
    handle = ffi.new("lf_turbine **")
    data = text.encode()
    assert lib.lf_create(data, len(data), handle, ffi.NULL, 0) == lib.LF_OK
    return ffi.gc(handle[0], lib.lf_destroy)


def message(abi, h):
    ffi, lib = abi
    return ffi.string(lib.lf_last_error(h)).decode()


def running(text, speed=10.0, base=15.0):
    t = Turbine(text)
    fixed_kinematics(t, base)
    t.set_wind_steady(speed, 150.0, 0.14)
    t.set_rotor_speed(7.0 * math.pi / 30)
    t.set_blade_pitch([0.0] * 3)
    t.start(0.0)
    return t


def test_version(abi):
    ffi, lib = abi
    major, minor, patch = ffi.new("int *"), ffi.new("int *"), ffi.new("int *")
    text = ffi.string(lib.lf_version(major, minor, patch)).decode()
    assert text == version() == f"{major[0]}.{minor[0]}.{patch[0]}"
    assert (major[0], minor[0]) == (lib.LF_VERSION_MAJOR, lib.LF_VERSION_MINOR)


def test_null_pointers(abi, text):
    ffi, lib = abi
    err = ffi.new("char[512]")
    handle = ffi.new("lf_turbine **")
    assert lib.lf_create(ffi.NULL, 0, handle, err, len(err)) == lib.LF_ERR_NULL
    assert "model_text" in ffi.string(err).decode() and handle[0] == ffi.NULL
    assert lib.lf_create(b"x", 1, ffi.NULL, err, len(err)) == lib.LF_ERR_NULL
    assert lib.lf_create_from_file(ffi.NULL, handle, err, len(err)) == lib.LF_ERR_NULL
    for call in (
        lambda: lib.lf_step(ffi.NULL, 1.0),
        lambda: lib.lf_start(ffi.NULL, 0.0),
        lambda: lib.lf_set_rotor_speed(ffi.NULL, 1.0),
        lambda: lib.lf_bind_loads(ffi.NULL, ffi.NULL),
    ):
        assert call() == lib.LF_ERR_NULL
    assert ffi.string(lib.lf_last_error(ffi.NULL)) == b"null lf_turbine handle"
    assert lib.lf_output_count(ffi.NULL) == 0 and lib.lf_output_name(ffi.NULL, 0) == ffi.NULL
    lib.lf_destroy(ffi.NULL)  # safe
    h = raw_turbine(abi, text)
    for call in (lib.lf_bind_kinematics, lib.lf_bind_loads, lib.lf_bind_mean_loads):
        assert call(h, ffi.NULL) == lib.LF_ERR_NULL
        assert "null array" in message(abi, h)
    assert lib.lf_bind_outputs(h, ffi.NULL, 5) == lib.LF_ERR_NULL
    assert lib.lf_set_blade_pitch(h, ffi.NULL, 3) == lib.LF_ERR_NULL


def test_unbound_arrays_and_call_order(abi, text):
    ffi, lib = abi
    h = raw_turbine(abi, text)
    assert lib.lf_start(h, 0.0) == lib.LF_ERR_UNBOUND
    assert "kinematics loads outputs" in message(abi, h)
    kin = np.zeros(KIN_SIZE)
    kin[3:12] = np.eye(3).ravel()
    loads = np.zeros(LOADS_SIZE)
    assert lib.lf_bind_kinematics(h, ffi.cast("double *", ffi.from_buffer(kin))) == lib.LF_OK
    assert lib.lf_bind_loads(h, ffi.cast("double *", ffi.from_buffer(loads))) == lib.LF_OK
    assert lib.lf_step(h, 1.0) == lib.LF_ERR_UNBOUND
    assert "outputs" in message(abi, h)
    n = lib.lf_output_count(h)
    outputs = np.zeros(n)
    assert lib.lf_bind_outputs(h, ffi.cast("double *", ffi.from_buffer(outputs)), n - 1) == lib.LF_ERR_ARGUMENT
    assert str(n) in message(abi, h)
    assert lib.lf_bind_outputs(h, ffi.cast("double *", ffi.from_buffer(outputs)), n) == lib.LF_OK
    assert lib.lf_step(h, 1.0) == lib.LF_ERR_STATE  # before lf_start
    assert lib.lf_start(h, 0.0) == lib.LF_OK and message(abi, h) == ""
    assert lib.lf_set_azimuth(h, 1.0) == lib.LF_ERR_STATE  # only before lf_start


def test_time_must_not_go_backwards(text):
    t = running(text)
    t.step(1.0)
    with pytest.raises(LibfastError, match="before the current time") as exc:
        t.step(0.5)
    assert exc.value.status == 4
    assert t.time == 1.0
    t.step(1.0)  # the same time again re-evaluates, without advancing
    for bad in (0.0, -0.01, math.nan):
        with pytest.raises(LibfastError, match="positive time step"):
            t.set_time_step(bad)


def test_bad_kinematics_and_arguments(text):
    t = running(text)
    t.kinematics[0] = math.nan
    with pytest.raises(LibfastError, match="non-finite"):
        t.step(0.2)
    t.kinematics[0] = 0.0
    t.kinematics[3:12] = 2.0 * np.eye(3).ravel()
    with pytest.raises(LibfastError, match="not a rotation matrix"):
        t.step(0.2)
    t.kinematics[3:12] = np.eye(3).ravel()
    t.step(0.2)
    with pytest.raises(LibfastError, match="expected 3 angles, got 2"):
        t.set_blade_pitch([0.0, 0.0])
    with pytest.raises(LibfastError, match="speed must be >= 0"):
        t.set_wind_steady(-1.0, 150.0, 0.0)


def blade_node(text, node, field, value):
    """The model text with one field of one blade-node row replaced."""
    lines = text.splitlines()
    i = next(k for k, line in enumerate(lines) if line.startswith("blade_nodes")) + 2 + node
    fields = lines[i].split()
    fields[field] = value
    lines[i] = " ".join(fields)
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize(
    "change, expected",
    [
        (lambda s: s.replace("tip_radius 120.97", "tip_radius 150.0"), "last blade node span"),
        (lambda s: s.replace("orcawind-turbine 1", "orcawind-turbine 7"), "unsupported model format version '7'"),
        (lambda s: s.replace("hub_radius 3.97", "hub_radius abc"), "hub_radius: expected a finite number, got 'abc'"),
        (lambda s: s.replace("num_blades 3", "num_blades 3\nwobble 2"), "unknown key 'wobble'"),
        (lambda s: s.replace("airfoils 50", "airfoils 51"), "announced 51 tables, found 50"),
        (lambda s: s[: s.rfind("\n", 0, len(s) // 2) + 1], "table ends after"),
        (lambda s: s.replace("end\n", ""), "missing 'end'"),
        (lambda s: s.replace("-180.0 0.0", "-170.0 0.0", 1), "strictly increasing"),
        (lambda s: blade_node(s, 0, 5, "0.0"), "chord: expected > 0"),
        (lambda s: blade_node(s, 3, 0, "0.5"), "expected increasing spans"),
        (lambda s: blade_node(s, 2, 6, "99"), "uses airfoil 99 but only 50 are given"),
    ],
)
def test_inconsistent_model_is_refused_with_the_line(text, change, expected):
    with pytest.raises(LibfastError, match=expected) as exc:
        Turbine(change(text))
    assert exc.value.status == 2 and "line " in str(exc.value)


def test_model_file_equals_model_text(text, tmp_path, abi):
    ffi, lib = abi
    path = tmp_path / "model.txt"
    path.write_text(text)
    handle = ffi.new("lf_turbine **")
    err = ffi.new("char[512]")
    assert lib.lf_create_from_file(str(path).encode(), handle, err, len(err)) == lib.LF_OK
    lib.lf_destroy(handle[0])
    missing = str(tmp_path / "none.txt").encode()
    assert lib.lf_create_from_file(missing, handle, err, len(err)) == lib.LF_ERR_IO
    assert b"none.txt" in ffi.string(err)
    (tmp_path / "bad.txt").write_text(text.replace("twr2shft", "twr2shaft"))
    assert lib.lf_create_from_file(str(tmp_path / "bad.txt").encode(), handle, err, len(err)) == lib.LF_ERR_MODEL
    assert b"bad.txt: turbine model: line" in ffi.string(err) and b"twr2shaft" in ffi.string(err)


def test_two_instances_do_not_interfere(text):
    """Interleaved stepping of two turbines gives exactly what each gives alone."""
    alone_a, alone_b = running(text, 8.0), running(text, 14.0)
    for k in range(1, 21):
        alone_a.step(0.2 * k)
    for k in range(1, 21):
        alone_b.step(0.2 * k)
    a, b = running(text, 8.0), running(text, 14.0)
    for k in range(1, 21):
        a.step(0.2 * k)
        b.step(0.2 * k)
    assert np.array_equal(a.outputs, alone_a.outputs) and np.array_equal(b.outputs, alone_b.outputs)
    assert not np.allclose(a.loads, b.loads)


def test_substeps_from_time_markers(text):
    """A 0.2 s step with a 0.03 s turbine step ends exactly at 0.2 s in 7 equal sub-steps."""
    t = running(text)
    t.set_time_step(0.03)
    omega = 7.0 * math.pi / 30
    t.step(0.2)
    assert t.time == 0.2
    assert math.isclose(t.output("Azimuth"), math.degrees(omega * 0.2), rel_tol=1e-12)
    loads_terminal = t.loads.copy()
    # steady inflow: thrust and fore-aft moment averaged over the sub-steps are close to the terminal ones
    assert np.allclose(t.mean_loads[[0, 4]], loads_terminal[[0, 4]], rtol=0.01)


def test_loads_are_about_the_tower_base_in_the_global_frame(text):
    """Yawing the turbine 90 deg about the tower rotates the load vector with it."""
    t0 = running(text)
    rz = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    t90 = Turbine(text)  # the same history, yawed from the start (the lags of dynamic stall see a history)
    fixed_kinematics(t90, 15.0)
    t90.kinematics[3:12] = rz.ravel()
    t90.set_wind_steady(10.0, 150.0, 0.14, direction=math.pi / 2)
    t90.set_rotor_speed(7.0 * math.pi / 30)
    t90.set_blade_pitch([0.0] * 3)
    t90.start(0.0)
    t0.step(0.2)
    t90.step(0.2)
    scale = np.abs(t0.loads).max()  # the BEM solves to 1e-6 rad: agreement to that order
    assert np.allclose(t90.loads[:3], rz @ t0.loads[:3], atol=1e-5 * scale)
    assert np.allclose(t90.loads[3:], rz @ t0.loads[3:], atol=1e-5 * scale * 150)
    # thrust x hub height is the bulk of the fore-aft moment about the tower base
    hub_above_base = 135.0
    assert math.isclose(t0.loads[4], t0.loads[0] * hub_above_base, rel_tol=0.05)


def test_a_wind_field_with_a_hole_stops_the_step_with_a_status(text):
    """A bound field with NaN velocities (a damaged box handed over the ABI): lf_step reports the
    non-finite loads (LF_ERR_NUMERIC) instead of reading outside the field or crashing."""
    from orcawind.environment.turbsim import FullField

    velocity = np.full((40, 9, 9, 3), 0.0, dtype=np.float32)
    velocity[..., 0] = 10.0
    velocity[20:, 4, 4, :] = np.nan  # the hub's grid point, from 2 s on
    field = FullField(0.1, np.linspace(-130, 130, 9), np.linspace(20, 280, 9), velocity, 10.0, 150.0)
    t = Turbine(text)
    fixed_kinematics(t, 15.0)
    t.bind_wind_field(field)
    t.set_rotor_speed(7.0 * math.pi / 30)
    t.set_blade_pitch([0.0] * 3)
    t.start(0.0)
    with pytest.raises(LibfastError, match="not finite") as failure:
        for k in range(1, 41):
            t.step(0.1 * k)
    assert failure.value.status == 7  # LF_ERR_NUMERIC


def test_implicit_tower_coupling_calls_refuse_misuse(abi, text):
    """lf_correct before lf_start, lf_load_sensitivity without a matrix or with a step that is not
    positive: a status and a message. A rigid tower has no sensitivity."""
    ffi, lib = abi
    t = Turbine(text)
    fixed_kinematics(t, 15.0)
    with pytest.raises(LibfastError, match="lf_start") as exc:
        t.correct()
    assert exc.value.status == lib.LF_ERR_STATE
    for span in (0.0, -0.2, math.nan):
        with pytest.raises(LibfastError, match="must be > 0"):
            t.load_sensitivity(span)
    h = raw_turbine(abi, text)
    assert lib.lf_load_sensitivity(h, 0.2, ffi.NULL) == lib.LF_ERR_NULL
    assert not t.load_sensitivity(0.2).any()  # the model's tower is rigid
