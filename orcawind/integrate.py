"""Time integration of the free rigid bodies: generalized-alpha (implicit) and RK4 (explicit reference).

Each free body has six coordinates q = (x, y, z of its reference point, roll, pitch, yaw) with
R = Rz(yaw) Ry(pitch) Rx(roll), and q' their rates; its angular velocity is w = E(q) q'_rot, so
the Newton-Euler equations about the reference point, with no small-angle shortcut, read

    M (T qdd + Tdot qd) + gyroscopic terms = F(t, q, qd)

M holding the rigid-body mass about the reference point (and the hydrodynamic A_inf). Both
integrators step this same system, so they can be compared."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .bodies import BodyState, MassProperties
from .errors import OrcawindError

# (t, states) -> forces and moments on every free body about its reference point, global frame
ForceFunction = Callable[[float, list[BodyState]], list[np.ndarray]]


def skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def rate_matrices(q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """R = Rz Ry Rx, E with w = E (roll', pitch', yaw'), and dE/dt (the roll axis turns with the yaw
    and pitch rates, the pitch axis with the yaw rate)."""
    cr, sr = math.cos(q[3]), math.sin(q[3])
    cp, sp = math.cos(q[4]), math.sin(q[4])
    cy, sy = math.cos(q[5]), math.sin(q[5])
    r = np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )
    # columns: the roll axis (R's first column), the pitch axis after yaw, the yaw axis
    e = np.array([[cy * cp, -sy, 0.0], [sy * cp, cy, 0.0], [-sp, 0.0, 1.0]])
    # d(e_roll)/dt = (yaw' e_z + pitch' e_pitch) x e_roll, d(e_pitch)/dt = yaw' e_z x e_pitch
    wy, wp = qd[5], qd[4]
    edot = np.array(
        [
            [-wy * sy * cp - wp * cy * sp, -wy * cy, 0.0],
            [wy * cy * cp - wp * sy * sp, -wy * sy, 0.0],
            [-wp * cp, 0.0, 0.0],
        ]
    )
    return r, e, edot


@dataclass
class FreeBody:
    """A body whose motion the host solves."""

    name: str
    origin: np.ndarray  # reference point at rest, global
    mass: MassProperties  # body frame: cm and inertia relative to the reference point (the frame's origin)
    added_mass: np.ndarray  # 6x6, global, constant (A_inf)

    def __post_init__(self):
        m, c = self.mass.mass, self.mass.cm
        self._inertia_body = self.mass.about(np.zeros(3))
        self._spatial = np.block(  # rigid-body mass matrix about the reference point, body frame
            [[m * np.eye(3), -m * skew(c)], [m * skew(c), self._inertia_body]]
        )
        self._first_moment = m * c
        self._rotation6 = np.zeros((6, 6))

    def state(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray | None = None, kin=None) -> BodyState:
        r, e, edot = kin if kin is not None else rate_matrices(q, qd)
        s = BodyState(self.origin + q[:3], r, qd[:3].copy(), e @ qd[3:], euler=q[3:])
        if qdd is not None:
            s.acceleration = qdd[:3].copy()
            s.angular_acceleration = e @ qdd[3:] + edot @ qd[3:]
        return s

    def equations(self, q: np.ndarray, qd: np.ndarray, force: np.ndarray, kin=None) -> tuple[np.ndarray, np.ndarray]:
        """(Mt, f) with Mt qdd = f: the generalized mass on the coordinates and the right-hand side."""
        r, e, edot = kin if kin is not None else rate_matrices(q, qd)
        rot = self._rotation6
        rot[:3, :3] = rot[3:, 3:] = r
        big = rot @ self._spatial @ rot.T + self.added_mass
        rates = qd[3:]
        wx, wy, wz = (e @ rates).tolist()
        cx, cy, cz = (r @ self._first_moment).tolist()  # first moment of mass, global
        ix, iy, iz = (r @ (self._inertia_body @ (r.T @ (e @ rates)))).tolist()  # inertia . w, global
        ax, ay, az = wy * cz - wz * cy, wz * cx - wx * cz, wx * cy - wy * cx  # w x c
        gyro = np.array(  # w x (w x c) and w x (I w)
            [
                wy * az - wz * ay,
                wz * ax - wx * az,
                wx * ay - wy * ax,
                wy * iz - wz * iy,
                wz * ix - wx * iz,
                wx * iy - wy * ix,
            ]
        )
        rotational = big[:, 3:]
        mt = big.copy()
        mt[:, 3:] = rotational @ e
        return mt, force - gyro - rotational @ (edot @ rates)


class ConvergenceError(OrcawindError):
    """The implicit step did not converge."""


class BodySystem:
    """All free bodies stacked: q, qd, qdd of length 6 n."""

    def __init__(self, bodies: list[FreeBody], q0: np.ndarray, qd0: np.ndarray):
        self.bodies = bodies
        self.q, self.qd = q0.astype(float).copy(), qd0.astype(float).copy()
        self.qdd = np.zeros_like(self.q)
        self.last_kinematics: list | None = None  # of (q, qd) as the integrator left them, if it knows them

    def kinematics(self, q, qd) -> list:
        """R, E and dE/dt of every body, shared by `states` and `system` within an iteration."""
        return [rate_matrices(q[6 * i : 6 * i + 6], qd[6 * i : 6 * i + 6]) for i in range(len(self.bodies))]

    def states(self, q, qd, qdd=None, kin=None) -> list[BodyState]:
        kin = kin or [None] * len(self.bodies)
        return [
            b.state(
                q[6 * i : 6 * i + 6], qd[6 * i : 6 * i + 6], None if qdd is None else qdd[6 * i : 6 * i + 6], kin[i]
            )
            for i, b in enumerate(self.bodies)
        ]

    def system(self, q, qd, forces: list[np.ndarray], kin=None) -> tuple[np.ndarray, np.ndarray]:
        kin = kin or [None] * len(self.bodies)
        if len(self.bodies) == 1:
            return self.bodies[0].equations(q, qd, forces[0], kin[0])
        n = 6 * len(self.bodies)
        mt, f = np.zeros((n, n)), np.zeros(n)
        for i, (b, force) in enumerate(zip(self.bodies, forces)):
            s = slice(6 * i, 6 * i + 6)
            mt[s, s], f[s] = b.equations(q[s], qd[s], force, kin[i])
        return mt, f


class GeneralizedAlpha:
    """Chung & Hulbert (1993) with force averaging; spectral radius rho_inf in [0, 1] sets the
    high-frequency dissipation (1: none, second order either way). Newton iterations with an
    iteration matrix from the mass and the backends' stiffness and damping estimates."""

    def __init__(self, rho_inf: float = 0.8, tolerance: float = 1e-4, max_iter: int = 20):
        self.am = (2 * rho_inf - 1) / (rho_inf + 1)
        self.af = rho_inf / (rho_inf + 1)
        self.gamma = 0.5 - self.am + self.af
        self.beta = 0.25 * (1 - self.am + self.af) ** 2
        self.tolerance, self.max_iter = tolerance, max_iter
        self.iterations = 0
        self._mt_f = None

    def start(self, system: BodySystem, t: float, forces: ForceFunction) -> None:
        f0 = forces(t, system.states(system.q, system.qd))
        mt, f = system.system(system.q, system.qd, f0)
        system.qdd = np.linalg.solve(mt, f)
        self._mt_f = (mt, f)

    def step(
        self, system: BodySystem, t: float, h: float, forces: ForceFunction, stiffness: np.ndarray, damping: np.ndarray
    ) -> None:
        """Modified Newton on the step's end accelerations; converged when the last correction is below
        `tolerance` times the acceleration's norm (the step's truncation error is far larger)."""
        am, af, g, b = self.am, self.af, self.gamma, self.beta
        q0, qd0, a0 = system.q, system.qd, system.qdd
        mt0, f0 = self._mt_f
        q_known = q0 + h * qd0 + (h * h * (0.5 - b)) * a0
        qd_known = qd0 + (h * (1 - g)) * a0
        history = am * (mt0 @ a0) - af * f0
        inverse = np.linalg.inv((1 - am) * mt0 + (1 - af) * (b * h * h * stiffness + g * h * damping))
        to_position, to_velocity, mass_weight, force_weight = h * h * b, h * g, 1 - am, 1 - af
        limit = self.tolerance**2
        a = a0.copy()
        self.iterations = 0
        while True:
            self.iterations += 1
            q, qd = q_known + to_position * a, qd_known + to_velocity * a
            kin = system.kinematics(q, qd)  # trial states carry no accelerations: forces do not use them
            mt, f = system.system(q, qd, forces(t + h, system.states(q, qd, None, kin)), kin)
            delta = inverse @ (mass_weight * (mt @ a) - force_weight * f + history)
            if delta @ delta <= limit * max(a @ a, 1e-6):
                break  # the evaluated state, within tolerance of the answer, is the step's end
            if self.iterations == self.max_iter:
                raise ConvergenceError(
                    f"generalized-alpha: no convergence in {self.max_iter} Newton iterations at t = {t + h:g} s "
                    f"(last correction {np.abs(delta).max():.3g}); try a smaller dt_global"
                )
            a = a - delta
        system.q, system.qd, system.qdd = q, qd, a
        system.last_kinematics = kin
        self._mt_f = (mt, f)


class RungeKutta4:
    """The classical explicit fourth-order scheme on (q, qd): the small-step reference."""

    iterations = 4

    def start(self, system: BodySystem, t: float, forces: ForceFunction) -> None:
        system.qdd = self._accel(system, t, system.q, system.qd, forces)

    @staticmethod
    def _accel(system: BodySystem, t, q, qd, forces: ForceFunction) -> np.ndarray:
        kin = system.kinematics(q, qd)
        mt, f = system.system(q, qd, forces(t, system.states(q, qd, None, kin)), kin)
        return np.linalg.solve(mt, f)

    def step(
        self, system: BodySystem, t: float, h: float, forces: ForceFunction, stiffness: np.ndarray, damping: np.ndarray
    ) -> None:
        q, v = system.q, system.qd
        k1q, k1v = v, self._accel(system, t, q, v, forces)
        k2q, k2v = v + 0.5 * h * k1v, self._accel(system, t + 0.5 * h, q + 0.5 * h * k1q, v + 0.5 * h * k1v, forces)
        k3q, k3v = v + 0.5 * h * k2v, self._accel(system, t + 0.5 * h, q + 0.5 * h * k2q, v + 0.5 * h * k2v, forces)
        k4q, k4v = v + h * k3v, self._accel(system, t + h, q + h * k3q, v + h * k3v, forces)
        system.q = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
        system.qd = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        system.qdd = self._accel(system, t + h, system.q, system.qd, forces)
