"""The command line: run writes a recording and prints statistics; stats reads it back."""

import json

import numpy as np
from casebuild import cli, rotor_case, write_case

import orcawind
from orcawind.io.recording import read_recording


def test_run_records_and_stats_reads_back(tmp_path):
    path = write_case(tmp_path, rotor_case(8.0, tmax=4.0))
    out = tmp_path / "run.mcap"
    done = cli("run", str(path), "--out", str(out), "--set", "turbines.T1.pitch=1.5")
    assert done.returncode == 0, done.stderr
    assert "RtAeroFxh" in done.stdout and "wrote" in done.stdout
    rec = read_recording(out)
    assert rec.units["RotSpeed"] == "rpm" and rec.units["RtAeroFxh"] == "N" and rec.units["PtfmPitch"] == "deg"
    assert np.allclose(rec.channels["Time"], np.arange(0, 4.0001, 0.2))
    assert np.allclose(rec.channels["BldPitch1"], 1.5)
    assert rec.case["turbines"][0]["pitch"] == 1.5  # the resolved case travels with the recording
    stats = json.loads(cli("stats", str(out), "--json").stdout)
    direct = orcawind.simulate(orcawind.load_case(path, ["turbines.T1.pitch=1.5"]))
    for name in ("RtAeroFxh", "RtAeroPwr", "RotSpeed"):
        assert set(stats[name]) == {"min", "max", "mean", "std"}
        assert np.isclose(stats[name]["mean"], direct[name].mean(), rtol=1e-12)
        assert np.isclose(stats[name]["std"], direct[name].std(), rtol=1e-9, atol=1e-9)


def test_tmax_option_and_default_output_name(tmp_path):
    path = write_case(tmp_path, rotor_case(8.0, tmax=100.0), "short.toml")
    done = cli("run", str(path), "--tmax", "1", "--quiet", cwd=tmp_path)
    assert done.returncode == 0 and done.stdout == ""
    assert read_recording(tmp_path / "short.mcap").channels["Time"][-1] == 1.0


def test_output_channel_selection(tmp_path):
    text = rotor_case(8.0, tmax=1.0) + '\n[output]\nchannels = ["RtAeroFxh", "RotSpeed"]\n'
    result = orcawind.simulate(orcawind.load_case(write_case(tmp_path, text)))
    assert list(result.channels) == ["Time", "RtAeroFxh", "RotSpeed"]
    bad = write_case(tmp_path, text.replace('"RotSpeed"', '"RotSped"'), "bad.toml")
    done = cli("run", str(bad), "--quiet", cwd=tmp_path)
    assert done.returncode == 2 and "output.channels: unknown channel(s) ['RotSped']" in done.stderr


def test_stats_on_bad_file(tmp_path):
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file")
    done = cli("stats", str(junk))
    assert done.returncode == 2 and "junk.mcap: not a readable MCAP recording" in done.stderr


def test_plugins_lists_first_party_backends():
    done = cli("plugins")
    assert done.returncode == 0
    assert "bem: Rigid rotor" in done.stdout
    assert "aero_bem" in done.stdout and "control_rosco" in done.stdout


def test_export_turbine_roundtrip(tmp_path):
    """A C host's model file gives the same rotor as the in-memory model."""
    from orcawind.libfast import Turbine

    path = write_case(tmp_path, rotor_case(8.0, tmax=1.0))
    model_file = tmp_path / "iea15.turbine"
    done = cli("export-turbine", str(path), "-o", str(model_file))
    assert done.returncode == 0, done.stderr
    a = Turbine(model_file.read_text())
    from orcawind_aero_bem import turbine_model

    case = orcawind.load_case(path)
    b = Turbine(turbine_model(case.turbines[0].backend.options, case.directory, case.dt_turbine).to_text())
    for t in (a, b):
        t.kinematics[2] = 15.0
        t.set_wind_steady(8.0, 150.0, 0.0)
        t.set_rotor_speed(0.6)
        t.start(0.0)
    assert np.array_equal(a.outputs, b.outputs)


def test_keys_reference_is_current():
    """docs/case-file.md is what `orcawind keys` prints."""
    from pathlib import Path

    doc = Path(__file__).resolve().parents[1] / "docs" / "case-file.md"
    assert doc.read_text() == cli("keys").stdout


def test_plot_writes_a_png(tmp_path):
    path = write_case(tmp_path, rotor_case(8.0, tmax=2.0))
    out = tmp_path / "run.mcap"
    assert cli("run", str(path), "--out", str(out), "--quiet").returncode == 0
    png = tmp_path / "thrust.png"
    done = cli("plot", str(out), "RtAeroFxh", "RtAeroPwr", "-o", str(png))
    assert done.returncode == 0, done.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    done = cli("plot", str(out), "RtAeroFx", "-o", str(png))
    assert done.returncode == 2 and "no channel(s) ['RtAeroFx']" in done.stderr
