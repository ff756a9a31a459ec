"""A run streamed to a rerun viewer: the bodies, turbines and mooring lines in 3D, and the channels over time.

The geometry that does not move is logged once, as static data, in the frame of what carries it
(the hull in its body's frame, the blades in the rotor's); each 3D frame then holds only the body
and rotor transforms and the mooring lines. Frames and channels are buffered and sent as columns:
rerun takes a few thousand single log calls a second, a run makes hundreds of values a step."""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from ..bodies import BodyState, rot_x, rot_y
from ..errors import OrcawindError
from ..io.data import resolve
from ..io.openfast import DeckFile, read_turbine_model
from ..io.turbine_model import TurbineModel

TIMELINE = "sim_time"
DISPLAYS = ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET")  # a live viewer on Linux needs one
HULL, STEEL, WHITE, LINES = (232, 185, 35), (190, 190, 195), (240, 240, 240), (90, 90, 90)


def _part(name: str) -> str:
    return rr.escape_entity_path_part(name)


def channel_path(name: str) -> str:
    """The entity of a channel's time series."""
    return f"channels/{_part(name)}"


class RerunView:
    """An observer of a run (orcawind.coupling.Observer) for rerun. `target` is `live` (spawn a viewer,
    or use the one already running), a `rerun+http://` URL of a viewer, or a FILE.rrd to save.
    The 3D scene is sampled every `frame_every` simulated seconds. Everything is buffered and sent
    as columns (one call per entity) every `flush_every` simulated seconds, and at least every
    wall-clock second so that a live view keeps up."""

    def __init__(self, target: str = "live", frame_every: float = 0.5, flush_every: float = 10.0):
        if target != "live" and not target.startswith("rerun+") and Path(target).suffix != ".rrd":
            raise OrcawindError(f"rerun view: expected `live`, a FILE.rrd or a rerun+http:// URL, got {target!r}")
        if target == "live" and sys.platform == "linux" and not any(map(os.environ.get, DISPLAYS)):
            raise OrcawindError(
                "rerun view: no display for a live viewer here; save the run with --rerun FILE.rrd, "
                "or give the rerun+http:// URL of a viewer running elsewhere"
            )
        self.target, self.frame_every, self.flush_every = target, frame_every, flush_every
        self.rec: rr.RecordingStream | None = None

    # --- the observer ----------------------------------------------------------------------------
    def start(self, sim, names: list[str], units: list[str]) -> None:
        self.sim, self.names = sim, names[1:]  # names[0] is Time
        self._paths = [channel_path(n) for n in self.names]
        self.rec = rec = rr.RecordingStream("orcawind")
        rec.set_log_time_enabled(False)  # simulated time is the only timeline
        rec.set_log_tick_enabled(False)
        blueprint = _blueprint(self.names, units[1:])
        try:
            if self.target == "live":
                rec.spawn(default_blueprint=blueprint)
            elif self.target.startswith("rerun+"):
                rec.connect_grpc(self.target, default_blueprint=blueprint)
            else:
                rec.save(self.target, default_blueprint=blueprint)
        except RuntimeError as exc:  # e.g. no such folder
            raise OrcawindError(f"rerun view {self.target}: {exc}") from None
        rec.send_recording_name(sim.case.path.stem)
        for path, name, unit in zip(self._paths, self.names, units[1:]):
            rec.log(path, rr.SeriesLines(names=f"{name} [{unit}]" if unit else name), static=True)
        self._scene()
        self._rows: list[list[float]] = []
        self._frames: list[float] = []
        self._poses: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}  # entity -> (translation, rotation)
        self._lines: dict[str, list[list[np.ndarray]]] = {}  # entity -> its strips at each frame
        self._next_frame, self._flushed = 0.0, time.monotonic()

    def sample(self, t: float, states: Mapping[str, BodyState], row: list[float]) -> None:
        self._rows.append(row)
        if t >= self._next_frame - 1e-9 or t >= self.sim.case.tmax - 1e-9:
            self._frame(t, states)
            self._next_frame = (np.floor(t / self.frame_every + 1e-9) + 1.0) * self.frame_every
        if t - self._rows[0][0] >= self.flush_every or time.monotonic() - self._flushed >= 1.0:
            self._flush()

    def close(self) -> None:
        if self.rec is None:
            return
        try:
            self._flush()
            self.rec.flush(timeout_sec=5.0)
        except RuntimeError:
            pass  # a viewer that went away (rerun says so) must not hold or fail the run
        finally:
            self.rec.disconnect()  # closes an .rrd file: readable from here on
            self.rec = None

    # --- what is logged --------------------------------------------------------------------------
    def _scene(self) -> None:
        """The static geometry and the frames it hangs in."""
        rec, case = self.rec, self.sim.case
        rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        for body in case.bodies:
            path = f"world/{_part(body.name)}"
            rec.log(path, rr.TransformAxes3D(20.0), static=True)
            if not _log_platform(rec, path, body, case.directory):
                rec.log(f"{path}/box", rr.Boxes3D(half_sizes=[10.0, 10.0, 5.0], colors=[HULL]), static=True)
        self._rotors = []  # (entity, backend, model)
        for turbine, (_, backend) in zip(case.turbines, self.sim.turbines):
            model = _turbine_model(turbine, backend, case.directory)
            if model is None:
                continue
            path = f"world/{_part(turbine.body)}/{_part(turbine.name)}"
            heading = getattr(backend, "heading", np.eye(3))
            rec.log(path, rr.Transform3D(translation=backend.position, mat3x3=heading), static=True)
            _log_turbine(rec, path, model, turbine.backend.options.get("curvature", True))
            self._rotors.append((f"{path}/rotor", backend, model))
        self._moorings = []
        for prefix, backend in self.sim.body_backends:
            if hasattr(backend, "line_nodes"):
                path = f"world/mooring/{_part(prefix[:-1])}" if prefix else "world/mooring"
                rec.log(path, rr.LineStrips3D.from_fields(radii=rr.Radius.ui_points(1.5), colors=LINES), static=True)
                self._moorings.append((path, backend))

    def _frame(self, t: float, states: Mapping[str, BodyState]) -> None:
        self._frames.append(t)
        for name, state in states.items():
            self._poses.setdefault(f"world/{_part(name)}", []).append((state.position, state.orientation))
        for path, backend, model in self._rotors:
            azimuth = np.radians(backend.outputs().get("Azimuth", 0.0))
            self._poses.setdefault(path, []).append((_hub(model), _shaft(model) @ rot_x(azimuth)))
        for path, backend in self._moorings:
            self._lines.setdefault(path, []).append(backend.line_nodes())

    def _flush(self) -> None:
        rec = self.rec
        if self._rows:
            data = np.array(self._rows)
            index = [rr.TimeColumn(TIMELINE, duration=data[:, 0])]
            for j, path in enumerate(self._paths):
                rr.send_columns(path, index, rr.Scalars.columns(scalars=data[:, j + 1]), recording=rec)
            self._rows = []
        if self._frames:
            index = [rr.TimeColumn(TIMELINE, duration=self._frames)]
            for path, poses in self._poses.items():
                translation, rotation = (np.array(a) for a in zip(*poses))
                rr.send_columns(
                    path, index, rr.Transform3D.columns(translation=translation, mat3x3=rotation), recording=rec
                )
            for path, frames in self._lines.items():
                strips = rr.LineStrips3D.columns(strips=[strip for frame in frames for strip in frame])
                rr.send_columns(path, index, strips.partition([len(frame) for frame in frames]), recording=rec)
            self._frames, self._poses, self._lines = [], {}, {}
        self._flushed = time.monotonic()


def _blueprint(names: list[str], units: list[str]) -> rrb.Blueprint:
    """The scene beside one plot per unit (channels of a unit share an axis)."""
    groups: dict[str, list[str]] = {}
    for name, unit in zip(names, units):
        groups.setdefault(unit or "-", []).append("/" + channel_path(name))
    plots = [rrb.TimeSeriesView(origin="/channels", contents=paths, name=unit) for unit, paths in groups.items()]
    scene = rrb.Spatial3DView(origin="/world", name="scene")
    return rrb.Blueprint(rrb.Horizontal(scene, rrb.Tabs(*plots), column_shares=[3, 2]) if plots else scene)


# --- turbines ----------------------------------------------------------------------------------------
def _turbine_model(turbine, backend, case_dir: Path) -> TurbineModel | None:
    """The deck's geometry of a turbine whose backend says where it stands (else it is not drawn)."""
    model = turbine.backend.options.get("model")
    if not hasattr(backend, "position") or not isinstance(model, str):
        return None
    try:
        return read_turbine_model(resolve(model, case_dir))
    except (OrcawindError, OSError):
        return None


def _shaft(model: TurbineModel) -> np.ndarray:
    """The rotor frame at azimuth 0 in the turbine's: x along the shaft (cos tilt, 0, sin tilt), z up."""
    return rot_y(-np.radians(model.shaft_tilt_deg))


def _hub(model: TurbineModel) -> np.ndarray:
    return np.array([0.0, 0.0, model.tower_length + model.twr2shft]) + model.overhang * _shaft(model)[:, 0]


def _log_turbine(rec: rr.RecordingStream, path: str, model: TurbineModel, curved: bool) -> None:
    """Tower and nacelle in the turbine frame (tower base, z along the tower), blades in the rotor's."""
    top, rise = model.tower_length, model.twr2shft
    if len(model.tower) > 1:
        z, d = model.tower[:, 0], model.tower[:, 1]
        centers = np.column_stack([np.zeros((len(z) - 1, 2)), 0.5 * (z[1:] + z[:-1])])
        tower = rr.Cylinders3D(lengths=np.diff(z), radii=0.25 * (d[1:] + d[:-1]), centers=centers, colors=[STEEL])
    else:
        tower = rr.Cylinders3D(lengths=[top], radii=[model.tip_radius / 40], centers=[[0.0, 0.0, top / 2]])
    rec.log(f"{path}/tower", tower, static=True)
    length = 1.5 * abs(model.overhang)
    nacelle = rr.Boxes3D(
        centers=[[0.25 * model.overhang, 0.0, top + rise]], half_sizes=[[length / 2, rise, rise]], colors=[WHITE]
    )
    rec.log(f"{path}/nacelle", nacelle, static=True)
    rec.log(f"{path}/rotor/hub", rr.Ellipsoids3D(radii=[model.hub_radius], colors=[WHITE]), static=True)
    rec.log(
        f"{path}/rotor/blades",
        rr.LineStrips3D(_blades(model, curved), radii=[0.25 * float(model.blade[:, 5].max())], colors=[WHITE]),
        static=True,
    )


def _blades(model: TurbineModel, curved: bool) -> list[np.ndarray]:
    """Each blade's reference line at azimuth 0 in the rotor frame (blade 1 up), as libfast places
    its elements: precone, and prebend and sweep if the case keeps them."""
    span, curve, sweep = model.blade[:, 0], model.blade[:, 1] * curved, model.blade[:, 2] * curved
    cone = np.radians(model.precone_deg)
    x = np.array([1.0, 0.0, 0.0])
    out = []
    for k in range(model.num_blades):
        radial = rot_x(2 * np.pi * k / model.num_blades)[:, 2]
        along, normal = np.cos(cone) * radial + np.sin(cone) * x, np.cos(cone) * x - np.sin(cone) * radial
        edge = np.cross(x, radial)
        out.append(np.outer(model.hub_radius + span, along) + np.outer(curve, normal) - np.outer(sweep, edge))
    return out


# --- platforms -------------------------------------------------------------------------------------
def _log_platform(rec: rr.RecordingStream, path: str, body, case_dir: Path) -> bool:
    """The hull of a body with a hydrodynamic deck: its WAMIT panels and its HydroDyn members."""
    model = body.hydro.options.get("model") if body.hydro is not None else None
    if not isinstance(model, str):
        return False
    try:
        hd = DeckFile(DeckFile(resolve(model, case_dir)).file("HydroFile"))
        mesh, members = _panels(hd), _members(hd)
    except (OrcawindError, OSError, ValueError, KeyError, IndexError):  # not a geometry we can read
        return False
    if mesh is not None:
        vertices, normals = mesh
        triangles = np.arange(len(vertices)).reshape(-1, 4)[:, [0, 1, 2, 0, 2, 3]].reshape(-1, 3)
        hull = rr.Mesh3D(
            vertex_positions=vertices, vertex_normals=normals, triangle_indices=triangles, albedo_factor=HULL
        )
        rec.log(f"{path}/hull", hull, static=True)
    if members is not None:
        rec.log(f"{path}/members", members, static=True)
    return mesh is not None or members is not None


def _panels(hd: DeckFile) -> tuple[np.ndarray, np.ndarray] | None:
    """The first low-order WAMIT .gdf beside the deck's potential-flow data: four vertices a panel,
    mirrored by its symmetry flags, and each panel's normal at its vertices."""
    if hd.number("PotMod") != 1:
        return None
    for gdf in sorted((hd.path.parent / hd.string("PotFile")).parent.rglob("*.gdf")):
        lines = gdf.read_text(errors="replace").splitlines()
        fourth = lines[3].split() if len(lines) > 4 else []
        if not fourth or (len(fourth) > 1 and fourth[1].lstrip("-").isdigit()):
            continue  # none, or a higher-order (patch) geometry: line 4 is NPATCH IGDEF
        sx, sy = (int(v) for v in lines[2].split()[:2])
        count, panels, values = int(fourth[0]), [], []
        for line in lines[4:]:
            values += [float(v) for v in line.split()]
            if len(values) >= 12:  # one panel a read, as Fortran reads it: the rest of its last line is skipped
                panels.append(values[:12])
                values = []
                if len(panels) == count:
                    break
        quads = np.array(panels).reshape(-1, 4, 3)
        for axis, mirrored in ((0, sx), (1, sy)):
            if mirrored:
                flipped = quads[:, ::-1].copy()  # the same outward normal once mirrored
                flipped[:, :, axis] *= -1.0
                quads = np.concatenate([quads, flipped])
        normals = np.cross(quads[:, 2] - quads[:, 0], quads[:, 3] - quads[:, 1])
        normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
        return quads.reshape(-1, 3), np.repeat(normals, 4, axis=0)
    return None


def _members(hd: DeckFile) -> rr.Cylinders3D | None:
    """HydroDyn's cylindrical Morison members, the mean of their two end diameters."""
    joints = int(hd.number("NJoints"))
    members = int(hd.number("NMembers"))
    if joints < 2 or members == 0:
        return None
    xyz = {int(r[0]): r[1:4] for r in hd.rows_after("NJoints", joints, 4, skip=2)}
    key = "NPropSetsCyl" if hd.has("NPropSetsCyl") else "NPropSets"  # OpenFAST 4 adds rectangular members
    diameter = {int(r[0]): r[1] for r in hd.rows_after(key, int(hd.number(key)), 2, skip=2)}
    rows = hd.rows_after("NMembers", members, 6, skip=2)
    if key == "NPropSetsCyl":
        rows = rows[rows[:, 5] == 1]  # MSecGeom 1: cylindrical (2, rectangular, is not drawn)
    if not len(rows):
        return None
    a, b = np.array([xyz[int(j)] for j in rows[:, 1]]), np.array([xyz[int(j)] for j in rows[:, 2]])
    d = np.array([0.5 * (diameter[int(p)] + diameter[int(q)]) for p, q in rows[:, 3:5]])
    axis = b - a
    length = np.linalg.norm(axis, axis=1)
    u = axis / np.maximum(length, 1e-12)[:, None]
    # the shortest rotation taking z onto u: (z x u, 1 + z.u), normalized; a member along -z turns about x
    q = np.column_stack([-u[:, 1], u[:, 0], np.zeros(len(u)), 1.0 + u[:, 2]])
    q[q[:, 3] < 1e-9] = [1.0, 0.0, 0.0, 0.0]
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return rr.Cylinders3D(lengths=length, radii=d / 2, centers=(a + b) / 2, quaternions=q, colors=[HULL])
