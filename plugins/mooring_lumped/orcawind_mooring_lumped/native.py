"""cffi (ABI mode) binding of liblumped; the declarations are read from its installed header."""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import cache
from importlib.resources import files
from pathlib import Path

import cffi
import numpy as np

from orcawind import cabi
from orcawind.errors import OrcawindError
from orcawind.integrate import Kernel, address

FIXED, COUPLED, FREE = 0, 1, 2
IMPLICIT, EXPLICIT = 0, 1
WINCH_MODES = {"fixed": 0, "payout": 1, "tension": 2}


class MooringError(OrcawindError):
    """liblumped refused an input or could not solve."""


def _lib_dir() -> Path:
    return Path(str(files("orcawind_mooring_lumped") / "_lib"))


@cache
def _load() -> tuple[cffi.FFI, object]:
    library = os.environ.get("ORCAWIND_LIBLUMPED") or _lib_dir() / "liblumped.so"
    return cabi.load(_lib_dir() / "include" / "lumped.h", library)


@dataclass
class Environment:
    gravity: float
    water_density: float
    depth: float
    seabed_stiffness: float = 3.0e6  # Pa/m, MoorDyn's default kbot
    seabed_damping: float = 3.0e5  # Pa s/m, MoorDyn's default cbot
    current: tuple[float, float, float] = (0.0, 0.0, 0.0)
    seabed_slope: tuple[float, float] = (0.0, 0.0)  # dz/dx, dz/dy
    friction: tuple[float, float] = (0.0, 0.0)  # Coulomb coefficients across and along the line
    slip_velocity: float = 0.01  # m/s


@dataclass
class PointSpec:
    kind: int  # FIXED, COUPLED or FREE
    position: tuple[float, float, float]
    mass: float = 0.0
    volume: float = 0.0
    drag_area: float = 0.0
    added_mass: float = 0.0


@dataclass
class LineSpec:
    point_a: int
    point_b: int
    segments: int
    length: float
    diameter: float
    mass_per_length: float
    ea: float
    damping: float  # BA (N s); negative: a damping ratio
    cd: float
    ca: float
    cd_axial: float
    ca_axial: float
    strain: tuple[float, ...] = ()  # an optional tension-strain table
    tension: tuple[float, ...] = ()


class LumpedSystem:
    """One liblumped system; arrays in and out are numpy, (n, 3) for points."""

    def __init__(self, environment: Environment, points: list[PointSpec], lines: list[LineSpec]):
        ffi, lib = self._ffi, self._lib = _load()
        env = ffi.new("lm_environment*")
        for name in ("gravity", "water_density", "depth", "seabed_stiffness", "seabed_damping"):
            setattr(env, name, getattr(environment, name))
        env.current = list(environment.current)
        env.seabed_slope, env.friction = list(environment.seabed_slope), list(environment.friction)
        env.slip_velocity = environment.slip_velocity
        cpoints = ffi.new("lm_point[]", len(points))
        for c, p in zip(cpoints, points):
            c.kind, c.position = p.kind, list(p.position)
            c.mass, c.volume, c.drag_area, c.added_mass = p.mass, p.volume, p.drag_area, p.added_mass
        clines = ffi.new("lm_line[]", len(lines))
        tables = []  # alive until lm_create has copied them
        for c, line in zip(clines, lines):
            for name in LineSpec.__dataclass_fields__:
                if name not in ("strain", "tension"):
                    setattr(c, name, getattr(line, name))
            if len(line.strain):
                tables += [ffi.new("double[]", list(line.strain)), ffi.new("double[]", list(line.tension))]
                c.strain, c.tension, c.table_points = tables[-2], tables[-1], len(line.strain)
        error = ffi.new("char[]", 512)
        handle = lib.lm_create(env, cpoints, len(points), clines, len(lines), error, 512)
        if handle == ffi.NULL:
            raise MooringError(ffi.string(error).decode())
        self._handle = ffi.gc(handle, lib.lm_destroy)
        self.lines = lines
        self.coupled = [i for i, p in enumerate(points) if p.kind == COUPLED]
        n = len(self.coupled)
        # the buffers every step passes, with their pointers made once (a cffi cast costs more than the call)
        self._positions, self._positions_c = self._shared((n, 3))
        self._velocities, self._velocities_c = self._shared((n, 3))
        self._forces, self._forces_c = self._shared((n, 3))
        self._stiffness, self._stiffness_c = self._shared((3 * n, 3 * n))
        self._end_a, self._end_a_c = self._shared(3)
        self._end_b, self._end_b_c = self._shared(3)
        self._scratch = {}

    def _check(self, status: int, what: str) -> None:
        if status != 0:
            raise MooringError(f"mooring {what}: {self._ffi.string(self._lib.lm_last_error(self._handle)).decode()}")

    def _pointer(self, array: np.ndarray):
        return self._ffi.cast("double*", self._ffi.from_buffer(array))

    def _shared(self, shape) -> tuple[np.ndarray, object]:
        array = np.zeros(shape)
        return array, self._pointer(array)

    def add_winch(
        self, path: list[int], mode: str, ea: float = 0.0, damping: float = 0.0, length: float = 0.0, value: float = 0.0
    ) -> int:
        """A winch wire over `path` (point indices: drum, pulleys, end); `value` is the payout rate
        (m/s) or the tension (N) by mode. Returns its index."""
        index = self._ffi.new("int*")
        cpath = self._ffi.new("int[]", list(path))
        status = self._lib.lm_add_winch(
            self._handle, cpath, len(path), WINCH_MODES[mode], ea, damping, length, value, index
        )
        self._check(status, "winch")
        return index[0]

    def winch_state(self, winch: int) -> tuple[float, float, float]:
        """Tension (N), unstretched and geometric length (m)."""
        out = [self._ffi.new("double*") for _ in range(3)]
        self._check(self._lib.lm_winch_state(self._handle, winch, *out), "winch state")
        return out[0][0], out[1][0], out[2][0]

    def set_waves(self, omega: np.ndarray, amplitude: np.ndarray, phase: np.ndarray, direction: float) -> None:
        """Airy waves on the lines and points (components as orcawind's WaveComponents)."""
        arrays = [self._ffi.new("double[]", list(map(float, a))) for a in (omega, amplitude, phase)]
        self._check(self._lib.lm_set_waves(self._handle, len(omega), *arrays, float(direction)), "waves")

    def set_scheme(self, scheme: int, parameter: float, tolerance: float) -> None:
        self._check(self._lib.lm_set_scheme(self._handle, scheme, parameter, tolerance), "scheme")

    def set_splitting(self, pieces: int, max_pieces: int) -> None:
        self._check(self._lib.lm_set_splitting(self._handle, pieces, max_pieces), "pieces")

    def set_coupled(self, positions: np.ndarray, velocities: np.ndarray) -> None:
        self._positions[:] = positions
        self._velocities[:] = velocities
        status = self._lib.lm_set_coupled(self._handle, self._positions_c, self._velocities_c)
        self._check(status, "coupled points")

    def statics(self, tolerance: float, max_iterations: int = 500) -> float:
        residual = self._ffi.new("double*")
        self._check(self._lib.lm_statics(self._handle, tolerance, max_iterations, residual), "statics")
        return residual[0]

    def step(self, h: float, commit: bool) -> None:
        self._check(self._lib.lm_step(self._handle, h, int(commit)), "step")

    def commit(self) -> None:
        self._check(self._lib.lm_commit(self._handle), "commit")

    def coupled_forces(self) -> np.ndarray:
        self._check(self._lib.lm_coupled_forces(self._handle, self._forces_c), "forces")
        return self._forces.copy()

    def coupled_stiffness(self, dynamic: bool = False, h: float = 0.0) -> np.ndarray:
        status = self._lib.lm_coupled_stiffness(self._handle, int(dynamic), h, self._stiffness_c)
        self._check(status, "stiffness")
        return self._stiffness.copy()

    def _buffer(self, key: str, shape: tuple[int, ...]) -> np.ndarray:
        if key not in self._scratch:
            self._scratch[key] = np.zeros(shape)
        return self._scratch[key]

    def line_nodes(self, line: int) -> np.ndarray:
        out = self._buffer(f"nodes{line}", (self.lines[line].segments + 1, 3))
        self._check(self._lib.lm_line_nodes(self._handle, line, self._pointer(out)), "line nodes")
        return out.copy()

    def line_tensions(self, line: int) -> np.ndarray:
        out = self._buffer(f"tensions{line}", (self.lines[line].segments,))
        self._check(self._lib.lm_line_tensions(self._handle, line, self._pointer(out)), "line tensions")
        return out.copy()

    def line_end_forces(self, line: int) -> tuple[np.ndarray, np.ndarray]:
        status = self._lib.lm_line_end_forces(self._handle, line, self._end_a_c, self._end_b_c)
        self._check(status, "end forces")
        return self._end_a.copy(), self._end_b.copy()

    def point_state(self, point: int) -> tuple[np.ndarray, np.ndarray]:
        x, v = np.zeros(3), np.zeros(3)
        self._check(self._lib.lm_point_state(self._handle, point, self._pointer(x), self._pointer(v)), "point state")
        return x, v

    def energy(self) -> tuple[float, float]:
        """Kinetic and potential energy (J) at the last step's end."""
        kinetic, potential = self._ffi.new("double*"), self._ffi.new("double*")
        self._check(self._lib.lm_energy(self._handle, kinetic, potential), "energy")
        return kinetic[0], potential[0]

    def save_state(self) -> np.ndarray:
        """The committed state (lm_save_state), between steps."""
        size = self._ffi.new("int*")
        self._check(self._lib.lm_save_state(self._handle, self._ffi.NULL, size), "save state")
        state = np.zeros(size[0])
        self._check(self._lib.lm_save_state(self._handle, self._pointer(state), size), "save state")
        return state

    def restore_state(self, state: np.ndarray) -> None:
        state = np.ascontiguousarray(state, float)
        self._check(self._lib.lm_restore_state(self._handle, self._pointer(state), len(state)), "restore state")

    @property
    def iterations(self) -> int:
        return self._lib.lm_iterations(self._handle)

    def coupling(self, bodies: int, body: list[int], local: np.ndarray) -> Coupling:
        """The system on the host's bodies as a libhost kernel (lumped.h's lm_coupling): coupled point i
        fixed to libhost body body[i] at local[i] (body frame)."""
        return Coupling(self, bodies, body, local)


class Coupling:
    """A LumpedSystem stepped by the host's Newton iterations from inside libhost (lm_coupling_loads)."""

    def __init__(self, system: LumpedSystem, bodies: int, body: list[int], local: np.ndarray):
        ffi, lib = self._ffi, self._lib = system._ffi, system._lib
        self.system = system  # the coupling points into it
        local = np.ascontiguousarray(local, float).reshape(-1, 3)
        error = ffi.new("char[]", 256)
        handle = lib.lm_coupling_create(
            system._handle, bodies, ffi.new("int[]", body), system._pointer(local), error, 256
        )
        if handle == ffi.NULL:
            raise MooringError(f"mooring coupling: {ffi.string(error).decode()}")
        self._handle = ffi.gc(handle, lib.lm_coupling_destroy)
        self._x, self._v, self._t = np.zeros((len(body), 3)), np.zeros((len(body), 3)), ffi.new("double*")

    def kernel(self) -> Kernel:
        ffi, lib = self._ffi, self._lib
        return Kernel(
            address(ffi, lib.lm_coupling_loads), address(ffi, lib.lm_coupling_error), address(ffi, self._handle), self
        )

    def last(self) -> tuple[float, np.ndarray, np.ndarray]:
        """Its last trial step: the time (NaN: none) and the coupled points' positions and velocities."""
        x, v = self.system._pointer(self._x), self.system._pointer(self._v)
        self._lib.lm_coupling_last(self._handle, self._t, x, v)
        return self._t[0], self._x.copy(), self._v.copy()
