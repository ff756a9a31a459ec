"""Rigid bodies: their 6-DOF state, large rotations, and prescribed motion."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

DOF_NAMES = ("PtfmSurge", "PtfmSway", "PtfmHeave", "PtfmRoll", "PtfmPitch", "PtfmYaw")
DOF_UNITS = ("m", "m", "m", "deg", "deg", "deg")
MOTION_NAMES = (
    "PtfmTVxi",
    "PtfmTVyi",
    "PtfmTVzi",
    "PtfmRVxi",
    "PtfmRVyi",
    "PtfmRVzi",
    "PtfmTAxi",
    "PtfmTAyi",
    "PtfmTAzi",
    "PtfmRAxi",
    "PtfmRAyi",
    "PtfmRAzi",
)
MOTION_UNITS = ("m/s",) * 3 + ("deg/s",) * 3 + ("m/s^2",) * 3 + ("deg/s^2",) * 3


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b for 3-vectors (numpy's general cross costs ten times more)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def skew(v: np.ndarray) -> np.ndarray:
    """[v]x, with [v]x u = v x u."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def euler_to_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Body-to-global rotation R = Rz(yaw) Ry(pitch) Rx(roll) (roll about x first, in body axes)."""
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


def matrix_to_euler(r: np.ndarray) -> tuple[float, float, float]:
    """Inverse of euler_to_matrix for |pitch| < 90 deg."""
    pitch = -np.arcsin(np.clip(r[2, 0], -1.0, 1.0))
    roll = np.arctan2(r[2, 1], r[2, 2])
    yaw = np.arctan2(r[1, 0], r[0, 0])
    return float(roll), float(pitch), float(yaw)


def small_rotation_angles(r: np.ndarray) -> np.ndarray:
    """The angles OpenFAST's ElastoDyn reports and HydroDyn restores on for the rotations r (..., 3, 3,
    body to global): n tan(a) for a turn by a about n, the inverse of its SmllRotTrans. They are roll,
    pitch and yaw to first order and differ from Z-Y-X Euler angles at second (roll by pitch yaw / 2)."""
    axis = np.stack([r[..., 2, 1] - r[..., 1, 2], r[..., 0, 2] - r[..., 2, 0], r[..., 1, 0] - r[..., 0, 1]], -1)
    return axis / (np.trace(r, axis1=-2, axis2=-1) - 1.0)[..., None]


def rotation_vector_matrix(v: np.ndarray) -> np.ndarray:
    """The rotation by |v| about v (Rodrigues), in Python floats: it is taken every host step."""
    x, y, z = (float(c) for c in v)
    angle = math.sqrt(x * x + y * y + z * z)
    if angle < 1e-12:
        return np.array([[1.0, -z, y], [z, 1.0, -x], [-y, x, 1.0]])
    s, c = math.sin(angle), 1.0 - math.cos(angle)
    x, y, z = x / angle, y / angle, z / angle
    return np.array(
        [
            [1.0 - c * (y * y + z * z), c * x * y - s * z, c * x * z + s * y],
            [c * x * y + s * z, 1.0 - c * (x * x + z * z), c * y * z - s * x],
            [c * x * z - s * y, c * y * z + s * x, 1.0 - c * (x * x + y * y)],
        ]
    )


@dataclass
class MassProperties:
    """Mass, centre of mass and inertia about the centre of mass, in the body frame."""

    mass: float
    cm: np.ndarray
    inertia: np.ndarray  # 3x3 about cm

    @staticmethod
    def point(mass: float, position, inertia=None) -> MassProperties:
        return MassProperties(
            mass,
            np.asarray(position, dtype=float),
            np.zeros((3, 3)) if inertia is None else np.asarray(inertia, dtype=float),
        )

    def __add__(self, other: MassProperties) -> MassProperties:
        m = self.mass + other.mass
        cm = (self.mass * self.cm + other.mass * other.cm) / m
        return MassProperties(m, cm, self.about(cm) + other.about(cm))

    def __sub__(self, other: MassProperties) -> MassProperties:
        """What remains of self without `other` (a part of it): the inverse of +."""
        m = self.mass - other.mass
        cm = (self.mass * self.cm - other.mass * other.cm) / m
        return MassProperties(m, cm, self.about(cm) - other.about(cm))

    def moved(self, rotation: np.ndarray, offset: np.ndarray) -> MassProperties:
        """The same mass turned by `rotation` about the origin, then shifted by `offset`."""
        return MassProperties(self.mass, rotation @ self.cm + offset, rotation @ self.inertia @ rotation.T)

    def about(self, point: np.ndarray) -> np.ndarray:
        """Inertia about another point (parallel axes)."""
        d = self.cm - point
        return self.inertia + self.mass * (d @ d * np.eye(3) - np.outer(d, d))


@dataclass
class BodyState:
    """Kinematics of a body's reference point, all in the global frame."""

    position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    orientation: np.ndarray = field(default_factory=lambda: np.eye(3))  # body-to-global
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    angular_velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    acceleration: np.ndarray = field(default_factory=lambda: np.zeros(3))
    angular_acceleration: np.ndarray = field(default_factory=lambda: np.zeros(3))
    euler: np.ndarray | None = None  # roll, pitch, yaw when known (saves recovering them from R)

    def point(self, r_body: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity and acceleration of a point fixed in the body (body-frame offset r_body)."""
        r = self.orientation @ r_body
        w = self.angular_velocity
        vel = self.velocity + cross(w, r)
        acc = self.acceleration + cross(self.angular_acceleration, r) + cross(w, cross(w, r))
        return self.position + r, vel, acc

    def extrapolated(self, h: float) -> BodyState:
        """The state h later at constant accelerations: a turbine's target over the coming step."""
        turn = self.angular_velocity * h + 0.5 * h * h * self.angular_acceleration
        return BodyState(
            self.position + h * self.velocity + 0.5 * h * h * self.acceleration,
            rotation_vector_matrix(turn) @ self.orientation,
            self.velocity + h * self.acceleration,
            self.angular_velocity + h * self.angular_acceleration,
            self.acceleration.copy(),
            self.angular_acceleration.copy(),
        )

    def dofs(self, origin: np.ndarray) -> np.ndarray:
        """OpenFAST platform DOFs: displacement from `origin` (m) and roll, pitch, yaw (rad)."""
        angles = self.euler if self.euler is not None else matrix_to_euler(self.orientation)
        return np.concatenate([self.position - origin, angles])


@dataclass
class PrescribedMotion:
    """Each DOF as offset + amplitude * sin(2 pi t / period + phase); translations in m, angles in rad."""

    origin: np.ndarray
    offset: np.ndarray
    amplitude: np.ndarray
    period: np.ndarray  # s; 0 holds the DOF at its offset
    phase: np.ndarray

    def _harmonics(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        w = np.divide(2.0 * np.pi, self.period, out=np.zeros(6), where=self.period > 0)
        arg = w * t + self.phase
        amp = np.where(self.period > 0, self.amplitude, 0.0)
        q = self.offset + amp * np.sin(arg)
        return q, amp * w * np.cos(arg), -amp * w * w * np.sin(arg)

    def state(self, t: float) -> BodyState:
        q, qd, qdd = self._harmonics(t)
        roll, pitch, yaw = q[3:]
        rz, ry = rot_z(yaw), rot_y(pitch)
        ez = np.array([0.0, 0.0, 1.0])
        e_pitch = rz @ np.array([0.0, 1.0, 0.0])  # pitch axis after yaw
        e_roll = rz @ ry @ np.array([1.0, 0.0, 0.0])  # roll axis after yaw and pitch
        yaw_rate, pitch_rate, roll_rate = qd[5], qd[4], qd[3]
        omega = yaw_rate * ez + pitch_rate * e_pitch + roll_rate * e_roll
        # d/dt of the moving axes: e_pitch turns with the yaw rate, e_roll with yaw and pitch rates.
        d_e_pitch = cross(yaw_rate * ez, e_pitch)
        d_e_roll = cross(yaw_rate * ez + pitch_rate * e_pitch, e_roll)
        alpha = qdd[5] * ez + qdd[4] * e_pitch + pitch_rate * d_e_pitch + qdd[3] * e_roll + roll_rate * d_e_roll
        return BodyState(
            position=self.origin + q[:3],
            orientation=euler_to_matrix(roll, pitch, yaw),
            velocity=qd[:3].copy(),
            angular_velocity=omega,
            acceleration=qdd[:3].copy(),
            angular_acceleration=alpha,
        )
