"""Bad case files: one clear line naming file, key and value, and a non-zero exit."""

import re

import pytest
from casebuild import cli, rotor_case, write_case

import orcawind
from orcawind.errors import CaseError

GOOD = rotor_case(8.0, tmax=1.0)


@pytest.mark.parametrize(
    "text, expected",
    [
        (GOOD.replace("tmax = 1.0", "tmax = 1.0\nt_max = 3"), r"simulation\.t_max: unknown key"),
        (
            GOOD.replace("tmax = 1.0", 'tmax = "long"'),
            r"simulation\.tmax: expected a positive number \(s\), got 'long'",
        ),
        (
            GOOD.replace("dt_global = 0.2", "dt_global = -0.2"),
            r"simulation\.dt_global: expected a positive number \(s\), got -0\.2",
        ),
        (GOOD.replace("dt_turbine = 0.02", "dt_turbine = 0.5"), r"simulation\.dt_turbine: expected <= dt_global"),
        (
            GOOD.replace("speed = 8.0", "speed = -3"),
            r"environment\.wind\.speed: expected a number >= 0 \(m/s\), got -3",
        ),
        (GOOD.replace('body = "platform"', 'body = "hull"'), r"turbines\[0\]\.body: no body named 'hull'"),
        (
            GOOD.replace("rotor_speed = 5.69", "rotor_speed = true"),
            r"turbines\[0\]\.rotor_speed: expected a number \(rpm\), got True",
        ),
        (GOOD + '\n[[bodies]]\nname = "platform"\n', r"bodies: body names must be unique"),
        (
            GOOD.replace('name = "T1"', 'name = "T1"\nbackend = "vortex"'),
            r"turbines\[0\]\.backend: no turbine backend named 'vortex' \(available: bem",
        ),
        (GOOD + "\n[solver]\nx = 1\n", r"solver: unknown section"),
        (
            GOOD.replace('name = "T1"', 'name = "T1"\nmodel = "missing/turbine.fst"'),
            r"turbines\[0\]\.model: no such OpenFAST deck .*missing/turbine\.fst",
        ),
        (
            GOOD.replace('name = "platform"', 'name = "platform"\n[bodies.motion]\nperiod = [1, 2]', 1),
            r"bodies\[0\]\.motion\.period: expected a list of 6 numbers >= 0 \(s\), got \[1, 2\]",
        ),
        ("[simulation\ntmax = 3", r"not valid TOML"),
    ],
)
def test_bad_case_gives_one_line_and_exit_2(tmp_path, text, expected):
    path = write_case(tmp_path, text)
    for command in ("validate", "run"):
        done = cli(command, str(path), *(["--quiet"] if command == "run" else []), cwd=tmp_path)
        assert done.returncode == 2, done.stderr
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and "Traceback" not in done.stderr, done.stderr
        assert lines[0].startswith(f"orcawind: error: {path}: ")
        assert re.search(expected, lines[0]), lines[0]
    assert not list(tmp_path.glob("*.mcap"))  # nothing half-written for a refused case


def test_missing_case_file(tmp_path):
    done = cli("run", str(tmp_path / "nothere.toml"))
    assert (
        done.returncode == 2
        and done.stderr.strip() == f"orcawind: error: {tmp_path / 'nothere.toml'}: no such case file"
    )


@pytest.mark.parametrize(
    "override, expected",
    [
        ("simulation.tmax=-5", r"simulation\.tmax: expected a positive number \(s\), got -5"),
        ("turbines.T9.pitch=2", r"--set turbines\.T9\.pitch: no item 'T9' in turbines"),
        ("simulation.tmax", r"--set simulation\.tmax: expected section\.key=value"),
        ("environment.wind.speed=[1, 2]", r"only scalar keys can be set"),
    ],
)
def test_bad_overrides(tmp_path, override, expected):
    with pytest.raises(CaseError, match=expected):
        orcawind.load_case(write_case(tmp_path, GOOD), [override])


def test_overrides_by_name_index_and_type(tmp_path):
    path = write_case(tmp_path, GOOD)
    case = orcawind.load_case(path, ["turbines.T1.pitch=3", "turbines.0.rotor_speed=6", "simulation.tmax=2"])
    opts = case.turbines[0].backend.options
    assert (opts["pitch"], opts["rotor_speed"], case.tmax) == (3.0, 6.0, 2.0)
    done = cli("validate", str(path), "--set", "environment.wind.speed=9")
    assert done.returncode == 0 and "OK" in done.stdout
