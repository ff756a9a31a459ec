"""The `lumped` mooring backend: lumped-mass lines (liblumped) from a MoorDyn input file.

Fixed points are anchors; Vessel, Coupled and BodyN points ride on bodies of the case (their
coordinates in the body frame, about its reference point); Free points are solved (connections,
clump weights, buoys). The lines step with the host: every trial state of the host's Newton
iterations is a trial step of the lines from the committed state, and the dynamic stiffness of the
fairleads goes to the host's iteration matrix. Connected groups of lines and points are solved apart
(groups.py); the bodies a group's points ride on are coupled (orcawind.topology)."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from orcawind import checkpoint
from orcawind.bodies import BodyState, skew
from orcawind.errors import DeckError
from orcawind.io.moordyn import MoorDynFile
from orcawind.plugins import BackendContext, BackendSpec, hookimpl
from orcawind.schema import Option

from .groups import LineGroups
from .moordyn_backend import OPTIONS as MOORDYN_OPTIONS
from .moordyn_backend import MoorDyn
from .native import (
    COUPLED,
    EXPLICIT,
    FIXED,
    FREE,
    IMPLICIT,
    Environment,
    LineSpec,
    MooringError,
    PointSpec,
)
from .source import OPTIONS as SOURCE_OPTIONS
from .source import mooring_source

WINCH = {
    "path": Option(
        "vector", doc="point IDs of the MoorDyn file: the drum, the pulleys in order, the end (e.g. a clump weight)"
    ),
    "mode": Option(
        "string",
        "fixed",
        "unstretched length `fixed`, growing at `rate` (`payout`), or a constant `tension`",
        choices=("fixed", "payout", "tension"),
    ),
    "length": Option(
        "number",
        None,
        "unstretched length at t = 0; default the wire's length in the file's geometry",
        "m",
        positive=True,
    ),
    "rate": Option("number", 0.0, "payout: rate of the unstretched length", "m/s"),
    "tension": Option("number", 0.0, "tension: the winch's constant tension", "N", minimum=0.0),
    "ea": Option("number", 1.0e9, "fixed, payout: axial stiffness of the wire", "N", positive=True),
    "damping": Option(
        "number", 0.0, "fixed, payout: axial damping, as BA (its force at most the stretch's, EA e)", "N s", minimum=0.0
    ),
}
OPTIONS = {
    **SOURCE_OPTIONS,
    "scheme": Option(
        "string",
        "implicit",
        "line dynamics: `implicit` (generalized-alpha at the host step) or `explicit` (RK2 sub-steps)",
        choices=("implicit", "explicit"),
    ),
    "spectral_radius": Option("number", 0.8, "implicit: generalized-alpha spectral radius", minimum=0.0),
    "tolerance": Option("number", 1e-6, "implicit: Newton's node position tolerance", "m", positive=True),
    "pieces": Option(
        "integer",
        1,
        "implicit: pieces every host step is done in, to resolve fast events (a clump's snatch on its chain)",
        choices=(1, 2, 4, 8, 16, 32, 64),
    ),
    "max_pieces": Option(
        "integer",
        16,
        "implicit: where Newton fails in a host step (a clump lifting off, a wire going slack, a sudden change "
        "of the fairleads' acceleration), redo it in 2, 4, ... up to this many implicit pieces; 1 never splits",
        choices=(1, 2, 4, 8, 16, 32, 64),
    ),
    "substep": Option("number", None, "explicit: largest sub-step; default the file's dtM", "s", positive=True),
    "statics": Option("bool", True, "solve the static equilibrium of the lines before the run"),
    "current": Option("vector", [0.0, 0.0, 0.0], "uniform current velocity", "m/s", length=3),
    "seabed_slope": Option(
        "vector", [0.0, 0.0], "dz/dx and dz/dy of the seabed plane through (0, 0, -depth)", length=2
    ),
    "friction": Option(
        "vector",
        None,
        "seabed Coulomb friction coefficients across and along the line; default the file's mu_kT, mu_kA, else 0",
        length=2,
        minimum=0.0,
    ),
    "slip_velocity": Option(
        "number", 0.01, "speed over which seabed friction builds up (smooth stick-slip)", "m/s", positive=True
    ),
    "wave_kinematics": Option(
        "bool",
        False,
        "the case's waves act on the lines and points (Airy kinematics at every node: costs time with many components)",
    ),
    "node_channels": Option("bool", False, "record every line node's position (LINE<i>N<k>PX/PY/PZ), for viewers"),
    "winches": Option("tables", [], "winch wires over pulleys (`[[mooring.winches]]` tables)", schema=WINCH),
}
ANCHORED = ("fixed", "anchor")
MOVING = ("vessel", "coupled")


class Lumped:
    def __init__(self, ctx: BackendContext):
        case, opts = ctx.case, ctx.options
        source = mooring_source(ctx)
        path, md, depth = source.path, source.file, source.depth
        self.file = md
        self.bodies = self._point_bodies(md, case.bodies, source.body)
        states = {b.name: BodyState(position=b.position.copy()) for b in case.bodies}
        points = []
        for p in md.points.values():
            kind = FIXED if p.attachment in ANCHORED else FREE if p.attachment in ("free", "connect") else COUPLED
            position = np.array(p.position, float)
            if kind == COUPLED:
                position = states[self.bodies[p.id]].position + position
            slope = opts["seabed_slope"]
            seabed = -depth + slope[0] * position[0] + slope[1] * position[1]
            if kind == FIXED and position[2] < seabed - 1e-6:
                raise DeckError(
                    str(path),
                    f"point {p.id} lies at z = {position[2]:g} m, below the seabed (z = {seabed:g} m)",
                    p.line,
                )
            points.append(PointSpec(kind, tuple(position), p.mass, p.volume, p.drag_area, p.added_mass))
        ids = list(md.points)
        lines = []
        for line in md.lines:
            t = md.line_types[line.type]
            a, b = (
                np.array(points[ids.index(line.point_a)].position),
                np.array(points[ids.index(line.point_b)].position),
            )
            stretch = np.linalg.norm(b - a) / line.length - 1
            if stretch > 0.05 and all(points[ids.index(i)].kind != FREE for i in (line.point_a, line.point_b)):
                raise DeckError(
                    str(path),
                    f"line {line.id} cannot reach between its ends: {np.linalg.norm(b - a):.1f} m apart, "
                    f"{line.length:g} m long (a {100 * stretch:.0f} % stretch)",
                    line.line,
                )
            lines.append(
                LineSpec(
                    ids.index(line.point_a), ids.index(line.point_b), line.segments, line.length, t.diameter,
                    t.mass_per_length, t.ea, t.damping, t.cd, t.ca, t.cd_axial, t.ca_axial,
                    *(t.table or ((), ())),
                )
            )  # fmt: skip
        env = Environment(
            case.gravity,
            case.water_density,
            depth,
            md.option("kbot", 3.0e6),
            md.option("cbot", 3.0e5),
            tuple(opts["current"]),
            tuple(opts["seabed_slope"]),
            tuple(opts["friction"] or (md.option("mu_kT", 0.0), md.option("mu_kA", 0.0))),
            opts["slip_velocity"],
        )
        paths = []  # each winch's points, by index
        for k, winch in enumerate(opts["winches"]):
            for point in winch["path"]:
                if point != int(point) or int(point) not in md.points:
                    raise ctx.error(f"winches[{k}].path", f"no point {point:g} in {path} (points: {ids})")
            if len(winch["path"]) < 2:
                raise ctx.error(f"winches[{k}].path", "expected the drum and the end at least")
            paths.append([ids.index(int(point)) for point in winch["path"]])
        rides = {ids.index(pid): body for pid, body in self.bodies.items()}
        self.system = LineGroups(env, points, lines, rides, paths)
        substep = opts["substep"] or md.option("dtM", 1e-3)
        if opts["scheme"] == "explicit":
            self.system.set_scheme(EXPLICIT, substep, opts["tolerance"])
        else:
            self.system.set_scheme(IMPLICIT, opts["spectral_radius"], opts["tolerance"])
            if opts["pieces"] > opts["max_pieces"]:
                raise ctx.error("pieces", f"{opts['pieces']} is more than max_pieces ({opts['max_pieces']})")
            self.system.set_splitting(opts["pieces"], opts["max_pieces"])
        self.winches = []
        for k, (winch, route) in enumerate(zip(opts["winches"], paths)):
            length = winch["length"] or sum(
                np.linalg.norm(np.subtract(points[b].position, points[a].position)) for a, b in zip(route, route[1:])
            )
            value = winch["rate"] if winch["mode"] == "payout" else winch["tension"]
            try:
                index = self.system.add_winch(route, winch["mode"], winch["ea"], winch["damping"], length, value)
            except MooringError as exc:
                raise ctx.error(f"winches[{k}]", str(exc)) from None
            self.winches.append(index)
        self.free_points = [p.id for p in md.points.values() if p.attachment in ("free", "connect")]
        if opts["wave_kinematics"] and len(case.waves.omega):
            w = case.waves
            self.system.set_waves(w.omega, w.amplitude, w.phase, w.direction)
        self.node_channels = opts["node_channels"]
        self.statics = opts["statics"]
        self._note = ctx.note
        self.ids = ids
        self.local = {p.id: np.array(p.position, float) for p in md.points.values() if p.id in self.bodies}
        self.coupled = [ids[i] for i in self.system.coupled]  # point ids in the system's order
        # FAIRTEN at the end on a body (end B when both or neither are), ANCHTEN at the other
        self.fairlead_end = [int(points[ids.index(line.point_a)].kind != COUPLED) for line in md.lines]
        self.dt = case.dt_global
        self._all_rows = tuple(range(len(self.coupled)))
        self._ride_cache: dict[tuple[int, ...], list] = {}
        self._arms = np.array([self.local[pid] for pid in self.coupled]).reshape(-1, 3)  # per row, global
        self.weight = sum(line.length * (md.line_types[line.type].mass_per_length) for line in md.lines) * case.gravity
        self._time = 0.0
        self._trials: dict[int, tuple] = {}  # group -> (t, positions, velocities) of its last trial step
        self._couplings: dict[int, object] = {}  # group -> its native kernel (Coupling), stepped by the host
        self._loads: dict[str, np.ndarray] = {}

    @staticmethod
    def _point_bodies(md: MoorDynFile, bodies: list, default: str) -> dict[int, str]:
        """Which body each moving point rides on."""
        names = [b.name for b in bodies]
        out = {}
        for p in md.points.values():
            if p.attachment in MOVING:
                out[p.id] = default
            elif p.attachment.startswith("body"):
                k = int(p.attachment[4:])
                if not 1 <= k <= len(names):
                    raise DeckError(
                        str(md.path), f"point {p.id}: {p.attachment} but the case has {len(names)} bodies", p.line
                    )
                out[p.id] = names[k - 1]
        return out

    # --- the host's interface ------------------------------------------------------------------
    def coupled_bodies(self) -> list[list[str]]:
        """The bodies each group of lines and points rides on (orcawind.topology)."""
        return [sorted(group.bodies) for group in self.system.groups if group.bodies]

    def _rides(self, rows: tuple[int, ...]) -> list[tuple[str, slice | list[int], slice | list[int], np.ndarray]]:
        """The rows' coupled points by the body each rides on: (body, their places in `rows`, their rows,
        their body-frame offsets); cached, as the host asks for the same rows at every trial."""
        rides = self._ride_cache.get(rows)
        if rides is None:
            names = [self.bodies[self.coupled[row]] for row in rows]
            rides = []
            for body in dict.fromkeys(names):
                at = [k for k, name in enumerate(names) if name == body]
                own = [rows[k] for k in at]
                local = np.array([self.local[self.coupled[r]] for r in own])
                rides.append((body, _as_slice(at), _as_slice(own), local))
            self._ride_cache[rows] = rides
        return rides

    def _kinematics(self, bodies: Mapping[str, BodyState], rows: tuple[int, ...] | None = None):
        """Positions and velocities of the coupled points (of the rows given, or all) for the bodies' states."""
        rows = self._all_rows if rows is None else rows
        x, v = np.empty((len(rows), 3)), np.empty((len(rows), 3))
        for body, at, own, local in self._rides(rows):
            s = bodies[body]
            arm = self._arms[own] = local @ s.orientation.T
            x[at] = s.position + arm
            v[at] = s.velocity - arm @ skew(s.angular_velocity)  # w x arm, row by row
        return x, v

    def _body_loads(self, bodies: Mapping[str, BodyState], forces: np.ndarray, rows: tuple[int, ...]) -> dict:
        """The loads on the bodies from the forces on the coupled points of the rows given."""
        out = {}
        for body, at, _, local in self._rides(rows):
            arm, force = (local @ bodies[body].orientation.T).tolist(), forces[at].tolist()
            load = [0.0] * 6
            for (a0, a1, a2), (f0, f1, f2) in zip(arm, force):  # Python floats: a few rows, numpy costs more
                load[0] += f0
                load[1] += f1
                load[2] += f2
                load[3] += a1 * f2 - a2 * f1
                load[4] += a2 * f0 - a0 * f2
                load[5] += a0 * f1 - a1 * f0
            out[body] = np.array(load)
        return out

    def _all_loads(self, bodies: Mapping[str, BodyState]) -> dict[str, np.ndarray]:
        return self._body_loads(bodies, self.system.coupled_forces(), self._all_rows)

    def _statics(self) -> float:
        """Every group's static equilibrium, each to 1e-9 of its own lines' weight (as if it were alone)."""
        return max(group.system.statics(1e-9 * group.weight, 1000) for group in self.system.groups)

    def initialize(self, t0: float, bodies: Mapping[str, BodyState]) -> None:
        x, v = self._kinematics(bodies)
        self.system.set_coupled(x, v)
        if self.statics:
            residual = self._statics()
            self._note(f"statics in {self.system.iterations} iterations, largest residual force {residual:.3g} N")
        self._time = t0
        self._loads = self._all_loads(bodies)

    def native_kernels(self, index: Mapping[str, int]) -> list | None:
        """The groups riding on the host's bodies (`index`: their libhost indices) as liblumped kernels,
        if every such group rides on those bodies only."""
        groups = [g for g, group in enumerate(self.system.groups) if not group.bodies.isdisjoint(index)]
        if any(not self.system.groups[g].bodies <= set(index) for g in groups):
            return None
        kernels = []
        for g in groups:
            group = self.system.groups[g]
            points = [self.coupled[row] for row in group.rows]
            local = np.array([self.local[p] for p in points]).reshape(-1, 3)
            coupling = group.system.coupling(len(index), [index[self.bodies[p]] for p in points], local)
            self._couplings[g] = coupling
            kernels.append(coupling.kernel())
        return kernels

    def trial_loads(self, t: float, bodies: Mapping[str, BodyState]) -> dict[str, np.ndarray]:
        """Trial steps of the groups whose points ride on the bodies given (the host's group of them)."""
        if t <= self._time:  # the committed state itself (an integrator's start)
            return self._loads
        out = {}
        for g, group in enumerate(self.system.groups):
            if group.bodies.isdisjoint(bodies) or g in self._couplings:
                continue
            x, v = self._kinematics(bodies, group.rows)
            group.system.set_coupled(x, v)
            group.system.step(t - self._time, commit=False)
            self._trials[g] = (t, x, v)
            out.update(self._body_loads(bodies, group.system.coupled_forces(), group.rows))
        return out

    def advance(self, t: float, bodies: Mapping[str, BodyState]) -> None:
        for g, group in enumerate(self.system.groups):
            x, v = self._kinematics(bodies, group.rows)
            if g in self._couplings:  # its last trial, in libhost: the end state
                last, xt, vt = self._couplings[g].last()
                same = abs(last - t) <= 1e-9 * max(1.0, abs(t))  # t0 + h in libhost: t but for the rounding
                same = same and max(np.abs(xt - x).max(initial=0.0), np.abs(vt - v).max(initial=0.0)) <= 1e-9
            else:
                trial = self._trials.get(g)
                same = trial is not None and trial[0] == t
                same = same and np.array_equal(trial[1], x) and np.array_equal(trial[2], v)
            if same:
                group.system.commit()  # the host's last trial was this state
            else:
                group.system.set_coupled(x, v)
                group.system.step(t - self._time, commit=True)
        self._trials = {}
        self._time = t
        self._loads = self._all_loads(bodies)

    def linearization(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Each body's 6 x 6 stiffness, from its fairleads' dynamic stiffness over a host step: a
        fairlead moves by G dq = dx - [arm]x dtheta, and its force turns with the arm."""
        k3 = self.system.coupled_stiffness(dynamic=True, h=self.dt)
        forces = self.system.coupled_forces()
        g = [np.hstack([np.eye(3), -skew(arm)]) for arm in self._arms]
        out: dict[str, np.ndarray] = {}
        for i, pid in enumerate(self.coupled):
            body = self.bodies[pid]
            row = sum(
                k3[3 * i : 3 * i + 3, 3 * j : 3 * j + 3] @ g[j]
                for j, qid in enumerate(self.coupled)
                if self.bodies[qid] == body
            )
            k6 = out.setdefault(body, np.zeros((6, 6)))
            k6[:3] += row
            k6[3:] += skew(self._arms[i]) @ row
            k6[3:, 3:] -= skew(forces[i]) @ skew(self._arms[i])
        return {body: (k6, np.zeros((6, 6))) for body, k6 in out.items()}

    def static_stiffness(
        self, body: str, bodies: Mapping[str, BodyState], translation: float = 4.0, rotation: float = 4.0
    ) -> np.ndarray:
        """The body's 6 x 6 mooring stiffness by central differences of the static equilibrium over
        +-translation (m) and +-rotation (deg), the lines in equilibrium at each offset. The secant
        over a few metres is what a continuous line gives: a lumped line's local tangent carries
        the discreteness of its touch-down node (several % at 50 segments per line)."""
        from orcawind.bodies import euler_to_matrix

        base = bodies[body]
        k = np.zeros((6, 6))
        steps = [translation] * 3 + [np.radians(rotation)] * 3
        for j, step in enumerate(steps):
            loads = []
            for sign in (1.0, -1.0):
                moved = dict(bodies)
                dq = np.zeros(6)
                dq[j] = sign * step
                moved[body] = BodyState(base.position + dq[:3], euler_to_matrix(*dq[3:]) @ base.orientation, euler=None)
                x, v = self._kinematics(moved)
                self.system.set_coupled(x, 0.0 * v)
                self._statics()
                loads.append(self._all_loads(moved)[body])
            k[:, j] = -(loads[0] - loads[1]) / (2 * step)
        x, v = self._kinematics(bodies)
        self.system.set_coupled(x, 0.0 * v)
        self._statics()
        return k

    def checkpoint(self) -> bytes:
        loads = {f"load.{body}": value for body, value in self._loads.items()}
        arms = {f"arm.{pid}": arm for pid, arm in zip(self.coupled, self._arms)}
        return checkpoint.pack({"system": self.system.save_state(), "time": self._time, **loads, **arms})

    def restore(self, data: bytes) -> None:
        saved = checkpoint.unpack(data)
        self.system.restore_state(saved["system"])
        self._time = float(saved["time"])
        self._loads = {k[len("load.") :]: v for k, v in saved.items() if k.startswith("load.")}
        self._arms = np.array([saved[f"arm.{pid}"] for pid in self.coupled]).reshape(-1, 3)
        self._trials = {}

    def loads(self) -> dict[str, np.ndarray]:
        return self._loads

    def line_nodes(self) -> list[np.ndarray]:
        """Every line's node positions, (n, 3) in the global frame, end A first: for viewers."""
        return [self.system.line_nodes(i) for i in range(len(self.file.lines))]

    def outputs(self) -> dict[str, float]:
        out = {}
        for i, end in enumerate(self.fairlead_end):
            a, b = self.system.line_end_forces(i)
            fair, anchor = (b, a) if end else (a, b)
            out[f"FAIRTEN{i + 1}"] = math.hypot(*fair.tolist())
            out[f"ANCHTEN{i + 1}"] = math.hypot(*anchor.tolist())
        for k, winch in enumerate(self.winches):
            tension, unstretched, _ = self.system.winch_state(winch)
            out[f"WINCHTEN{k + 1}"], out[f"WINCHLEN{k + 1}"] = tension, unstretched
        for pid in self.free_points:
            position = self.system.point_state(self.ids.index(pid))[0]
            for axis, value in zip("XYZ", position.tolist()):
                out[f"POINT{pid}P{axis}"] = value
        if self.node_channels:
            for i in range(len(self.file.lines)):
                for k, node in enumerate(self.system.line_nodes(i).tolist()):
                    for axis, value in zip("XYZ", node):
                        out[f"LINE{i + 1}N{k}P{axis}"] = value
        return out

    def units(self) -> dict[str, str]:
        return {k: "N" if "TEN" in k else "m" for k in self.outputs()}

    def finalize(self) -> None:
        pass


def _as_slice(indices: list[int]) -> slice | list[int]:
    """Consecutive indices as a slice: numpy takes a slice for nothing, a list it converts every time."""
    if indices == list(range(indices[0], indices[0] + len(indices))):
        return slice(indices[0], indices[0] + len(indices))
    return indices


@hookimpl
def orcawind_backends() -> list[BackendSpec]:
    return [
        BackendSpec(
            "lumped",
            "mooring",
            Lumped,
            OPTIONS,
            "Lumped-mass mooring lines from a MoorDyn input file, stepped implicitly with the host",
        ),
        BackendSpec(
            "moordyn",
            "mooring",
            MoorDyn,
            MOORDYN_OPTIONS,
            "MoorDyn itself (the moordyn package) on a MoorDyn input file, coupled loosely: "
            "its fairlead loads are held over each host step",
        ),
    ]
