"""Time integration of the free rigid bodies: generalized-alpha (implicit) and RK4 (explicit reference).

Each free body has six coordinates q = (x, y, z of its reference point, roll, pitch, yaw) with
R = Rz(yaw) Ry(pitch) Rx(roll), and the Newton-Euler equations about its reference point, with no
small-angle shortcut and its A_inf on the mass side. Those equations, and the generalized-alpha
step, are libhost's (`libhost/`); both integrators step the same equations, so they can be compared.
At every trial state libhost adds the held loads, the weight and the native kernels' loads (backends
with a native library: their trial loads without Python) to what a Python callback gives for the rest."""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from importlib.resources import files
from pathlib import Path

import cffi
import numpy as np

from . import cabi
from .bodies import BodyState, MassProperties
from .errors import OrcawindError

# (t, group, states of the group's bodies) -> forces and moments on each of them about its reference point, global
ForceFunction = Callable[[float, int, list[BodyState]], list[np.ndarray]]


@dataclass
class Kernel:
    """A native load kernel for libhost (libhost.h's lh_kernel_fn): addresses of its functions and of its
    instance, and the object that owns them (kept alive as long as libhost may call them)."""

    loads: int  # lh_kernel_fn
    error: int  # lh_kernel_error_fn, 0: none
    user: int
    owner: object


def address(ffi: cffi.FFI, pointer) -> int:
    """A cdata pointer of any FFI as a plain address, for another FFI."""
    return int(ffi.cast("uintptr_t", pointer))


class ConvergenceError(OrcawindError):
    """The implicit step did not converge."""


@cache
def _host() -> tuple[cffi.FFI, object]:
    folder = Path(str(files("orcawind") / "_lib"))
    path = os.environ.get("ORCAWIND_LIBHOST") or str(folder / "libhost.so")
    ffi, lib = cabi.load(folder / "include" / "libhost.h", path)
    header = lib.LH_VERSION_MAJOR * 1000 + lib.LH_VERSION_MINOR
    if lib.lh_version() != header:
        found, wanted = divmod(lib.lh_version(), 1000), divmod(header, 1000)
        raise OrcawindError(f"{path}: libhost {found[0]}.{found[1]}, this orcawind needs {wanted[0]}.{wanted[1]}")
    return ffi, lib


@dataclass
class FreeBody:
    """A body whose motion the host solves."""

    name: str
    origin: np.ndarray  # reference point at rest, global
    mass: MassProperties  # body frame: cm and inertia relative to the reference point (the frame's origin)
    added_mass: np.ndarray  # 6x6, global, constant (A_inf): its own; between bodies see BodySystem


class BodySystem:
    """All free bodies stacked (q, qd, qdd of length 6 n), their state in arrays libhost shares, in groups
    that nothing couples (orcawind.topology): each group a libhost instance of its own on its slice of
    the arrays, stepped by its own Newton iterations, so that no group's numbers depend on another's."""

    def __init__(
        self,
        bodies: list[FreeBody],
        q0: np.ndarray,
        qd0: np.ndarray,
        groups: list[int] | None = None,
        coupling: np.ndarray | None = None,
    ):
        """`groups`: how many bodies each group holds, the groups' bodies consecutive in `bodies`
        (default one group of all); `coupling`: the added mass between bodies, (6 n) x (6 n), global,
        block (i, j) the force on body i per acceleration of body j (its diagonal blocks unused); it
        must not join two groups."""
        ffi, lib = self._ffi, self._lib = _host()
        n = len(bodies)
        sizes = groups or [n]
        if sum(sizes) != n or min(sizes) < 1:
            raise OrcawindError(f"free bodies: groups of {sizes} bodies for {n} bodies")
        starts = np.cumsum([0, *sizes]).tolist()
        self.groups = [range(a, b) for a, b in zip(starts, starts[1:])]
        self.bodies = bodies
        self.q, self.qd, self.qdd = q0.astype(float).copy(), qd0.astype(float).copy(), np.zeros(6 * n)
        self.position, self.rotation = np.zeros((n, 3)), np.zeros((n, 3, 3))
        self.velocity, self.angular_velocity, self.angular_acceleration = (np.zeros((n, 3)) for _ in range(3))
        self.forces = np.zeros((n, 6))
        self.reactions = np.zeros((n, 6))  # held over a step, balanced with the inertia (lh_bind_reactions)
        self.load_change = np.zeros((n, 6))  # over the next step, not from the motion (lh_bind_load_change)
        self.applied = np.zeros((n, 6))  # held over a step, added at every evaluation (lh_bind_applied)
        self.coupling = np.zeros((6 * n, 6 * n)) if coupling is None else np.asarray(coupling, float)
        for group in self.groups:
            dofs = slice(6 * group.start, 6 * group.stop)
            inside = self.coupling[dofs].copy()
            inside[:, dofs] = 0.0
            if inside.any():
                raise OrcawindError(
                    f"free bodies: added mass between the group of {self.bodies[group.start].name} and another"
                )
        self._handles = [self._create(g) for g in range(len(self.groups))]
        self._kernels: list[list[Kernel]] = [[] for _ in self.groups]
        self.python_groups = set(range(len(self.groups)))  # the groups with loads from Python
        self.failure: BaseException | None = None

    def _create(self, g: int):
        """A libhost instance for group g's bodies, bound to their slices of the arrays."""
        ffi, lib, group = self._ffi, self._lib, self.groups[g]
        members = [self.bodies[i] for i in group]
        origin = np.concatenate([b.origin for b in members]).astype(float)
        mass = np.array([b.mass.mass for b in members], float)
        cm = np.concatenate([b.mass.cm for b in members]).astype(float)
        inertia = np.concatenate([b.mass.about(np.zeros(3)).ravel() for b in members])
        added = self.block(self.coupling, g)
        for k, body in enumerate(members):
            added[6 * k : 6 * k + 6, 6 * k : 6 * k + 6] = body.added_mass
        error = ffi.new("char[]", 256)
        handle = lib.lh_create(len(group), *(self._pointer(a) for a in (origin, mass, cm, inertia, added)), error, 256)
        if handle == ffi.NULL:
            raise OrcawindError(f"free bodies: {ffi.string(error).decode()}")
        handle = ffi.gc(handle, lib.lh_destroy)
        rows, dofs = slice(group.start, group.stop), slice(6 * group.start, 6 * group.stop)
        arrays = (self.q[dofs], self.qd[dofs], self.qdd[dofs], self.position[rows], self.rotation[rows])
        arrays += (self.velocity[rows], self.angular_velocity[rows], self.angular_acceleration[rows], self.forces[rows])
        self.check(handle, lib.lh_bind(handle, *(self._pointer(a) for a in arrays)))
        self.check(handle, lib.lh_bind_reactions(handle, self._pointer(self.reactions[rows])))
        self.check(handle, lib.lh_bind_load_change(handle, self._pointer(self.load_change[rows])))
        self.check(handle, lib.lh_bind_applied(handle, self._pointer(self.applied[rows])))
        self.check(handle, lib.lh_place(handle))  # the states of (q0, qd0), before any loads
        return handle

    def _pointer(self, array: np.ndarray):
        return self._ffi.cast("double*", self._ffi.from_buffer(array))

    def check(self, handle, status: int) -> None:
        if status != 0:
            message = self._ffi.string(self._lib.lh_last_error(handle)).decode()
            raise (ConvergenceError if status == 2 else OrcawindError)(message)

    def set_gravity(self, g: float) -> None:
        """The bodies' weight, added by libhost at every evaluation."""
        for handle in self._handles:
            self.check(handle, self._lib.lh_set_gravity(handle, g))

    def add_kernel(self, group: int, kernel: Kernel) -> None:
        """A native load kernel on the group's bodies (their indices within the group, as libhost's)."""
        ffi, handle = self._ffi, self._handles[group]
        fn = ffi.cast("lh_kernel_fn", kernel.loads)
        error = ffi.cast("lh_kernel_error_fn", kernel.error) if kernel.error else ffi.NULL
        self.check(handle, self._lib.lh_add_kernel(handle, fn, error, ffi.cast("void*", kernel.user)))
        self._kernels[group].append(kernel)

    def states(self, accelerations: bool = False, group: int | None = None) -> list[BodyState]:
        """The bodies (of one group, or all) as libhost last placed them (a trial state, or the committed one)."""
        out = []
        for i in range(len(self.bodies)) if group is None else self.groups[group]:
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

    def callbacks(self, forces: ForceFunction) -> list:
        """The loads as one libhost callback per group of `python_groups` (the others NULL: their loads all
        libhost's own); an exception is kept and raised after the call."""
        self.failure = None

        def callback(group: int):
            rows = slice(self.groups[group].start, self.groups[group].stop)

            def call(_user, t: float) -> int:
                try:
                    self.forces[rows] = forces(t, group, self.states(group=group))
                    return 0
                except BaseException as exc:  # noqa: BLE001 -- carried across the C frames
                    self.failure = exc
                    return 1

            return self._ffi.callback("lh_forces_fn", call)

        return [callback(g) if g in self.python_groups else self._ffi.NULL for g in range(len(self.groups))]

    def call(self, group: int, name: str, *args) -> None:
        """libhost's function `name` on the group's instance, raising what its callback raised."""
        handle = self._handles[group]
        status = getattr(self._lib, name)(handle, *args)
        if self.failure is not None:
            raise self.failure
        self.check(handle, status)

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
        "applied",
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

    def block(self, matrix: np.ndarray, group: int) -> np.ndarray:
        """The group's diagonal block of a (6 n) x (6 n) matrix, a contiguous copy for libhost."""
        dofs = slice(6 * self.groups[group].start, 6 * self.groups[group].stop)
        return np.array(matrix[dofs, dofs], float)


class GeneralizedAlpha:
    """Chung & Hulbert (1993) with force averaging; spectral radius rho_inf in [0, 1] sets the
    high-frequency dissipation (1: none, second order either way). Modified Newton with an iteration
    matrix from the mass and the backends' stiffness and damping estimates; converged when the
    correction is below `tolerance` times the acceleration (2-norms), the evaluated state then being
    the step's end. Each group of bodies is stepped by itself (its own norm and iteration matrix)."""

    def __init__(self, rho_inf: float = 0.8, tolerance: float = 1e-3, max_iter: int = 20):
        self.rho_inf, self.tolerance, self.max_iter = rho_inf, tolerance, max_iter
        self.iterations = 0  # the most any group needed in the last step
        self.evaluations = 0  # of every group's loads, over all steps (the benchmarks report it)

    def _set_scheme(self, system: BodySystem) -> None:
        for group in range(len(system.groups)):
            system.call(group, "lh_set_scheme", self.rho_inf, self.tolerance, self.max_iter)

    def start(self, system: BodySystem, t: float, forces: ForceFunction) -> None:
        self._set_scheme(system)
        self._callbacks = system.callbacks(forces)
        for group, callback in enumerate(self._callbacks):
            system.call(group, "lh_start", t, callback, system._ffi.NULL)

    def save(self, system: BodySystem) -> np.ndarray:
        """What the scheme carries between steps besides the body arrays: libhost's force-averaging
        history, every group's in turn."""
        parts = []
        for handle in system._handles:
            state = np.zeros(system._lib.lh_state_size(handle))
            system.check(handle, system._lib.lh_save_state(handle, system._pointer(state), len(state)))
            parts.append(state)
        return np.concatenate(parts)

    def resume(self, system: BodySystem, forces: ForceFunction, state: np.ndarray) -> None:
        """Continue from a saved state (in place of start): the body arrays already set."""
        self._set_scheme(system)
        sizes = [system._lib.lh_state_size(handle) for handle in system._handles]
        if len(state) != sum(sizes):
            raise OrcawindError(f"free bodies: a saved integrator state of {len(state)} values, expected {sum(sizes)}")
        state = np.ascontiguousarray(state, float)
        for group, part in enumerate(np.split(state, np.cumsum(sizes)[:-1])):
            system.call(group, "lh_restore_state", system._pointer(part), len(part))
        self._callbacks = system.callbacks(forces)

    def step(
        self, system: BodySystem, t: float, h: float, forces: ForceFunction, stiffness: np.ndarray, damping: np.ndarray
    ) -> None:
        self.iterations = 0
        for group, callback in enumerate(self._callbacks):
            k, c = system.block(stiffness, group), system.block(damping, group)
            system.call(group, "lh_step", t, h, system._pointer(k), system._pointer(c), callback, system._ffi.NULL)
            iterations = system._lib.lh_iterations(system._handles[group])
            self.iterations, self.evaluations = max(self.iterations, iterations), self.evaluations + iterations


class RungeKutta4:
    """The classical explicit fourth-order scheme on (q, qd): the small-step reference, each group of
    bodies by itself."""

    iterations = 4

    def start(self, system: BodySystem, t: float, forces: ForceFunction) -> None:
        self._callbacks = system.callbacks(forces)
        for group in range(len(system.groups)):
            dofs = self._dofs(system, group)
            self._accelerations(system, group, t, t, system.q[dofs].copy(), system.qd[dofs].copy())

    def save(self, system: BodySystem) -> np.ndarray:
        return np.zeros(0)  # explicit: the body arrays are the whole state

    def resume(self, system: BodySystem, forces: ForceFunction, state: np.ndarray) -> None:
        self._callbacks = system.callbacks(forces)

    @staticmethod
    def _dofs(system: BodySystem, group: int) -> slice:
        return slice(6 * system.groups[group].start, 6 * system.groups[group].stop)

    def _accelerations(
        self, system: BodySystem, group: int, t0: float, t: float, q: np.ndarray, qd: np.ndarray
    ) -> np.ndarray:
        dofs = self._dofs(system, group)
        system.q[dofs], system.qd[dofs] = q, qd
        system.call(group, "lh_accelerations", t0, t, self._callbacks[group], system._ffi.NULL)
        return system.qdd[dofs].copy()

    def step(
        self, system: BodySystem, t: float, h: float, forces: ForceFunction, stiffness: np.ndarray, damping: np.ndarray
    ) -> None:
        for group in range(len(system.groups)):
            dofs = self._dofs(system, group)

            def a(time: float, q: np.ndarray, v: np.ndarray, group: int = group) -> np.ndarray:
                return self._accelerations(system, group, t, time, q, v)

            q, v = system.q[dofs].copy(), system.qd[dofs].copy()
            k1q, k1v = v, a(t, q, v)
            k2q, k2v = v + 0.5 * h * k1v, a(t + 0.5 * h, q + 0.5 * h * k1q, v + 0.5 * h * k1v)
            k3q, k3v = v + 0.5 * h * k2v, a(t + 0.5 * h, q + 0.5 * h * k2q, v + 0.5 * h * k2v)
            k4q, k4v = v + h * k3v, a(t + h, q + h * k3q, v + h * k3v)
            q_end = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
            v_end = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
            a(t + h, q_end, v_end)  # leaves the end state and its accelerations bound
