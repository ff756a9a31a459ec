"""Time integration of the free rigid bodies: generalized-alpha (implicit) and RK4 (explicit reference).

Each free body has six coordinates q = (x, y, z of its reference point, roll, pitch, yaw) with
R = Rz(yaw) Ry(pitch) Rx(roll), and the Newton-Euler equations about its reference point, with no
small-angle shortcut and its A_inf on the mass side. Those equations, and the generalized-alpha
step, are libhost's (`libhost/`); both integrators step the same equations, so they can be compared.
The loads come back from Python through a callback at every trial state."""

from __future__ import annotations

import os
import re
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from importlib.resources import files
from pathlib import Path

import cffi
import numpy as np

from .bodies import BodyState, MassProperties
from .errors import OrcawindError

# (t, states) -> forces and moments on every free body about its reference point, global frame
ForceFunction = Callable[[float, list[BodyState]], list[np.ndarray]]


class ConvergenceError(OrcawindError):
    """The implicit step did not converge."""


@cache
def _host() -> tuple[cffi.FFI, object]:
    folder = Path(str(files("orcawind") / "_lib"))
    block = re.search(r"/\* cffi-begin \*/(.*)/\* cffi-end \*/", (folder / "include" / "libhost.h").read_text(), re.S)
    ffi = cffi.FFI()
    ffi.cdef(block.group(1))
    return ffi, ffi.dlopen(os.environ.get("ORCAWIND_LIBHOST") or str(folder / "libhost.so"))


@dataclass
class FreeBody:
    """A body whose motion the host solves."""

    name: str
    origin: np.ndarray  # reference point at rest, global
    mass: MassProperties  # body frame: cm and inertia relative to the reference point (the frame's origin)
    added_mass: np.ndarray  # 6x6, global, constant (A_inf)


class BodySystem:
    """All free bodies stacked (q, qd, qdd of length 6 n), their state in arrays libhost shares."""

    def __init__(self, bodies: list[FreeBody], q0: np.ndarray, qd0: np.ndarray):
        ffi, lib = self._ffi, self._lib = _host()
        n = len(bodies)
        self.bodies = bodies
        self.q, self.qd, self.qdd = q0.astype(float).copy(), qd0.astype(float).copy(), np.zeros(6 * n)
        self.position, self.rotation = np.zeros((n, 3)), np.zeros((n, 3, 3))
        self.velocity, self.angular_velocity, self.angular_acceleration = (np.zeros((n, 3)) for _ in range(3))
        self.forces = np.zeros((n, 6))
        self.reactions = np.zeros((n, 6))  # held over a step, balanced with the inertia (lh_bind_reactions)
        origin = np.concatenate([b.origin for b in bodies]).astype(float)
        mass = np.array([b.mass.mass for b in bodies], float)
        cm = np.concatenate([b.mass.cm for b in bodies]).astype(float)
        inertia = np.concatenate([b.mass.about(np.zeros(3)).ravel() for b in bodies])
        added = np.concatenate([np.asarray(b.added_mass, float).ravel() for b in bodies])
        error = ffi.new("char[]", 256)
        handle = lib.lh_create(n, *(self._pointer(a) for a in (origin, mass, cm, inertia, added)), error, 256)
        if handle == ffi.NULL:
            raise OrcawindError(f"free bodies: {ffi.string(error).decode()}")
        self._handle = ffi.gc(handle, lib.lh_destroy)
        arrays = (self.q, self.qd, self.qdd, self.position, self.rotation, self.velocity)
        arrays += (self.angular_velocity, self.angular_acceleration, self.forces)
        self.check(lib.lh_bind(self._handle, *(self._pointer(a) for a in arrays)))
        self.check(lib.lh_bind_reactions(self._handle, self._pointer(self.reactions)))
        self.check(lib.lh_place(self._handle))  # the states of (q0, qd0), before any loads

    def _pointer(self, array: np.ndarray):
        return self._ffi.cast("double*", self._ffi.from_buffer(array))

    def check(self, status: int) -> None:
        if status != 0:
            message = self._ffi.string(self._lib.lh_last_error(self._handle)).decode()
            raise (ConvergenceError if status == 2 else OrcawindError)(message)

    def states(self, accelerations: bool = False) -> list[BodyState]:
        """The bodies as libhost last placed them (a trial state, or the committed one)."""
        out = []
        for i in range(len(self.bodies)):
            s = BodyState(
                self.position[i].copy(),
                self.rotation[i].copy(),
                self.velocity[i].copy(),
                self.angular_velocity[i].copy(),
                euler=self.q[6 * i + 3 : 6 * i + 6].copy(),
            )
            if accelerations:
                s.acceleration = self.qdd[6 * i : 6 * i + 3].copy()
                s.angular_acceleration = self.angular_acceleration[i].copy()
            out.append(s)
        return out

    def callback(self, forces: ForceFunction):
        """The loads as a libhost callback; an exception is kept and raised after the call."""
        self.failure: BaseException | None = None

        def call(_user, t: float) -> int:
            try:
                self.forces[:] = forces(t, self.states())
                return 0
            except BaseException as exc:  # noqa: BLE001 -- carried across the C frames
                self.failure = exc
                return 1

        return self._ffi.callback("lh_forces_fn", call)

    def call(self, function, *args) -> None:
        status = function(self._handle, *args)
        if self.failure is not None:
            raise self.failure
        self.check(status)

    ARRAYS = (
        "q",
        "qd",
        "qdd",
        "position",
        "rotation",
        "velocity",
        "angular_velocity",
        "angular_acceleration",
        "forces",
        "reactions",
    )

    def arrays(self) -> dict[str, np.ndarray]:
        """The arrays libhost shares, copied: the bodies' state between steps (for a checkpoint)."""
        return {name: getattr(self, name).copy() for name in self.ARRAYS}

    def set_arrays(self, saved: dict[str, np.ndarray]) -> None:
        for name in self.ARRAYS:
            target = getattr(self, name)
            if name not in saved:
                raise OrcawindError(f"free bodies: the checkpoint holds no {name} (an older orcawind wrote it)")
            if saved[name].shape != target.shape:
                raise OrcawindError(
                    f"free bodies: a saved {name} of shape {saved[name].shape}, expected {target.shape}"
                )
            target[...] = saved[name]  # in place: libhost holds pointers to these arrays


class GeneralizedAlpha:
    """Chung & Hulbert (1993) with force averaging; spectral radius rho_inf in [0, 1] sets the
    high-frequency dissipation (1: none, second order either way). Modified Newton with an iteration
    matrix from the mass and the backends' stiffness and damping estimates; converged when the
    correction is below `tolerance` times the acceleration (2-norms), the evaluated state then being
    the step's end."""

    def __init__(self, rho_inf: float = 0.8, tolerance: float = 1e-4, max_iter: int = 20):
        self.rho_inf, self.tolerance, self.max_iter = rho_inf, tolerance, max_iter
        self.iterations = 0

    def start(self, system: BodySystem, t: float, forces: ForceFunction) -> None:
        system.check(system._lib.lh_set_scheme(system._handle, self.rho_inf, self.tolerance, self.max_iter))
        self._callback = system.callback(forces)
        system.call(system._lib.lh_start, t, self._callback, system._ffi.NULL)

    def save(self, system: BodySystem) -> np.ndarray:
        """What the scheme carries between steps besides the body arrays: libhost's force-averaging history."""
        state = np.zeros(system._lib.lh_state_size(system._handle))
        system.check(system._lib.lh_save_state(system._handle, system._pointer(state), len(state)))
        return state

    def resume(self, system: BodySystem, forces: ForceFunction, state: np.ndarray) -> None:
        """Continue from a saved state (in place of start): the body arrays already set."""
        system.check(system._lib.lh_set_scheme(system._handle, self.rho_inf, self.tolerance, self.max_iter))
        state = np.ascontiguousarray(state, float)
        system.check(system._lib.lh_restore_state(system._handle, system._pointer(state), len(state)))
        self._callback = system.callback(forces)

    def step(
        self, system: BodySystem, t: float, h: float, forces: ForceFunction, stiffness: np.ndarray, damping: np.ndarray
    ) -> None:
        k, c = np.ascontiguousarray(stiffness, float), np.ascontiguousarray(damping, float)
        system.call(system._lib.lh_step, t, h, system._pointer(k), system._pointer(c), self._callback, system._ffi.NULL)
        self.iterations = system._lib.lh_iterations(system._handle)


class RungeKutta4:
    """The classical explicit fourth-order scheme on (q, qd): the small-step reference."""

    iterations = 4

    def start(self, system: BodySystem, t: float, forces: ForceFunction) -> None:
        self._callback = system.callback(forces)
        self._accelerations(system, t, system.q.copy(), system.qd.copy())

    def save(self, system: BodySystem) -> np.ndarray:
        return np.zeros(0)  # explicit: the body arrays are the whole state

    def resume(self, system: BodySystem, forces: ForceFunction, state: np.ndarray) -> None:
        self._callback = system.callback(forces)

    def _accelerations(self, system: BodySystem, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        system.q[:], system.qd[:] = q, qd
        system.call(system._lib.lh_accelerations, t, self._callback, system._ffi.NULL)
        return system.qdd.copy()

    def step(
        self, system: BodySystem, t: float, h: float, forces: ForceFunction, stiffness: np.ndarray, damping: np.ndarray
    ) -> None:
        q, v = system.q.copy(), system.qd.copy()
        k1q, k1v = v, self._accelerations(system, t, q, v)
        k2q, k2v = v + 0.5 * h * k1v, self._accelerations(system, t + 0.5 * h, q + 0.5 * h * k1q, v + 0.5 * h * k1v)
        k3q, k3v = v + 0.5 * h * k2v, self._accelerations(system, t + 0.5 * h, q + 0.5 * h * k2q, v + 0.5 * h * k2v)
        k4q, k4v = v + h * k3v, self._accelerations(system, t + h, q + h * k3q, v + h * k3v)
        q_end = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
        v_end = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        self._accelerations(system, t + h, q_end, v_end)  # leaves the end state and its accelerations bound
