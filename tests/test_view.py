"""The rerun view (`orcawind run --rerun`): a short coupled run saved to an .rrd file and read back with
rerun's own reader; without rerun, the option says how to install it."""

import sys

import numpy as np
import pytest
from casebuild import cli, write_case
from conftest import DECK, ROOT

import orcawind.cli
from orcawind.bodies import rot_x, rot_y
from orcawind.errors import OrcawindError

CASE = f"""
[simulation]
tmax = 5.0
dt_global = 0.2
dt_turbine = 0.02
[environment.wind]
speed = 10.0
reference_height = 150.0
[[bodies]]
name = "platform"
dynamics = "free"
structure = "rosco:{DECK}"
initial = [2, 0, 0, 0, 2, 0]
[bodies.hydro]
backend = "cummins"
[mooring]
backend = "lumped"
[[turbines]]
name = "T1"
body = "platform"
rotor_speed = 7.0
pitch = 3.0
"""


def read_rrd(path) -> tuple[dict[str, list], dict[str, list]]:
    """The static and the timed record batches of every entity."""
    from rerun.chunk import RrdReader

    static, timed = {}, {}
    for chunk in RrdReader(path).stream().to_chunks():
        (static if chunk.is_static else timed).setdefault(chunk.entity_path, []).append(chunk.to_record_batch())
    return static, timed


def column(batches: list, name: str) -> tuple[np.ndarray, list]:
    """Simulated times (s) and values of a component over an entity's batches, in time order."""
    times, values = [], []
    for batch in batches:
        if name in batch.schema.names:
            times += [t.total_seconds() for t in batch.column("sim_time").to_pylist()]
            values += batch.column(name).to_pylist()
    order = np.argsort(times, kind="stable")
    return np.array(times)[order], [values[i] for i in order]


def test_a_run_saved_to_rrd_reads_back(tmp_path):
    rrd = tmp_path / "run.rrd"
    done = cli("run", str(write_case(tmp_path, CASE)), "--out", str(tmp_path / "run.mcap"), "--rerun", str(rrd))
    assert done.returncode == 0, done.stderr
    assert f"wrote {rrd}" in done.stdout
    static, timed = read_rrd(rrd)

    # the geometry, once: the VolturnUS-S's WAMIT panels (mirrored about y = 0), tower, nacelle, rotor
    hull = static["/world/platform/hull"][0].column("Mesh3D:vertex_positions")[0].as_py()
    assert len(hull) == 2 * 2766 * 4
    for part in ("tower", "nacelle", "rotor/hub"):
        assert f"/world/platform/T1/{part}" in static
    blades = static["/world/platform/T1/rotor/blades"][0].column("LineStrips3D:strips")[0].as_py()
    cone, tip, prebend = np.radians(-4.0), 120.97, -4.0  # PreCone and the tip's BlCrvAC, both upwind
    expected = tip * np.array([np.sin(cone), 0.0, np.cos(cone)]) + prebend * np.array([np.cos(cone), 0, -np.sin(cone)])
    assert len(blades) == 3 and np.allclose(blades[0][-1], expected, atol=0.1)  # blade 1 up at azimuth 0 (6 cm sweep)

    # every channel over the whole run; the scene every 0.5 s on the 0.2 s output grid
    def channel(name):
        t, v = column(timed[f"/channels/{name}"], "Scalars:scalars")
        return t, np.array(v)[:, 0]

    for name in ("PtfmSurge", "PtfmPitch", "RotSpeed", "FAIRTEN1"):
        t, _ = channel(name)
        assert np.allclose(t, np.arange(0.0, 5.0001, 0.2))
    frames = [0.0, 0.6, 1.0, 1.6, 2.0, 2.6, 3.0, 3.6, 4.0, 4.6, 5.0]
    t, poses = column(timed["/world/platform"], "Transform3D:translation")
    assert np.allclose(t, frames)
    surge = channel("PtfmSurge")[1][np.isin(np.round(np.arange(0, 5.0001, 0.2), 6), frames)]
    assert np.allclose([p[0][0] for p in poses], surge, atol=1e-4)

    # the rotor turns about the shaft by the Azimuth channel
    t, turns = column(timed["/world/platform/T1/rotor"], "Transform3D:mat3x3")
    azimuth = np.radians(channel("Azimuth")[1][-1])
    shaft = rot_y(np.radians(6.0))  # ShftTilt -6 deg
    assert np.allclose(np.array(turns[-1][0]).reshape(3, 3, order="F"), shaft @ rot_x(azimuth), atol=1e-5)

    # the three lines, 50 segments each, from the anchor to the fairlead on the platform
    t, lines = column(timed["/world/mooring"], "LineStrips3D:strips")
    assert np.allclose(t, frames) and [len(s) for s in lines[-1]] == [51, 51, 51]
    assert all(s[0][2] < -190.0 and -20.0 < s[-1][2] < 0.0 for s in lines[-1])


def test_a_view_target_must_be_live_an_rrd_file_or_a_url():
    from orcawind.view import rerun_observer

    with pytest.raises(OrcawindError, match="FILE.rrd"):
        rerun_observer("run.mcap")


def test_without_rerun_the_option_says_how_to_install_it(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "rerun", None)  # import rerun fails
    case = write_case(tmp_path, CASE)
    assert orcawind.cli.main(["run", str(case), "--rerun", str(tmp_path / "x.rrd")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and 'pip install "orcawind[view]"' in err


def test_the_view_draws_every_rotor_on_a_shared_hull(tmp_path):
    """The dual rotor: one hull, two NREL 5 MW rotors where the case puts them, each turning by its own
    Azimuth channel, and the hull's three lines."""
    rrd = tmp_path / "dual.rrd"
    case = ROOT / "examples" / "dual_rotor" / "case.toml"
    done = cli("run", str(case), "--tmax", "1", "--set", "environment.wind.kind=steady",
               "--out", str(tmp_path / "dual.mcap"), "--rerun", str(rrd))  # fmt: skip
    assert done.returncode == 0, done.stderr
    static, timed = read_rrd(rrd)
    assert "/world/hull/hull" in static
    for name, y in (("T1", 70.0), ("T2", -70.0)):
        where = static[f"/world/hull/{name}"][0].column("Transform3D:translation")[0].as_py()
        assert np.allclose(where, [0.0, y, 15.0])
        blades = static[f"/world/hull/{name}/rotor/blades"][0].column("LineStrips3D:strips")[0].as_py()
        assert len(blades) == 3 and 60.0 < np.linalg.norm(blades[0][-1]) < 64.0  # the 5 MW's 63 m tip
        assert f"/world/hull/{name}/rotor" in timed
    t, lines = column(timed["/world/mooring"], "LineStrips3D:strips")
    assert len(lines[-1]) == 3


def test_the_view_draws_every_hull_turbine_and_line_of_a_shared_mooring(tmp_path):
    """examples/shared_mooring: two hulls 1500 m apart, each with its own turbine and two chains, and the
    line they share: both hulls where the case puts them (moving with their own states), both rotors on
    their hulls, and all five lines, the shared one spanning the gap between the hulls."""
    rrd = tmp_path / "shared.rrd"
    case = ROOT / "examples" / "shared_mooring" / "case.toml"
    done = cli("run", str(case), "--tmax", "1", "--out", str(tmp_path / "shared.mcap"), "--rerun", str(rrd))
    assert done.returncode == 0, done.stderr
    static, timed = read_rrd(rrd)
    for body, x in (("B1", 0.0), ("B2", 1500.0)):
        assert f"/world/{body}/hull" in static
        t, poses = column(timed[f"/world/{body}"], "Transform3D:translation")
        assert abs(poses[-1][0][0] - x) < 5.0  # about its own place, not the other's
    for turbine, body in (("T1", "B1"), ("T2", "B2")):
        assert f"/world/{body}/{turbine}/tower" in static and f"/world/{body}/{turbine}/rotor" in timed
    t, lines = column(timed["/world/mooring"], "LineStrips3D:strips")
    assert len(lines[-1]) == 5 and all(len(s) == 51 for s in lines[-1])
    spans = sorted(abs(s[-1][0] - s[0][0]) for s in lines[-1])
    assert 1300.0 < spans[-1] < 1500.0  # the shared line, fairlead to fairlead
