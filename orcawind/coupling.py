"""The host's time loop: bodies advance one global step, then every backend follows them.

In this version the bodies follow their prescribed motion; each backend (turbine, hydro, ...)
is brought to t_{n+1} with the bodies' kinematics at t_{n+1}, and libfast sub-steps inside.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .bodies import DOF_NAMES, DOF_UNITS, BodyState
from .case import Case
from .errors import CaseError
from .io.recording import Recorder
from .plugins import Backend, BackendContext


@dataclass
class Results:
    """Every channel as a numpy array over the output times (channels['Time'])."""

    channels: dict[str, np.ndarray]
    units: dict[str, str]

    def __getitem__(self, name: str) -> np.ndarray:
        return self.channels[name]


class Simulation:
    def __init__(self, case: Case):
        self.case = case
        self.backends: list[tuple[str, Backend]] = []  # (channel prefix, backend)
        try:
            self._build(case)
        except BaseException:
            for _, backend in self.backends:
                backend.finalize()
            raise
        self._body_prefix = [f"{b.name}." if len(case.bodies) > 1 else "" for b in case.bodies]

    def _build(self, case: Case) -> None:
        many_turbines, many_bodies = len(case.turbines) > 1, len(case.bodies) > 1
        file = case.file
        for i, body in enumerate(case.bodies):
            if body.hydro is not None:
                ctx = BackendContext(body.name, body.hydro.options, case, case.directory, file, f"bodies[{i}].hydro")
                self.backends.append((f"{body.name}." if many_bodies else "", body.hydro.spec.factory(ctx)))
        for i, turbine in enumerate(case.turbines):
            ctx = BackendContext(turbine.name, turbine.backend.options, case, case.directory, file, f"turbines[{i}]")
            self.backends.append((f"{turbine.name}." if many_turbines else "", turbine.backend.spec.factory(ctx)))

    def states(self, t: float) -> dict[str, BodyState]:
        return {b.name: b.motion.state(t) for b in self.case.bodies}

    def _sample(self, t: float, states: dict[str, BodyState]) -> tuple[list[str], list[str], list[float]]:
        names, units, values = ["Time"], ["s"], [t]
        for body, prefix in zip(self.case.bodies, self._body_prefix):
            q = states[body.name].dofs(body.position)
            q[3:] = np.degrees(q[3:])
            names += [prefix + n for n in DOF_NAMES]
            units += list(DOF_UNITS)
            values += q.tolist()
        for prefix, backend in self.backends:
            out, unit = backend.outputs(), backend.units()
            names += [prefix + n for n in out]
            units += [unit.get(n, "") for n in out]
            values += list(out.values())
        return names, units, values

    def run(self, out: Path | None = None, progress=None) -> Results:
        case = self.case
        steps = int(np.ceil(case.tmax / case.dt_global - 1e-9))
        states = self.states(0.0)
        for _, backend in self.backends:
            backend.initialize(0.0, states)
        names, units, first = self._sample(0.0, states)
        keep = self._selection(names)
        rows = [[first[i] for i in keep]]
        sel_names, sel_units = [names[i] for i in keep], [units[i] for i in keep]
        recorder = Recorder(out, sel_names, sel_units, case.data) if out is not None else None
        try:
            if recorder:
                recorder.write(0.0, rows[0])
            for n in range(1, steps + 1):
                t = min(n * case.dt_global, case.tmax)
                states = self.states(t)
                for _, backend in self.backends:
                    backend.advance(t, states)
                values = self._sample(t, states)[2]
                row = [values[i] for i in keep]
                rows.append(row)
                if recorder:
                    recorder.write(t, row)
                if progress:
                    progress(t)
        finally:
            if recorder:
                recorder.close()
            for _, backend in self.backends:
                backend.finalize()
        data = np.array(rows)
        return Results({n: data[:, i] for i, n in enumerate(sel_names)}, dict(zip(sel_names, sel_units)))

    def _selection(self, names: list[str]) -> list[int]:
        wanted = self.case.channels
        if not wanted:
            return list(range(len(names)))
        missing = [w for w in wanted if w not in names]
        if missing:
            raise CaseError(
                self.case.file, "output.channels", f"unknown channel(s) {missing}; available: {', '.join(names)}"
            )
        return [0] + [names.index(w) for w in wanted if w != "Time"]


def simulate(case: Case, out: str | Path | None = None, progress=None) -> Results:
    """Run a case; write an MCAP recording to `out` if given."""
    return Simulation(case).run(Path(out) if out is not None else None, progress)
