"""A separately packaged plugin (examples/third_party_plugin) is installed and used from a case file."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from casebuild import cli

from orcawind.io.recording import read_recording

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "third_party_plugin"


@pytest.fixture(scope="module")
def plugin_env(tmp_path_factory):
    """The plugin pip-installed into its own folder, put on PYTHONPATH (the test environment stays as it was)."""
    target = tmp_path_factory.mktemp("site")
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--no-deps",
            "--no-build-isolation",
            "--no-index",
            "--target",
            str(target),
            str(EXAMPLE),
        ],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(target), env.get("PYTHONPATH", "")])
    return env


def orcawind(env, *args):
    return cli(*args, env=env)


def test_installed_plugin_is_listed(plugin_env):
    done = orcawind(plugin_env, "plugins")
    assert done.returncode == 0 and "spring-damper: Linear spring-damper" in done.stdout
    assert "spring_hydro" in done.stdout


def test_case_runs_with_the_plugin(plugin_env, tmp_path):
    out = tmp_path / "spring.mcap"
    done = orcawind(plugin_env, "run", str(EXAMPLE / "case.toml"), "--out", str(out), "--quiet")
    assert done.returncode == 0, done.stderr
    rec = read_recording(out).channels
    t = rec["Time"]
    surge = 2.0 * np.sin(2 * np.pi * t / 60.0)
    velocity = 2.0 * 2 * np.pi / 60.0 * np.cos(2 * np.pi * t / 60.0)
    # F = -k x - c v with the case's k = 1e5 N/m, c = 2e5 N s/m, against the prescribed motion
    assert np.allclose(rec["SprFx"], -1.0e5 * surge - 2.0e5 * velocity, rtol=1e-9, atol=1e-6)
    assert np.allclose(rec["SprMy"], 0.0) and rec["RtAeroFxh"].mean() > 1e6  # the rotor runs alongside


def test_unknown_option_of_the_plugin_is_reported(plugin_env, tmp_path):
    case = tmp_path / "bad.toml"
    case.write_text((EXAMPLE / "case.toml").read_text().replace("damping =", "dampning ="))
    done = orcawind(plugin_env, "validate", str(case))
    assert done.returncode == 2 and "bodies[0].hydro.dampning: unknown key" in done.stderr


def test_without_the_plugin_the_backend_is_unknown(tmp_path):
    done = cli("validate", str(EXAMPLE / "case.toml"))
    assert done.returncode == 2
    assert "bodies[0].hydro.backend: no hydro backend named 'spring-damper'" in done.stderr
