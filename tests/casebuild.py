"""Helpers for tests: case files, and the command line run as a user runs it."""

import subprocess
import sys
import tempfile
from pathlib import Path

import orcawind


def cli(*args, cwd=None, env=None):
    """`python -m orcawind ARGS`, from a neutral folder so that the installed package is the one run."""
    return subprocess.run(
        [sys.executable, "-m", "orcawind", *args],
        capture_output=True,
        text=True,
        cwd=cwd or tempfile.gettempdir(),
        env=env,
    )


def write_case(tmp_path: Path, text: str, name: str = "case.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def run_case(tmp_path: Path, text: str, overrides=()):
    return orcawind.simulate(orcawind.load_case(write_case(tmp_path, text), overrides))


def rotor_case(
    speed: float,
    motion: str = "",
    rpm: float = 5.69,
    pitch: float = 0.1,
    tmax: float = 60.0,
    wind_extra: str = "",
    turbine_extra: str = "",
    tower_flexible: bool = False,
    blade_flexible: bool = False,
) -> str:
    return f"""
[simulation]
tmax = {tmax}
dt_global = 0.2
dt_turbine = 0.02

[environment.wind]
speed = {speed}
reference_height = 150.0
{wind_extra}

[[bodies]]
name = "platform"
{motion}

[[turbines]]
name = "T1"
body = "platform"
rotor_speed = {rpm}
pitch = {pitch}
tower_flexible = {str(tower_flexible).lower()}  # rigid by default: the rotor's own physics, against closed forms
blade_flexible = {str(blade_flexible).lower()}
{turbine_extra}
"""
