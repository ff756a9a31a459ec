"""cffi (ABI mode) binding of libfast: the declarations are read from the installed header."""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from functools import cache
from importlib.resources import files
from pathlib import Path

import cffi
import numpy as np

from . import cabi
from .errors import LibfastError

KIN_SIZE = 24
LOADS_SIZE = 6


def _lib_dir() -> Path:
    return Path(str(files("orcawind") / "_lib"))


def header_path() -> Path:
    return _lib_dir() / "include" / "libfast.h"


def library_path() -> Path:
    """The installed libfast, or the one ORCAWIND_LIBFAST names (a sanitizer or debug build)."""
    override = os.environ.get("ORCAWIND_LIBFAST")
    return Path(override) if override else _lib_dir() / "libfast.so"


@cache
def _load() -> tuple[cffi.FFI, object]:
    return cabi.load(header_path(), library_path())


def ffi_lib() -> tuple[cffi.FFI, object]:
    """The cffi FFI object and the loaded library (for tests of the raw ABI)."""
    return _load()


def version() -> str:
    ffi, lib = _load()
    return ffi.string(lib.lf_version(ffi.NULL, ffi.NULL, ffi.NULL)).decode()


class Turbine:
    """One libfast instance with its bound arrays: `kinematics` in, `loads`/`outputs` out."""

    def __init__(self, model_text: str):
        ffi, lib = self._ffi, self._lib = _load()
        handle = ffi.new("lf_turbine **")
        err = ffi.new("char[1024]")
        data = model_text.encode()
        status = lib.lf_create(data, len(data), handle, err, len(err))
        if status != lib.LF_OK:
            raise LibfastError(status, ffi.string(err).decode())
        self._h = ffi.gc(handle[0], lib.lf_destroy)
        self.channels = [
            ffi.string(lib.lf_output_name(self._h, i)).decode() for i in range(lib.lf_output_count(self._h))
        ]
        self.units = [ffi.string(lib.lf_output_unit(self._h, i)).decode() for i in range(len(self.channels))]
        self.kinematics = np.zeros(KIN_SIZE)
        self.kinematics[3:12] = np.eye(3).ravel()
        self.loads = np.zeros(LOADS_SIZE)
        self.mean_loads = np.zeros(LOADS_SIZE)
        self.reaction = np.zeros(LOADS_SIZE)
        self.outputs = np.zeros(len(self.channels))
        self._check(lib.lf_bind_kinematics(self._h, ffi.cast("double *", ffi.from_buffer(self.kinematics))))
        self._check(lib.lf_bind_loads(self._h, ffi.cast("double *", ffi.from_buffer(self.loads))))
        self._check(lib.lf_bind_mean_loads(self._h, ffi.cast("double *", ffi.from_buffer(self.mean_loads))))
        self._check(lib.lf_bind_reaction(self._h, ffi.cast("double *", ffi.from_buffer(self.reaction))))
        self._check(
            lib.lf_bind_outputs(self._h, ffi.cast("double *", ffi.from_buffer(self.outputs)), len(self.outputs))
        )

    def _check(self, status: int) -> None:
        if status != 0:
            raise LibfastError(status, self._ffi.string(self._lib.lf_last_error(self._h)).decode())

    def set_time_step(self, dt: float) -> None:
        self._check(self._lib.lf_set_time_step(self._h, dt))

    def set_wind_steady(
        self, speed: float, ref_height: float, shear_exponent: float, direction: float = 0.0, upflow: float = 0.0
    ) -> None:
        self._check(self._lib.lf_set_wind_steady(self._h, speed, ref_height, shear_exponent, direction, upflow))

    def bind_wind_field(self, field, direction: float = 0.0) -> None:
        """A TurbSim-style full field (orcawind.environment.turbsim.FullField), kept alive here."""
        data = np.ascontiguousarray(field.velocity, dtype=np.float32)
        nt, nz, ny, _ = data.shape
        dy = float(field.y[1] - field.y[0]) if ny > 1 else 1.0
        dz = float(field.z[1] - field.z[0]) if nz > 1 else 1.0
        self._field = data  # libfast reads it in place
        pointer = self._ffi.cast("float *", self._ffi.from_buffer(data))
        self._check(
            self._lib.lf_bind_wind_field(
                self._h, pointer, nt, nz, ny, field.dt, float(field.y[0]), dy, float(field.z[0]), dz,
                field.mean_speed, direction, int(field.periodic), field.x_start,
            )
        )  # fmt: skip

    def set_wind_uniform(
        self, times, speeds, ref_height: float, shear_exponent: float, direction: float = 0.0, upflow: float = 0.0
    ) -> None:
        t = np.ascontiguousarray(times, dtype=float)
        v = np.ascontiguousarray(speeds, dtype=float)
        if t.shape != v.shape:
            raise ValueError("times and speeds differ in length")
        ffi = self._ffi
        self._check(
            self._lib.lf_set_wind_uniform(
                self._h,
                len(t),
                ffi.cast("double *", ffi.from_buffer(t)),
                ffi.cast("double *", ffi.from_buffer(v)),
                ref_height,
                shear_exponent,
                direction,
                upflow,
            )
        )

    def set_wind_probe(self, point: Sequence[float] | None = None) -> None:
        """Where Wind1VelX/Y/Z sample the wind: a fixed global point (m), or None for the moving hub."""
        at = self._ffi.NULL if point is None else [float(x) for x in point]
        self._check(self._lib.lf_set_wind_probe(self._h, at))

    def set_rotor_speed(self, omega: float) -> None:
        self._check(self._lib.lf_set_rotor_speed(self._h, omega))

    def set_blade_pitch(self, pitch) -> None:
        arr = np.ascontiguousarray(pitch, dtype=float)
        self._check(
            self._lib.lf_set_blade_pitch(self._h, self._ffi.cast("double *", self._ffi.from_buffer(arr)), len(arr))
        )

    def set_azimuth(self, azimuth: float) -> None:
        self._check(self._lib.lf_set_azimuth(self._h, azimuth))

    def set_controller_bladed(self, library: str, infile: str, outname: str, dt: float = 0.0) -> None:
        self._check(
            self._lib.lf_set_controller_bladed(
                self._h, str(library).encode(), str(infile).encode(), str(outname).encode(), dt
            )
        )

    def set_controller(self, control: Callable[[object], int], dt: float = 0.0) -> None:
        """A Python controller: `control(io)` reads the sensors of the `lf_controller_io` record and sets
        `io.generator_torque_demand` and `io.pitch_demand`; it returns 0 (or raises to stop the run)."""
        ffi = self._ffi

        def trampoline(_user, io):
            try:
                return int(control(io) or 0)
            except Exception as exc:  # carried out of C and raised again by step()
                self._callback_error = exc
                message = f"{type(exc).__name__}: {exc}".encode()[: ffi.sizeof(io.message) - 1]
                ffi.memmove(io.message, message + b"\0", len(message) + 1)
                return -1

        self._callback = ffi.callback("int(void *, lf_controller_io *)", trampoline)
        self._callback_error = None
        self._check(self._lib.lf_set_controller_callback(self._h, self._callback, ffi.NULL, dt))

    def set_pitch_actuator(
        self, kind: int, parameter: float = 0.0, damping: float = 0.0, rate_limit: float = 0.0
    ) -> None:
        self._check(self._lib.lf_set_pitch_actuator(self._h, kind, parameter, damping, rate_limit))

    def start(self, t0: float) -> None:
        self._run(self._lib.lf_start(self._h, t0))

    def step(self, t_end: float) -> None:
        self._run(self._lib.lf_step(self._h, t_end))

    def end(self) -> None:
        self._run(self._lib.lf_end(self._h))

    def _run(self, status: int) -> None:
        error = getattr(self, "_callback_error", None)
        if status != 0 and error is not None:
            self._callback_error = None
            raise error
        self._check(status)

    def save_state(self) -> bytes:
        """The instance's whole state (lf_save_state): for a checkpoint."""
        ffi, lib = self._ffi, self._lib
        size = ffi.new("size_t *")
        self._check(lib.lf_state_size(self._h, size))
        buffer = ffi.new("unsigned char[]", size[0])
        self._check(lib.lf_save_state(self._h, buffer, size[0]))
        return bytes(ffi.buffer(buffer, size[0]))

    def restore_state(self, state: bytes) -> None:
        """Continue from a saved state, in place of start (lf_restore_state; a controller is replayed)."""
        self._run(self._lib.lf_restore_state(self._h, state, len(state)))

    @property
    def time(self) -> float:
        return self._lib.lf_time(self._h)

    def load_sensitivity(self, span: float) -> np.ndarray:
        """lf_load_sensitivity: the tower's inertial reaction's 6x6 change with a step's target acceleration."""
        out = np.zeros((6, 6))
        ptr = self._ffi.cast("double *", self._ffi.from_buffer(out))
        self._check(self._lib.lf_load_sensitivity(self._h, span, ptr))
        return out

    def correct(self) -> None:
        """lf_correct: the kinematics array now holds the host's solved end state."""
        self._run(self._lib.lf_correct(self._h))

    def output(self, name: str) -> float:
        return float(self.outputs[self.channels.index(name)])

    def section_response(
        self, airfoil: int, mode: int, chord: float, dt: float, alpha, speed
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Cl, Cd, Cm of one blade section driven through the angles of attack `alpha` (rad) at the
        relative speeds `speed` (m/s), dt apart: mode 0 static, 3 Beddoes-Leishman, 6 Oye."""
        ffi = self._ffi
        alpha = np.ascontiguousarray(alpha, dtype=float)
        speed = np.ascontiguousarray(np.broadcast_to(speed, alpha.shape), dtype=float)
        out = [np.zeros_like(alpha) for _ in range(3)]
        ptr = [ffi.cast("double *", ffi.from_buffer(a)) for a in (alpha, speed, *out)]
        self._check(self._lib.lf_section_response(self._h, airfoil, mode, chord, dt, len(alpha), *ptr))
        return out[0], out[1], out[2]
