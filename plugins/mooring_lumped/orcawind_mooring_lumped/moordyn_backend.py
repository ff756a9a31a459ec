"""The `moordyn` mooring backend: MoorDyn itself (the `moordyn` package) on the same input file.

MoorDyn keeps no trial states, so it is coupled loosely: it steps once per host step from the
committed kinematics, and its fairlead loads are held over the next step (a lag of one host step;
MoorDyn sub-steps at its own dtM inside)."""

from __future__ import annotations

import tempfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from orcawind import checkpoint
from orcawind.bodies import BodyState, cross
from orcawind.errors import OrcawindError
from orcawind.plugins import BackendContext

from .source import OPTIONS as SOURCE_OPTIONS
from .source import mooring_source

OPTIONS = SOURCE_OPTIONS


def standalone(text: str, depth: float, gravity: float, density: float) -> str:
    """A MoorDyn file as MoorDyn reads it alone: the depth, gravity and density OpenFAST would pass,
    MoorDyn's own output off, the output list emptied (it names OpenFAST channels)."""
    lines = text.splitlines()
    out, skipping = [], False
    for line in lines:
        stripped = line.strip()
        if stripped.startswith("---") and "OUTPUTS" in stripped.upper():
            out.append(line)
            skipping = True
            continue
        if skipping:
            if stripped.upper().startswith("END"):
                out.append(line)
                skipping = False
            continue
        if len(line.split()) >= 2 and line.split()[1].lower() in ("wtrdpth", "g", "rho", "wtrdnsty", "disableoutput"):
            continue  # replaced below
        out.append(line)
        if stripped.startswith("---") and "OPTIONS" in stripped.upper():
            out += [f"{depth:g}  WtrDpth", f"{gravity:g}  g", f"{density:g}  rho", "1  disableOutput"]
    return "\n".join(out) + "\n"


class MoorDyn:
    def __init__(self, ctx: BackendContext):
        try:
            import moordyn
        except ImportError:
            raise ctx.error("backend", "the `moordyn` backend needs the moordyn package: pip install moordyn") from None
        self._md = moordyn
        case = ctx.case
        source = mooring_source(ctx)  # our reader first: clear errors, and which points ride on the body
        path, md, depth = source.path, source.file, source.depth
        self.body = source.body
        self.local = [np.array(p.position) for p in md.points.values() if p.attachment in ("vessel", "coupled")]
        if len(self.local) != len([p for p in md.points.values() if p.attachment != "fixed"]):
            raise ctx.error("file", "the moordyn backend couples Vessel/Coupled points only (no free or body points)")
        self._folder = tempfile.TemporaryDirectory(prefix="orcawind-moordyn-")
        copy = Path(self._folder.name) / path.name
        copy.write_text(standalone(path.read_text(errors="replace"), depth, case.gravity, case.water_density))
        self._system = moordyn.Create(str(copy))
        if self._system is None:
            raise ctx.error("file", f"MoorDyn could not read {path}")
        self.lines = len(md.lines)
        # FAIRTEN at the end on the body (end B, node N, unless only end A is), ANCHTEN at the other
        self.ends = [
            (0, line.segments)
            if md.points[line.point_a].attachment not in ("vessel", "coupled")
            else (line.segments, 0)
            for line in md.lines
        ]
        self._time, self._loads = 0.0, {}

    def _kinematics(self, state: BodyState) -> tuple[np.ndarray, np.ndarray, list[np.ndarray]]:
        arms = [state.orientation @ r for r in self.local]
        x = np.array([state.position + a for a in arms])
        v = np.array([state.velocity + cross(state.angular_velocity, a) for a in arms])
        return x, v, arms

    def _body_load(self, forces: np.ndarray, arms: list[np.ndarray]) -> np.ndarray:
        f = forces.reshape(-1, 3)
        return np.concatenate([f.sum(axis=0), sum(cross(a, fi) for a, fi in zip(arms, f))])

    def initialize(self, t0: float, bodies: Mapping[str, BodyState]) -> None:
        x, v, arms = self._kinematics(bodies[self.body])
        if self._md.Init(self._system, x.ravel().tolist(), v.ravel().tolist()) != 0:
            raise OrcawindError("MoorDyn failed to initialize (see its messages above)")
        forces = np.array(self._md.Step(self._system, x.ravel().tolist(), v.ravel().tolist(), t0, 0.0))
        self._time, self._state = t0, (x, v)
        self._loads = {self.body: self._body_load(forces, arms)}

    def coupled_bodies(self) -> list[list[str]]:
        """One body's points, their loads held over each step (orcawind.topology)."""
        return [[self.body]]

    def trial_loads(self, t: float, bodies: Mapping[str, BodyState]) -> dict[str, np.ndarray]:
        return self._loads  # held over the step

    def advance(self, t: float, bodies: Mapping[str, BodyState]) -> None:
        # MoorDyn moves the fairleads on x0 + v tau over the step: the chord to where the body is now
        x0, _ = self._state
        x, v, arms = self._kinematics(bodies[self.body])
        h = t - self._time
        chord = ((x - x0) / h).ravel().tolist()
        forces = np.array(self._md.Step(self._system, x0.ravel().tolist(), chord, self._time, h))
        self._time, self._state = t, (x, v)
        self._loads = {self.body: self._body_load(forces, arms)}

    def checkpoint(self) -> bytes:
        """MoorDyn's own saved system (MoorDyn_Save) with the coupling's step start and loads."""
        saved = Path(self._folder.name) / "checkpoint.moordyn"
        self._md.Save(self._system, str(saved))
        x, v = self._state
        system = np.frombuffer(saved.read_bytes(), np.uint8)
        return checkpoint.pack({"moordyn": system, "time": self._time, "x": x, "v": v, "load": self._loads[self.body]})

    def restore(self, data: bytes) -> None:
        saved = checkpoint.unpack(data)
        path = Path(self._folder.name) / "restore.moordyn"
        path.write_bytes(saved["moordyn"].tobytes())
        x, v = saved["x"], saved["v"]
        if self._md.Init_NoIC(self._system, x.ravel().tolist(), v.ravel().tolist()) != 0:
            raise OrcawindError("MoorDyn failed to initialize for a restart (see its messages above)")
        self._md.Load(self._system, str(path))
        self._time, self._state = float(saved["time"]), (x, v)
        self._loads = {self.body: saved["load"]}

    def loads(self) -> dict[str, np.ndarray]:
        return self._loads

    def outputs(self) -> dict[str, float]:
        out = {}
        for i in range(self.lines):
            line = self._md.GetLine(self._system, i + 1)
            anchor, fairlead = self.ends[i]
            out[f"FAIRTEN{i + 1}"] = float(np.linalg.norm(self._md.GetLineNodeForce(line, fairlead)))
            out[f"ANCHTEN{i + 1}"] = float(np.linalg.norm(self._md.GetLineNodeForce(line, anchor)))
        return out

    def units(self) -> dict[str, str]:
        return {k: "N" for k in self.outputs()}

    def finalize(self) -> None:
        if self._system is not None:
            self._md.Close(self._system)
            self._system = None
        self._folder.cleanup()
