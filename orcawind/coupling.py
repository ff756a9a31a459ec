"""The host's time loop: the global-step scheduler between turbines, bodies and their backends."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from . import checkpoint as ckpt
from .bodies import DOF_NAMES, DOF_UNITS, MOTION_NAMES, MOTION_UNITS, BodyState
from .case import Body, Case
from .errors import CaseError, DivergenceError, OrcawindError
from .integrate import BodySystem, FreeBody, GeneralizedAlpha, RungeKutta4
from .io.recording import Recorder, Recording
from .plugins import Backend, BackendContext
from .topology import connected_groups


@dataclass
class Results:
    """Every channel as a numpy array over the output times (channels['Time'])."""

    channels: dict[str, np.ndarray]
    units: dict[str, str]

    def __getitem__(self, name: str) -> np.ndarray:
        return self.channels[name]

    def frame(self):
        """The channels as a pandas DataFrame indexed by Time (needs pandas)."""
        return self.recording().frame()

    def recording(self) -> Recording:
        """The results as a Recording (what reading the run's MCAP file gives)."""
        names = list(self.channels)
        return Recording(names, dict(self.units), dict(self.channels), {})


RUNAWAY_DISTANCE = 2000.0  # m: a free body this far from where it started has run away
ITERATION_MATRIX_AGE = 1.0  # s of simulated time between updates of the backends' stiffness estimates


@dataclass
class BodyGroup:
    """Free bodies the host solves together (orcawind.topology), the prescribed bodies coupled to them,
    and the body backends acting on any of them."""

    free: range  # indices into Simulation._free
    prescribed: list[Body]
    backends: list[Backend]
    python: list[Backend] | None = None  # those whose trial loads come from Python (the rest: native kernels)


class Observer(Protocol):
    """Something that watches a run as it goes (a live view): called at every output time."""

    def start(self, sim: Simulation, names: list[str], units: list[str]) -> None: ...

    def sample(self, t: float, states: Mapping[str, BodyState], row: list[float]) -> None: ...

    def close(self) -> None: ...


class Simulation:
    """One case in time. Per host step t_n -> t_{n+1} (paper section 2.3):
    1. every turbine sub-steps to t_{n+1} towards its body's state at t_n extrapolated to t_{n+1}
       (simulation.kinematics; "held": the state at t_n, the paper's one-step lag; prescribed bodies:
       their state at t_{n+1}); its loads (sub-step mean or terminal) are then held over the step;
    2. the free bodies advance to t_{n+1} (generalized-alpha or RK4), hydrodynamics evaluated at
       the trial states inside the step, each group that nothing couples to another by itself
       (orcawind.topology); backends with a native kernel (native_kernels) give their trial loads
       inside libhost, the others through a Python callback;
    3. the body backends (hydro, ...) commit t_{n+1}."""

    def __init__(self, case: Case):
        self.case = case
        self.turbines: list[tuple[str, Backend]] = []  # (channel prefix, backend)
        self.body_backends: list[tuple[str, Backend]] = []
        self._body_prefix = [f"{b.name}." if len(case.bodies) > 1 else "" for b in case.bodies]
        self._free = [b for b in case.bodies if b.motion is None]
        self._prescribed = [b for b in case.bodies if b.motion is not None]
        self.system = None
        self.notes: list[str] = []  # what the backends report about their set-up
        self._where: dict[int, str] = {}  # id(backend) -> its table in the case, for messages
        self._n: int | None = None  # the last host step done (None: not started)
        self._t = 0.0
        self._k = self._c = None  # the iteration matrix's stiffness and damping, and since when (_n)
        try:
            self._build(case)
            if self._free:
                self._setup_free_bodies()
        except BaseException:
            self.finalize()
            raise

    def finalize(self) -> None:
        """Every backend's finalize, once (controllers' last calls, temporary files)."""
        backends, self.turbines, self.body_backends = self.backends, [], []
        for _, backend in backends:
            backend.finalize()

    @property
    def backends(self) -> list[tuple[str, Backend]]:
        return self.body_backends + self.turbines

    def _build(self, case: Case) -> None:
        many_turbines, many_bodies = len(case.turbines) > 1, len(case.bodies) > 1
        file = case.file
        for i, body in enumerate(case.bodies):
            if body.hydro is not None:
                ctx = BackendContext(
                    body.name, body.hydro.options, case, case.directory, file, f"bodies[{i}].hydro", self.notes
                )
                self.body_backends.append((f"{body.name}." if many_bodies else "", body.hydro.spec.factory(ctx)))
                self._where[id(self.body_backends[-1][1])] = f"bodies[{i}].hydro ({body.hydro.spec.name})"
        for i, mooring in enumerate(case.moorings):
            where = "mooring" if len(case.moorings) == 1 else f"mooring[{i}]"
            ctx = BackendContext(mooring.name, mooring.backend.options, case, case.directory, file, where, self.notes)
            prefix = f"{mooring.name}." if len(case.moorings) > 1 else ""
            self.body_backends.append((prefix, mooring.backend.spec.factory(ctx)))
            self._where[id(self.body_backends[-1][1])] = f"{where} ({mooring.backend.spec.name})"
        for i, turbine in enumerate(case.turbines):
            ctx = BackendContext(
                turbine.name, turbine.backend.options, case, case.directory, file, f"turbines[{i}]", self.notes
            )
            self.turbines.append((f"{turbine.name}." if many_turbines else "", turbine.backend.spec.factory(ctx)))
            self._where[id(self.turbines[-1][1])] = f"turbines[{i}] ({turbine.backend.spec.name})"

    def _setup_free_bodies(self) -> None:
        case = self.case
        for _, backend in self.body_backends:
            if not hasattr(backend, "trial_loads"):
                raise CaseError(
                    case.file,
                    "bodies",
                    f"the backend {type(backend).__name__} cannot act on a free body (it has no trial_loads)",
                )
        self._groups = self._body_groups()
        index = {b.name: i for i, b in enumerate(self._free)}
        coupling = np.zeros((6 * len(self._free), 6 * len(self._free)))  # added mass between bodies
        own = [np.zeros((6, 6)) for _ in self._free]
        for _, backend in self.body_backends + self.turbines:
            for key, block in backend.added_mass().items() if hasattr(backend, "added_mass") else ():
                if isinstance(key, tuple):  # (body a load acts on, body whose acceleration causes it)
                    if key[0] in index and key[1] in index:
                        i, j = index[key[0]], index[key[1]]
                        coupling[6 * i : 6 * i + 6, 6 * j : 6 * j + 6] += block
                elif key in index:
                    own[index[key]] = own[index[key]] + block
        free = [FreeBody(b.name, b.position, b.mass, added) for b, added in zip(self._free, own)]
        q0 = np.concatenate([b.initial[:6] for b in self._free])
        qd0 = np.concatenate([b.initial[6:] for b in self._free])
        self.system = BodySystem(free, q0, qd0, [len(group.free) for group in self._groups], coupling)
        if case.integrator == "rk4":
            self.integrator = RungeKutta4()
        else:
            self.integrator = GeneralizedAlpha(case.spectral_radius, case.newton_tolerance)
        self.system.set_gravity(case.gravity)
        self._native = self._native_kernels()

    def _native_kernels(self) -> list[Backend]:
        """Each group's backends that offer native kernels for all their loads on it, registered with
        libhost; the group's callback then asks Python for the others' only (none: no callback)."""
        native = []
        for g, group in enumerate(self._groups):
            index = {self._free[i].name: k for k, i in enumerate(group.free)}
            group.python = []
            for backend in group.backends:
                kernels = backend.native_kernels(index) if hasattr(backend, "native_kernels") else None
                if kernels is None:
                    group.python.append(backend)
                    continue
                for kernel in kernels:
                    self.system.add_kernel(g, kernel)
                if backend not in native:  # a mooring may serve several groups
                    native.append(backend)
        self.system.python_groups = {g for g, group in enumerate(self._groups) if group.python}
        return native

    def _prepare(self, t0: float, h: float) -> None:
        """The native kernels' loads known before the step t0 -> t0 + h (h = 0: the committed state)."""
        for backend in self._native:
            if hasattr(backend, "prepare"):
                backend.prepare(t0, h)

    def _body_groups(self) -> list[BodyGroup]:
        """The free bodies in groups nothing couples (orcawind.topology), with the prescribed bodies and
        the backends each group's loads need; self._free reordered so that each group's are consecutive."""
        names = [b.name for b in self.case.bodies]
        coupled = {id(b): getattr(b, "coupled_bodies", lambda: [names])() for _, b in self.body_backends}
        groups, free = [], []
        for component in connected_groups(names, [c for sets in coupled.values() for c in sets]):
            members = [b for b in self._free if b.name in component]
            if not members:
                continue
            prescribed = [b for b in self._prescribed if b.name in component]
            backends = [b for _, b in self.body_backends if any(set(c) & set(component) for c in coupled[id(b)])]
            groups.append(BodyGroup(range(len(free), len(free) + len(members)), prescribed, backends))
            free += members
        self._free = free
        return groups

    def states(self, t: float) -> dict[str, BodyState]:
        out = {b.name: b.motion.state(t) for b in self.case.bodies if b.motion is not None}
        if self.system is not None:
            s = self.system
            out.update({b.name: st for b, st in zip(self._free, s.states(accelerations=True))})
        return out

    def _forces(self, t: float, group: int, free_states: list[BodyState]) -> list[np.ndarray]:
        """The loads of the group's Python backends at the trial states (libhost adds the weight, the held
        turbine loads and the native kernels')."""
        members = self._groups[group]
        bodies = [self._free[i] for i in members.free]
        states = {b.name: b.motion.state(t) for b in members.prescribed}
        states.update({b.name: st for b, st in zip(bodies, free_states)})
        out = [np.zeros(6) for _ in bodies]
        for backend in members.python:
            loads = backend.trial_loads(t, states)
            for k, body in enumerate(bodies):
                load = loads.get(body.name)
                if load is not None:
                    out[k] += load
        return out

    def _linearization(self) -> tuple[np.ndarray, np.ndarray]:
        """The backends' stiffness and damping estimates: {body: (k, c)} blocks, and {(body, other): (k, c)}
        for the load on a body per motion of another."""
        n = 6 * len(self._free)
        index = {b.name: i for i, b in enumerate(self._free)}
        k, c = np.zeros((n, n)), np.zeros((n, n))
        for _, backend in self.body_backends:
            if hasattr(backend, "linearization"):
                for key, (kb, cb) in backend.linearization().items():
                    i, j = (index.get(key[0]), index.get(key[1])) if isinstance(key, tuple) else (index.get(key),) * 2
                    if i is not None and j is not None:
                        k[6 * i : 6 * i + 6, 6 * j : 6 * j + 6] += kb
                        c[6 * i : 6 * i + 6, 6 * j : 6 * j + 6] += cb
        return k, c

    def _turbine_loads(self, body: Body) -> np.ndarray:
        return sum((b.loads().get(body.name, np.zeros(6)) for _, b in self.turbines), np.zeros(6))

    def _hold_turbine_loads(self) -> None:
        """The turbines' loads and, balanced with the bodies' inertia, their structures' reactions."""
        for i, body in enumerate(self._free):
            self.system.applied[i] = self._turbine_loads(body)
            self.system.reactions[i] = sum(
                (b.reactions().get(body.name, np.zeros(6)) for _, b in self.turbines if hasattr(b, "reactions")),
                np.zeros(6),
            )

    def _known_load_change(self, t0: float, t1: float, held_before: np.ndarray) -> None:
        """How much the loads change over the step t0 -> t1 whatever the motion: the turbines' held loads,
        and what the body backends know ahead (the wave excitation). Newton's first iterate starts from it
        (lh_bind_load_change); called after the new loads are held."""
        change = self.system.load_change
        index = {b.name: i for i, b in enumerate(self._free)}
        change[...] = self.system.applied - held_before
        for _, backend in self.body_backends:
            for name, part in backend.load_change(t0, t1).items() if hasattr(backend, "load_change") else ():
                if name in index:
                    change[index[name]] += part

    def _sample(self, t: float, states: dict[str, BodyState]) -> tuple[list[str], list[str], list[float]]:
        names, units = ["Time"], ["s"]
        for prefix in self._body_prefix:
            names += [prefix + n for n in DOF_NAMES + MOTION_NAMES]
            units += list(DOF_UNITS + MOTION_UNITS)
        for prefix, backend in self.backends:
            out, unit = backend.outputs(), backend.units()
            names += [prefix + n for n in out]
            units += [unit.get(n, "") for n in out]
        return names, units, self._values(t, states)

    def _values(self, t: float, states: dict[str, BodyState]) -> list[float]:
        """The output row at t, in `_sample`'s order."""
        values = [t]
        for body in self.case.bodies:
            s = states[body.name]
            q = s.dofs(body.position)
            q[3:] *= 180.0 / np.pi
            rates = np.concatenate([s.velocity, s.angular_velocity, s.acceleration, s.angular_acceleration])
            rates[3:6] *= 180.0 / np.pi
            rates[9:] *= 180.0 / np.pi
            values += q.tolist() + rates.tolist()
        for _, backend in self.backends:
            values += backend.outputs().values()
        return values

    def _turbine_targets(self, t: float, h: float) -> dict[str, BodyState]:
        """Prescribed bodies at t; free ones at t - h, extrapolated to t unless the case holds them."""
        states = self.states(t)
        if self.case.kinematics == "extrapolated":
            for body in self._free:
                states[body.name] = states[body.name].extrapolated(h)
        return states

    def _check(self, t: float, states: Mapping[str, BodyState], names: list[str], values: list[float]) -> None:
        """Stop on a non-finite channel or a free body that ran away."""
        finite = np.isfinite(values)
        if not finite.all():
            raise DivergenceError(t, names[int(np.argmin(finite))], "is not finite", self._out)
        for body, prefix in zip(self.case.bodies, self._body_prefix):
            if body.motion is not None:
                continue
            q = states[body.name].dofs(body.position)
            moved = float(np.linalg.norm(q[:3] - self._start_offsets[body.name]))
            if moved > RUNAWAY_DISTANCE:
                value = f"moved {moved:.0f} m (beyond {RUNAWAY_DISTANCE:.0f} m)"
                raise DivergenceError(t, prefix + "PtfmSurge/Sway/Heave", value, self._out)

    def _start(self) -> dict[str, BodyState]:
        """Every backend and the integrator at t = 0."""
        states = self.states(0.0)
        self._start_offsets = {b.name: states[b.name].dofs(b.position)[:3] for b in self.case.bodies}
        for _, backend in self.backends:
            backend.initialize(0.0, states)
        if self.system is not None:
            self._hold_turbine_loads()
            self._prepare(0.0, 0.0)
            self.integrator.start(self.system, 0.0, self._forces)
            states = self.states(0.0)
        self._n, self._t = 0, 0.0
        return states

    def _step(self, n: int) -> dict[str, BodyState]:
        """Host step n: t_{n-1} -> t_n."""
        case, t_prev = self.case, self._t
        t = min(n * case.dt_global, case.tmax)
        if self.turbines:
            targets = self._turbine_targets(t, t - t_prev)
            for _, backend in self.turbines:
                backend.advance(t, targets)
        if self.system is not None:
            held_before = self.system.applied.copy()
            self._hold_turbine_loads()
            self._known_load_change(t_prev, t, held_before)
            if (n - 1) % self._refresh == 0:  # Newton's matrix need not be current: it converges
                self._k, self._c = self._linearization()
            self._prepare(t_prev, t - t_prev)
            self.integrator.step(self.system, t_prev, t - t_prev, self._forces, self._k, self._c)
        states = self.states(t)
        for _, backend in self.body_backends:
            backend.advance(t, states)
        for _, backend in self.turbines:
            if hasattr(backend, "correct"):
                backend.correct(states)
        self._n, self._t = n, t
        return states

    def run(
        self,
        out: Path | None = None,
        progress=None,
        observers: Sequence[Observer] = (),
        until: float | None = None,
        checkpoint: Path | None = None,
        checkpoint_every: float | None = None,
    ) -> Results:
        """Run to the case's tmax, or to `until` (s): then the backends stay alive for `checkpoint()` and
        another `run()` that goes on. A run after `restore()` starts after the checkpoint's time (its
        recording and results too). `checkpoint`: written where the run stops, and every
        `checkpoint_every` seconds of simulated time on the way."""
        case = self.case
        steps = int(np.ceil(case.tmax / case.dt_global - 1e-9))
        last = steps if until is None else min(steps, int(np.ceil(until / case.dt_global - 1e-9)))
        every = max(1, round(checkpoint_every / case.dt_global)) if checkpoint_every else 0
        recorder, self._out, rows = None, out, []
        watching: list[Observer] = []
        self._refresh = max(1, round(ITERATION_MATRIX_AGE / case.dt_global))
        fresh, stopped = self._n is None, False
        t = self._t
        try:
            states = self._start() if fresh else self.states(self._t)
            names, units, values = self._sample(self._t, states)
            keep = self._selection(names)
            sel_names, sel_units = [names[i] for i in keep], [units[i] for i in keep]
            recorder = Recorder(out, sel_names, sel_units, case.data) if out is not None else None
            for observer in observers:
                observer.start(self, sel_names, sel_units)
                watching.append(observer)
            for n in range(self._n if fresh else self._n + 1, last + 1):
                if n > self._n:
                    states = self._step(n)
                    values = self._values(self._t, states)
                t = self._t
                row = [values[i] for i in keep]
                rows.append(row)
                if recorder:
                    recorder.write(t, row)
                for observer in watching:
                    observer.sample(t, states, row)
                self._check(t, states, names, values)
                if progress:
                    progress(t)
                if every and checkpoint is not None and n % every == 0 and n < last:
                    self.checkpoint(checkpoint)
            if checkpoint is not None:
                self.checkpoint(checkpoint)
            stopped = True
        except OrcawindError as exc:
            if rows and not isinstance(exc, DivergenceError):  # say when, and that the recording is kept
                kept = f"; the recording up to then is in {out}" if out is not None else ""
                raise OrcawindError(f"the run stopped at t = {t:g} s: {exc}{kept}") from exc
            raise
        finally:
            try:
                for observer in watching:
                    observer.close()
            finally:  # whatever a watcher does, the recording is finished and the backends freed
                if recorder:
                    recorder.close()
                if not stopped or self._n >= steps:
                    self.finalize()
        data = np.array(rows).reshape(len(rows), len(sel_names))
        return Results({n: data[:, i] for i, n in enumerate(sel_names)}, dict(zip(sel_names, sel_units)))

    @property
    def checkpoint_time(self) -> float:
        """The time a checkpoint written now holds (the last host step done)."""
        return self._t

    def checkpoint(self, path: str | Path) -> None:
        """Write the whole state at the last host step done (atomically), for `restore` to go on from."""
        if self._n is None or not self.backends:
            raise ckpt.CheckpointError("nothing to checkpoint: the run has not started, or it has ended")
        arrays: dict[str, np.ndarray] = {"loop": np.array([self._n, self._t])}
        for i, (_, backend) in enumerate(self.backends):
            arrays[f"backend{i}"] = np.frombuffer(self._state_call(backend, "checkpoint")(), np.uint8)
        arrays["start_offsets"] = np.array([self._start_offsets[b.name] for b in self.case.bodies])
        if self.system is not None:
            arrays.update({f"bodies.{k}": v for k, v in self.system.arrays().items()})
            arrays["integrator"] = self.integrator.save(self.system)
            arrays["iteration_stiffness"], arrays["iteration_damping"] = self._k, self._c
        ckpt.write(Path(path), self.case.data, arrays)

    def _state_call(self, backend: Backend, name: str):
        """The backend's checkpoint() or restore(), or an error naming its table if it has none."""
        call = getattr(backend, name, None)
        if call is None:
            raise ckpt.CheckpointError(
                f"{self._where[id(backend)]}: the backend {type(backend).__name__} cannot be "
                f"{'checkpointed' if name == 'checkpoint' else 'restored'} (it has no {name}())"
            )
        return call

    def restore(self, path: str | Path) -> None:
        """Take a checkpoint's state (before `run`, which then goes on from its time); the case must be the
        one that wrote it, but for its output section."""
        if self._n is not None:
            raise ckpt.CheckpointError(f"restore {path}: this simulation has run already; restore into a new one")
        content = ckpt.read(Path(path))
        ckpt.check_case(Path(path), content["case"], self.case.data, self.case.file)
        for i, (_, backend) in enumerate(self.backends):
            self._state_call(backend, "restore")(content[f"backend{i}"].tobytes())
        offsets = content["start_offsets"]
        self._start_offsets = {b.name: offsets[i] for i, b in enumerate(self.case.bodies)}
        if self.system is not None:
            self.system.set_arrays({k: content[f"bodies.{k}"] for k in self.system.ARRAYS})
            self.integrator.resume(self.system, self._forces, content["integrator"])
            self._k, self._c = content["iteration_stiffness"], content["iteration_damping"]
        n, t = content["loop"]
        self._n, self._t = int(n), float(t)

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


def simulate(case: Case, out: str | Path | None = None, progress=None, observers: Sequence[Observer] = ()) -> Results:
    """Run a case; write an MCAP recording to `out` if given."""
    return Simulation(case).run(Path(out) if out is not None else None, progress, observers)
