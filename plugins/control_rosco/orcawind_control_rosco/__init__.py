"""Turbine controllers: ROSCO through the Bladed DISCON interface, and a simple baseline in Python.

A controller backend is attached to its turbine's libfast instance: libfast calls it every
communication interval with the turbine's sensors and applies its torque and pitch demands.
"""

from __future__ import annotations

import re
import shutil
import tempfile
from pathlib import Path

import numpy as np

from orcawind.io.data import discon_library, resolve
from orcawind.io.turbine_model import TurbineModel
from orcawind.libfast import Turbine
from orcawind.plugins import BackendContext, BackendSpec, hookimpl
from orcawind.schema import Option

ROSCO_OPTIONS = {
    "library": Option("string", "", "Bladed-style controller library; default: ROSCO from the rosco wheel"),
    "infile": Option("string", "", "controller input file (DISCON.IN); default: the deck's ServoDyn DLL_InFile"),
    "dt": Option(
        "number", None, "communication interval; default: the deck's DLL_DT, else the turbine step", "s", positive=True
    ),
    "logging_level": Option(
        "integer", 0, "ROSCO's LoggingLevel; > 0 writes <turbine>.RO.dbg* in the working directory", minimum=0
    ),
}


def prepare_infile(original: Path, folder: Path, logging_level: int) -> Path:
    """A copy of DISCON.IN in `folder` with its relative file paths made absolute and LoggingLevel set,
    so the controller runs from any working directory and the user's file stays as it is."""
    base = original.parent
    lines = []
    for line in original.read_text(errors="replace").splitlines():
        if re.match(r"^\s*\S+\s+!\s*LoggingLevel\b", line):
            line = re.sub(r"^(\s*)\S+", rf"\g<1>{logging_level}", line, count=1)
        quoted = re.match(r'^(\s*)"([^"]+)"(.*)$', line)
        if quoted and not Path(quoted.group(2)).is_absolute() and (base / quoted.group(2)).exists():
            line = f'{quoted.group(1)}"{(base / quoted.group(2)).resolve()}"{quoted.group(3)}'
        lines.append(line)
    copy = folder / original.name
    copy.write_text("\n".join(lines) + "\n")
    return copy


class Rosco:
    """ROSCO (or any Bladed-style DLL), one private copy of the library per turbine."""

    def __init__(self, ctx: BackendContext):
        self.ctx = ctx
        self._folder: Path | None = None

    def attach(self, turbine: Turbine, model: TurbineModel) -> None:
        opts = self.ctx.options
        library = resolve(opts["library"], self.ctx.case_dir) if opts["library"] else discon_library()
        infile = resolve(opts["infile"], self.ctx.case_dir) if opts["infile"] else Path(model.controller_infile)
        if not infile.is_file():
            raise self.ctx.error("infile", f"no such controller input file {str(infile)!r}")
        self._folder = Path(tempfile.mkdtemp(prefix="orcawind-controller-"))
        try:
            prepared = prepare_infile(infile, self._folder, opts["logging_level"])
            # ROSCO names its files after avcOUTNAME up to its last dot, as OpenFAST passes "<case>.SrvD"
            name = f"{self.ctx.name}.SrvD"
            outname = (Path.cwd() if opts["logging_level"] > 0 else self._folder) / name
            dt = opts["dt"] if opts["dt"] is not None else model.controller_dt
            turbine.set_controller_bladed(library, prepared, outname, dt)
        except BaseException:
            self.finalize()
            raise

    def finalize(self) -> None:
        if self._folder is not None:
            shutil.rmtree(self._folder, ignore_errors=True)
            self._folder = None


# A variable-speed, pitch-regulated baseline (Jonkman et al. 2009, NREL/TP-500-38060, section 7),
# with defaults for the IEA 15 MW: rated speed and torque from ServoDyn's VS_RtGnSp / VS_RtTq and
# ROSCO's VS_RefSpd; the optimal-mode gain from ServoDyn's VS_Rgn2K; the pitch PI gains and their
# gain schedule fitted to ROSCO's PC_GS_KP / PC_GS_KI at 0.062 and 0.197 rad (DISCON.IN, rosco 2.10.6).
BASELINE_OPTIONS = {
    "rated_speed": Option("number", 7.56, "rated generator speed", "rpm", positive=True),
    "rated_torque": Option("number", 1.97868e7, "rated generator torque (high-speed shaft)", "N-m", positive=True),
    "optimal_gain": Option(
        "number", 3.43357e5, "region-2 torque constant, torque = k * speed^2", "N-m/rpm^2", positive=True
    ),
    "kp": Option("number", 1.877, "pitch proportional gain at zero pitch", "s", minimum=0.0),
    "ki": Option("number", 0.196, "pitch integral gain at zero pitch", "-", minimum=0.0),
    "gain_doubling_pitch": Option(
        "number", 5.53, "pitch at which the pitch sensitivity doubles (gain schedule)", "deg", positive=True
    ),
    "min_pitch": Option("number", 0.0, "fine pitch", "deg"),
    "max_pitch": Option("number", 90.0, "feathered pitch", "deg"),
    "max_pitch_rate": Option("number", 2.0, "pitch rate limit", "deg/s", positive=True),
    "speed_filter": Option(
        "number", 0.25, "corner frequency of the low-pass filter on the measured generator speed", "Hz", positive=True
    ),
    "dt": Option("number", None, "communication interval; default: the turbine step", "s", positive=True),
}


class Baseline:
    """k * speed^2 torque below rated, constant torque above, gain-scheduled PI collective pitch.

    Written in Python on libfast's controller callback: the interface any Python controller uses."""

    def __init__(self, ctx: BackendContext):
        o = ctx.options
        rpm = np.pi / 30.0
        self.rated_speed = o["rated_speed"] * rpm
        self.rated_torque = o["rated_torque"]
        self.k = o["optimal_gain"] / rpm**2
        self.kp, self.ki = o["kp"], o["ki"]
        self.theta_k = np.radians(o["gain_doubling_pitch"])
        self.min_pitch, self.max_pitch = np.radians(o["min_pitch"]), np.radians(o["max_pitch"])
        self.max_rate = np.radians(o["max_pitch_rate"])
        self.dt = o["dt"] or 0.0
        self.corner = 2.0 * np.pi * o["speed_filter"]  # rad/s
        self.pitch = self.integral = self.speed = 0.0

    def attach(self, turbine: Turbine, model: TurbineModel) -> None:
        turbine.set_controller(self.control, self.dt)

    def control(self, io) -> int:
        # The measured speed through Jonkman's single-pole low-pass (section 7.1): the drivetrain's and the
        # blades' edgewise vibration would otherwise reach the torque and the pitch.
        if io.status == 0:
            self.speed = io.generator_speed
        else:
            alpha = np.exp(-self.corner * io.dt)
            self.speed = alpha * self.speed + (1.0 - alpha) * io.generator_speed
        speed = self.speed
        error = speed - self.rated_speed
        schedule = 1.0 / (1.0 + self.pitch / self.theta_k)
        if io.status == 0:  # start from the turbine's pitch, the integral matching it
            self.pitch = io.blade_pitch[0]
            schedule = 1.0 / (1.0 + self.pitch / self.theta_k)
            self.integral = (self.pitch / schedule - self.kp * error) / self.ki if self.ki > 0 else 0.0
        else:
            self.integral += error * io.dt
        demand = schedule * (self.kp * error + self.ki * self.integral)
        if demand < self.min_pitch or demand > self.max_pitch:  # anti-windup: hold the integral at the limit
            demand = float(np.clip(demand, self.min_pitch, self.max_pitch))
            self.integral = (demand / schedule - self.kp * error) / self.ki if self.ki > 0 else 0.0
        step = np.clip(demand - self.pitch, -self.max_rate * io.dt, self.max_rate * io.dt)
        self.pitch += float(step)
        above_rated = self.pitch > self.min_pitch + np.radians(1.0)
        torque = self.rated_torque if above_rated else min(self.k * speed**2, self.rated_torque)
        io.generator_torque_demand = torque
        for i in range(3):
            io.pitch_demand[i] = self.pitch
        return 0

    def finalize(self) -> None:
        pass


@hookimpl
def orcawind_backends() -> list[BackendSpec]:
    return [
        BackendSpec(
            "rosco",
            "controller",
            Rosco,
            ROSCO_OPTIONS,
            "ROSCO (or another Bladed-style DLL) through the DISCON interface, as ServoDyn calls it",
        ),
        BackendSpec(
            "baseline",
            "controller",
            Baseline,
            BASELINE_OPTIONS,
            "k*speed^2 torque, constant torque above rated, gain-scheduled PI pitch (Python)",
        ),
    ]
