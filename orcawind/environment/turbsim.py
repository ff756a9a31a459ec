"""TurbSim full-field wind files (.bts): frozen turbulence on a y-z grid over time.

Layout (TurbSim user's guide, appendix on the binary full-field format): an int16 format id
(7: not periodic, 8: periodic), int32 grid points in z, y, tower points and time steps, float32 dz, dy, dt,
the hub-height mean speed, the hub height and the grid's bottom z, float32 slope and intercept of
u, then of v, then of w, an int32 length and the description, then per time step the grid (z outer, y inner,
u v w each) and the tower points as int16, velocity = (value - intercept) / slope.

As InflowWind places them: a periodic box's first slice is at the origin at t = 0; a non-periodic
one starts half its width downstream (TurbSim adds width / speed to such a box for that), so the
rotor sees the slice of time t + (width / 2 - x) / speed."""

from __future__ import annotations

import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import OrcawindError
from ..io.atomic import write_atomically

HEADER = struct.Struct("<h4i6f3f3fi")


@dataclass
class FullField:
    """Velocities u, v, w (m/s) on the grid, (time, z, y, 3), and at tower points below it."""

    dt: float  # s
    y: np.ndarray  # m, lateral, increasing: -(ny - 1) dy / 2 ... (InflowWind's convention)
    z: np.ndarray  # m, above the still-water level, increasing from the grid's bottom
    velocity: np.ndarray  # (nt, nz, ny, 3), float32
    mean_speed: float  # m/s at the hub height
    hub_height: float  # m
    periodic: bool = True
    tower: np.ndarray | None = None  # (nt, n_tower, 3) below the grid, at y = 0
    description: str = ""
    source: Path | None = None  # the file it was read from

    @property
    def x_start(self) -> float:
        """Where the first slice is at t = 0 (m along the wind): InflowWind's convention."""
        return 0.0 if self.periodic else 0.5 * float(self.y[-1] - self.y[0])

    @property
    def times(self) -> np.ndarray:
        return self.dt * np.arange(self.velocity.shape[0])


def read_bts(path: str | Path) -> FullField:
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise OrcawindError(f"{path}: cannot read the TurbSim file: {exc.strerror}") from None
    if len(data) < HEADER.size:
        raise OrcawindError(f"{path}: too short for a TurbSim .bts header ({len(data)} bytes)")
    (ident, nz, ny, n_tower, nt, dz, dy, dt, speed, hub, bottom, *scales) = HEADER.unpack_from(data)
    slope, intercept, n_chars = np.array(scales[0:6:2]), np.array(scales[1:6:2]), scales[6]
    if ident not in (7, 8):
        raise OrcawindError(f"{path}: format id {ident}, expected 7 or 8 (a TurbSim full-field .bts file)")
    if min(nz, ny, nt) < 1 or n_tower < 0 or not (dt > 0 and dy > 0 and dz > 0) or np.any(slope == 0):
        raise OrcawindError(
            f"{path}: bad header: {nz} x {ny} grid, {n_tower} tower points, {nt} steps, dt {dt:g}, "
            f"dy {dy:g}, dz {dz:g}, slopes {slope.tolist()}"
        )
    start = HEADER.size + n_chars
    expected = start + 2 * 3 * nt * (nz * ny + n_tower)
    if len(data) != expected:
        raise OrcawindError(f"{path}: {len(data)} bytes, expected {expected} for {nt} steps of a {nz} x {ny} grid")
    description = data[HEADER.size : start].decode("ascii", errors="replace")
    raw = np.frombuffer(data, "<i2", offset=start).reshape(nt, nz * ny + n_tower, 3)
    values = raw.astype(np.float32)  # in place from here: a long box is ~10^8 values
    values -= intercept.astype(np.float32)
    values /= slope.astype(np.float32)
    return FullField(
        float(np.float32(dt)),
        -(ny - 1) * dy / 2 + dy * np.arange(ny),
        bottom + dz * np.arange(nz),
        values[:, : nz * ny].reshape(nt, nz, ny, 3),
        float(speed),
        float(hub),
        ident == 8,
        values[:, nz * ny :] if n_tower else None,
        description,
        path,
    )


def write_bts(path: str | Path, field: FullField) -> None:
    """The field as int16 with TurbSim's scaling: each component spread over +-32000."""
    nt, nz, ny, _ = field.velocity.shape
    tower = field.tower if field.tower is not None else np.zeros((nt, 0, 3), np.float32)
    values = np.concatenate([field.velocity.reshape(nt, nz * ny, 3), tower], axis=1)
    low, high = values.min(axis=(0, 1)).astype(float), values.max(axis=(0, 1)).astype(float)
    span = np.where(high > low, high - low, 1.0)
    slope = 64000.0 / span
    intercept = -32000.0 - slope * low
    raw = np.empty(values.shape, "<i2")
    for k in range(3):  # a component at a time, in float32: long boxes are large
        scaled = values[..., k] * np.float32(slope[k]) + np.float32(intercept[k])
        raw[..., k] = np.clip(np.round(scaled), -32768, 32767)
    text = field.description.encode("ascii", errors="replace")
    dy = field.y[1] - field.y[0] if ny > 1 else 1.0
    dz = field.z[1] - field.z[0] if nz > 1 else 1.0
    header = HEADER.pack(
        8 if field.periodic else 7, nz, ny, tower.shape[1], nt, dz, dy, field.dt, field.mean_speed,
        field.hub_height, field.z[0], *np.column_stack([slope, intercept]).ravel(), len(text),
    )  # fmt: skip
    write_atomically(Path(path), lambda f: f.write(header + text + raw.tobytes()))  # parallel runs share caches
