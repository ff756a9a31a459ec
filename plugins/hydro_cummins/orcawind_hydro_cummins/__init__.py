"""The `cummins` hydro backend: linear potential flow from WAMIT data, in the time domain.

    (M + A_inf) qdd + integral K(tau) qd(t - tau) dtau + C q = F_exc(t) + rho g V0 e_z + F_visc

K(tau) = 2/pi integral B(omega) cos(omega tau) domega (Cummins 1962; Ogilvie 1964). A_inf goes to
the host's mass matrix (`added_mass`); the rest are the loads. First-order excitation comes from the
same wave components as the elevation. HydroDyn's additional AddF0, AddCLin, AddBLin and AddBQuad
are applied about the platform reference point.

The hydrostatic restoring C q is taken in the body's heading frame (the frame turned by its yaw), where
its roll and pitch are the tilt it is linearised about, and turned back: it does not depend on where the
hull heads. Applied to global angles instead, a pitched hull that yaws would restore its pitch about the
global y axis, a roll moment C55 pitch yaw of no physical origin (at steady12's 3.6 deg pitch, 0.03 deg of
roll). AddBLin and AddBQuad act on the body-axes velocity, as in HydroDyn (v4): hull coefficients.

Bodies are independent by default (each its own WAMIT data, the deck's). Several bodies may instead
share one multi-body WAMIT set (NBody > 1: .1, .3, .hst with 6 NBody DOFs; option `wamit`, each body
its index `wamit_body`): a body's rows of it then couple it to every body its cross terms (A(inf),
B(omega), hydrostatics) are non-zero for, through the added mass, the radiation memory of their
velocities and the hydrostatics of their motion; those bodies form one group in the host."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from orcawind import checkpoint
from orcawind.bodies import BodyState
from orcawind.errors import CaseError, DeckError, OrcawindError
from orcawind.io.data import resolve
from orcawind.io.openfast import DeckFile
from orcawind.io.wamit import radiation_dofs, read_excitation, read_hydrostatics, read_qtf, read_radiation
from orcawind.plugins import BackendContext, BackendSpec, hookimpl
from orcawind.schema import Option

from .excitation import WaveLoads
from .radiation import Convolution, StateSpace, markov_parameters, retardation_kernel

OPTIONS = {
    "model": Option(
        "string",
        "rosco:IEA-15-240-RWT-UMaineSemi",
        "OpenFAST deck whose HydroDyn file and WAMIT data to use: `rosco:NAME` or a .fst path relative to the case",
    ),
    "wamit": Option(
        "string",
        None,
        "a multi-body WAMIT set (NBody > 1) to take the radiation, hydrostatics and excitation from instead of "
        "the deck's PotFile: its root (the .1, .3, .hst files without their extension) relative to the case; "
        "the bodies naming it are coupled by its cross terms; each body's excitation refers to its own position",
    ),
    "wamit_body": Option("integer", 1, "which of the `wamit` set's bodies this one is (1 .. NBody)", positive=True),
    "radiation_tmax": Option(
        "number", None, "length of the radiation kernel; default HydroDyn's RdtnTMax", "s", positive=True
    ),
    "radiation": Option(
        "string",
        "convolution",
        "radiation memory: `convolution` (direct sum over the kernel) or `state-space` (a discrete "
        "realization of the same kernel, its fit error reported at start)",
        choices=("convolution", "state-space"),
    ),
    "radiation_states": Option(
        "integer",
        None,
        "state-space order; default the smallest that fits within radiation_fit_tolerance",
        positive=True,
    ),
    "radiation_fit_tolerance": Option(
        "number", 0.01, "state-space: largest relative misfit of the kernel when the order is chosen", positive=True
    ),
    "excitation": Option("bool", True, "first-order wave excitation"),
    "drift": Option(
        "string",
        "deck",
        "second-order drift: `full` (difference-frequency QTF), `newman` (Newman's approximation from the "
        "QTF diagonal), `mean` (mean drift only), `none`, or `deck` (as HydroDyn's DiffQTF, NewmanApp or "
        "MnDrift set it)",
        choices=("deck", "full", "newman", "mean", "none"),
    ),
    "difference_band": Option(
        "vector",
        None,
        "full QTF: the difference frequencies kept, [low, high]; default SeaState's WvLowCOffD, WvHiCOffD",
        "rad/s",
        length=2,
        minimum=0.0,
    ),
    "additional_damping": Option(
        "bool", True, "HydroDyn's AddBLin and AddBQuad (the deck's viscous damping), on the body-axes velocity"
    ),
    "extra_damping": Option(
        "vector",
        [0.0] * 6,
        "diagonal linear damping added on top, in body axes (N s/m, N m s/rad)",
        length=6,
        minimum=0.0,
    ),
    "extra_stiffness": Option(
        "vector",
        [0.0] * 6,
        "diagonal stiffness added on top, e.g. a linearised mooring (N/m, N m/rad)",
        length=6,
        minimum=0.0,
    ),
}
CHANNELS = ("Wave1Elev", "HydroFxi", "HydroFyi", "HydroFzi", "HydroMxi", "HydroMyi", "HydroMzi")
UNITS = ("m", "N", "N", "N", "N-m", "N-m", "N-m")


def matrix_after(deck: DeckFile, key: str, rows: int = 6) -> np.ndarray:
    """HydroDyn's 6x6 matrices: the key's line holds the first row, the next lines the others."""
    i = next((n for n, line in enumerate(deck.lines) if key in line.split()[6:7]), None)
    if i is None:
        raise DeckError(str(deck.path), f"key '{key}' not found")
    try:
        return np.array([[float(x) for x in deck.lines[i + k].split()[:6]] for k in range(rows)])
    except (ValueError, IndexError):
        raise DeckError(str(deck.path), f"{key}: expected a 6 x 6 matrix of numbers", i + 1) from None


class Cummins:
    def __init__(self, ctx: BackendContext):
        case, opts = ctx.case, ctx.options
        self.body = ctx.name
        fst_path = resolve(opts["model"], ctx.case_dir)
        if not fst_path.is_file():
            raise ctx.error("model", f"no such OpenFAST deck {str(fst_path)!r}")
        hd = DeckFile(DeckFile(fst_path).file("HydroFile"))
        if (members := int(hd.number("NMembers")) if hd.has("NMembers") else 0) > 0:
            ctx.note(
                f"{hd.path}: its {members} strip-theory members (NMembers) are not modelled; give the hull's "
                "viscous damping as AddBQuad or `extra_damping`"
            )
        rho, g = case.water_density, case.gravity
        ulen = hd.number("WAMITULEN")
        root = deck_root = Path(hd.path.parent / hd.string("PotFile"))
        if opts["wamit"]:
            root = resolve(opts["wamit"], ctx.case_dir)
            if not root.with_suffix(".1").is_file():
                raise ctx.error("wamit", f"no WAMIT file {str(root.with_suffix('.1'))!r}")
        dofs = radiation_dofs(root.with_suffix(".1")) if opts["wamit"] else 6
        if 6 * opts["wamit_body"] > dofs:
            raise ctx.error("wamit_body", f"{opts['wamit_body']}, but {root}.1 holds {dofs // 6} bodies")
        radiation = read_radiation(root.with_suffix(".1"), rho, ulen, dofs)
        hydrostatics = read_hydrostatics(root.with_suffix(".hst"), rho, g, ulen, dofs)
        mine = slice(6 * opts["wamit_body"] - 6, 6 * opts["wamit_body"])
        self.members = self._members(ctx, root, dofs, radiation, hydrostatics, mine)
        self.origins = {name: case.body(name).position for name in self.members}
        self.columns = np.concatenate([np.arange(6 * k, 6 * k + 6) for k in self.members.values()])
        at = 6 * list(self.members).index(self.body)
        self.own = slice(at, at + 6)  # its own columns among them
        self.added_mass_infinite = radiation.added_mass_infinite[mine][:, self.columns]
        self.stiffness = hydrostatics[mine][:, self.columns]  # on the motion of every body it couples
        self.restoring = self.stiffness[:, self.own].copy()  # its own: in its heading frame
        self.stiffness[:, self.own] = np.diag(opts["extra_stiffness"]) + matrix_after(hd, "AddCLin")  # global
        self.volume = hd.number("PtfmVol0")
        self.cob = np.array([hd.number("PtfmCOBxt"), hd.number("PtfmCOByt")])
        self.buoyancy = rho * g * self.volume * np.array([0.0, 0.0, 1.0, self.cob[1], -self.cob[0], 0.0])
        self.preload = np.array([float(hd.lines[hd.find("AddF0") + k].split()[0]) for k in range(6)])
        damping = opts["additional_damping"]
        self.linear_damping = (matrix_after(hd, "AddBLin") if damping else np.zeros((6, 6))) + np.diag(
            opts["extra_damping"]
        )
        self.quadratic_damping = matrix_after(hd, "AddBQuad") if damping else np.zeros((6, 6))
        self.origin = case.body(ctx.name).position
        # Radiation memory on the host's step.
        self.h = case.dt_global
        if np.pi / self.h < radiation.omega.max():  # HydroDyn refuses such an RdtnDT too
            raise CaseError(
                ctx.file,
                "simulation.dt_global",
                f"{self.h:g} s samples the radiation damping of {root}.1 up to pi / dt = {np.pi / self.h:.3g} rad/s, "
                f"below its highest frequency {radiation.omega.max():.3g} rad/s; expected dt_global <= "
                f"{np.pi / radiation.omega.max():.3g} s",
            )
        tmax = opts["radiation_tmax"] or hd.number("RdtnTMax")
        kernel = retardation_kernel(
            radiation.omega, radiation.damping[:, mine][:, :, self.columns], self.h, int(np.ceil(tmax / self.h))
        )
        self._instant = 0.5 * self.h * kernel[0]  # the current velocity's weight (of every body it couples)
        markov = markov_parameters(kernel, self.h)
        if opts["radiation"] == "state-space":
            if len(self.members) > 1:
                raise ctx.error("radiation", "state-space serves a body its WAMIT data couple to no other")
            self.memory = StateSpace(markov, opts["radiation_states"], opts["radiation_fit_tolerance"])
            if not self.memory.stable:
                raise ctx.error("radiation_states", f"the {self.memory.states}-state realization is unstable")
            ctx.note(
                f"radiation state space of {self.memory.states} states, kernel misfit {100 * self.memory.error:.2f} %"
            )
        else:
            self.memory = Convolution(markov)
        # the sea as it passes this body's reference point (another body elsewhere sees it earlier or later)
        depth = DeckFile(fst_path).number("WtrDpth")
        self.waves = case.waves.seen_from(float(self.origin[0]), float(self.origin[1]), depth, g)
        excitation = read_excitation(root.with_suffix(".3"), rho, g, ulen, dofs) if opts["excitation"] else None
        first = excitation.at(self.waves.omega, self.waves.direction)[:, mine] if excitation is not None else None
        drift, qtf_file = self._drift_mode(opts["drift"], hd, deck_root)  # the deck's own second-order data
        qtf = read_qtf(qtf_file, rho, g, ulen, np.degrees(self.waves.direction)) if drift != "none" else None
        band = opts["difference_band"] or self._difference_band(fst_path)
        try:
            loads = WaveLoads(self.waves, first, drift, qtf, tuple(band))
            # on the half-step grid the integrators ask for, computed once
            self._grid = 0.5 * self.h
            self._table = loads.table(self._grid, int(np.ceil((case.tmax + 2 * self.h) / self._grid)) + 1)
        except OrcawindError as exc:
            raise ctx.error("drift", str(exc)) from None
        self._wave_loads = loads
        self._velocity_now = np.zeros(len(self.columns))  # of every body it couples
        self._past = np.zeros(6)
        self._load = np.zeros(6)
        self._last_trial = (np.nan, None, None, None)
        self._time = 0.0
        self._kernel = None  # libcummins, once the host takes the trial loads from it

    # --- the host's interface ------------------------------------------------------------------
    def coupled_bodies(self) -> list[list[str]]:
        """This body and those its WAMIT data couple it to (orcawind.topology)."""
        return [list(self.members)]

    def added_mass(self) -> dict:
        return {self.body: self.added_mass_infinite[:, self.own], **self._cross(self.added_mass_infinite)}

    def linearization(self) -> dict:
        """Stiffness and damping estimates for the implicit solver's iteration matrix."""
        own = self.own
        damping = self.linear_damping + 2.0 * self.quadratic_damping * np.abs(self._velocity_now[own])[None, :]
        cross = {key: (k, self._cross(self._instant)[key]) for key, k in self._cross(self.stiffness).items()}
        return {self.body: (self.restoring + self.stiffness[:, own], damping + self._instant[:, own]), **cross}

    def native_kernels(self, index: Mapping[str, int]) -> list | None:
        """Its trial loads as a libcummins kernel on the host's bodies (`index`: their libhost indices)."""
        from .native import TrialKernel

        if not set(self.members) <= set(index):
            return None
        self._kernel = TrialKernel(
            [index[name] for name in self.members],
            np.array([self.origins[name] for name in self.members]),
            list(self.members).index(self.body),
            stiffness=self.stiffness, instant=self._instant, restoring=self.restoring, buoyancy=self.buoyancy,
            linear_damping=self.linear_damping, quadratic_damping=self.quadratic_damping,
        )  # fmt: skip
        return [self._kernel.kernel()]

    def prepare(self, t0: float, h: float) -> None:
        """The kernel's motion-independent loads at the times the integrators evaluate in t0 -> t0 + h."""
        times = [t0] if h == 0 else [t0, t0 + 0.5 * h, t0 + h]
        self._kernel.prepare(times, np.array([self._wave(t)[1:] + self.preload - self._past for t in times]))

    def _cross(self, rows: np.ndarray) -> dict[tuple[str, str], np.ndarray]:
        """The blocks of this body's rows (6 x 6 per body it couples) on the other bodies' motion."""
        names = list(self.members)
        return {(self.body, name): rows[:, 6 * i : 6 * i + 6] for i, name in enumerate(names) if name != self.body}

    def _motion(self, bodies: Mapping[str, BodyState]) -> tuple[np.ndarray, np.ndarray]:
        """Displacements and velocities of every body it couples, this one's among them."""
        states = [(bodies[name], self.origins[name]) for name in self.members]
        q = np.concatenate([state.dofs(origin) for state, origin in states])
        return q, np.concatenate([self._velocity(state) for state, _ in states])

    def initialize(self, t0: float, bodies: Mapping[str, BodyState]) -> None:
        self._time = t0
        self._velocity_now = self._motion(bodies)[1]
        self.memory.reset(self._velocity_now)
        self._past = np.zeros(6)  # no motion before t0
        self._load = self.trial_loads(t0, bodies)[self.body]
        self._past = self.memory.past()

    def trial_loads(self, t: float, bodies: Mapping[str, BodyState]) -> dict[str, np.ndarray]:
        """Loads at time t (within the current step) for trial body states, without committing them."""
        q, u = self._motion(bodies)
        load = self._wave(t)[1:] + self.preload - self.stiffness @ q - self._instant @ u - self._past
        load += self._restoring(q[self.own]) + self._damping(bodies[self.body].orientation, u[self.own])
        self._last_trial = (t, q, u, load)
        return {self.body: load}

    def load_change(self, t0: float, t1: float) -> dict[str, np.ndarray]:
        """The wave loads' change from t0 to t1: the part of the step's load change the motion does not cause."""
        return {self.body: self._wave(t1)[1:] - self._wave(t0)[1:]}

    def _restoring(self, q: np.ndarray) -> np.ndarray:
        """Buoyancy and hydrostatic restoring, taken in the heading frame and turned back to global."""
        c, s = np.cos(q[5]), np.sin(q[5])
        local = q.copy()  # roll and pitch are its tilt there; its heading is 0
        local[0], local[1], local[5] = c * q[0] + s * q[1], c * q[1] - s * q[0], 0.0
        load = self.buoyancy - self.restoring @ local
        for i in (0, 3):
            load[i], load[i + 1] = c * load[i] - s * load[i + 1], s * load[i] + c * load[i + 1]
        return load

    def _damping(self, orientation: np.ndarray, u: np.ndarray) -> np.ndarray:
        """AddBLin, AddBQuad and extra_damping on the body-axes velocity, turned back to global."""
        v = (u.reshape(2, 3) @ orientation).ravel()  # rows R^T u, R^T w
        load = self.linear_damping @ v + self.quadratic_damping @ (np.abs(v) * v)
        return -(load.reshape(2, 3) @ orientation.T).ravel()

    def advance(self, t: float, bodies: Mapping[str, BodyState]) -> None:
        q, u = self._motion(bodies)
        # the integrator's last trial is usually the end state (at t0 + h: t but for the rounding)
        t_trial, q_trial, u_trial, load = self._kernel.last() if self._kernel else self._last_trial
        same = abs(t_trial - t) <= 1e-9 * max(1.0, abs(t)) and np.array_equal(u, u_trial) and np.array_equal(q, q_trial)
        if not same:
            load = self.trial_loads(t, bodies)[self.body]
        self._load = load
        self._velocity_now = u
        self.memory.push(self._velocity_now)
        self._past = self.memory.past()  # the memory of the next step: velocities one and more steps back
        self._time = t

    def checkpoint(self) -> bytes:
        memory = {f"memory.{k}": v for k, v in self.memory.state().items()}
        return checkpoint.pack({"time": self._time, "velocity": self._velocity_now, "past": self._past,
                                "load": self._load, **memory})  # fmt: skip

    def restore(self, data: bytes) -> None:
        saved = checkpoint.unpack(data)
        self._time = float(saved["time"])
        self._velocity_now, self._past, self._load = saved["velocity"], saved["past"], saved["load"]
        self.memory.set_state({k[len("memory.") :]: v for k, v in saved.items() if k.startswith("memory.")})

    def loads(self) -> dict[str, np.ndarray]:
        return {self.body: self._load}

    def outputs(self) -> dict[str, float]:
        return dict(zip(CHANNELS, [float(self._wave(self._time)[0]), *self._load.tolist()]))

    def units(self) -> dict[str, str]:
        return dict(zip(CHANNELS, UNITS))

    def finalize(self) -> None:
        pass

    # --- parts ---------------------------------------------------------------------------------
    def _members(self, ctx: BackendContext, root: Path, dofs: int, radiation, hydrostatics, mine: slice) -> dict:
        """{case body: its index in the WAMIT set} of this body and every body its rows couple it to,
        in the set's order: the bodies whose terms in its rows are not all zero."""
        coupled = [
            k
            for k in range(dofs // 6)
            if k == mine.start // 6
            or any(
                np.any(m[..., mine, 6 * k : 6 * k + 6] != 0)
                for m in (radiation.added_mass_infinite, radiation.damping, radiation.added_mass, hydrostatics)
            )
        ]
        sharing = {mine.start // 6: self.body}  # WAMIT body index -> the case body taking it
        for body in ctx.case.bodies:
            hydro = body.hydro
            if body.name == self.body or hydro is None or hydro.spec.name != "cummins" or not hydro.options["wamit"]:
                continue
            if resolve(hydro.options["wamit"], ctx.case_dir) != root:
                continue
            k = hydro.options["wamit_body"] - 1
            if k in sharing:
                raise ctx.error("wamit_body", f"{k + 1} is both {sharing[k]!r} and {body.name!r} of {root}")
            sharing[k] = body.name
        members = {}
        for k in coupled:
            if k not in sharing:
                message = f"{root}.1 couples its body {k + 1} to this one, but no body names it (wamit_body = {k + 1})"
                raise ctx.error("wamit", message)
            if sharing[k] != self.body and ctx.case.body(sharing[k]).motion is not None:
                raise ctx.error("wamit", f"{sharing[k]!r}, coupled to this one by {root}.1, must be free")
            members[sharing[k]] = k
        return members

    @staticmethod
    def _velocity(state: BodyState) -> np.ndarray:
        return np.concatenate([state.velocity, state.angular_velocity])

    def _wave(self, t: float) -> np.ndarray:
        """Wave1Elev and the wave loads at t: from the table on its grid, else summed directly."""
        k = t / self._grid
        i = int(round(k))
        if abs(k - i) < 1e-6 and i < len(self._table):
            return self._table[i]
        return self._wave_loads.at_times(np.array([t]))[0]

    @staticmethod
    def _drift_mode(mode: str, hd: DeckFile, root: Path) -> tuple[str, Path | None]:
        """The drift model and its QTF file: as asked, or as HydroDyn's switches set it."""
        switches = {"DiffQTF": "full", "NewmanApp": "newman", "MnDrift": "mean"}
        chosen = {m: int(hd.number(key)) for key, m in switches.items() if int(hd.number(key))}
        if mode == "none" or (mode == "deck" and not chosen):
            return "none", None
        if mode == "deck":
            mode = next(iter(chosen))
        number = chosen.get(mode) or max(chosen.values(), default=12)
        return mode, root.with_suffix(f".{number}d" if number in (10, 11, 12) else f".{number}")

    @staticmethod
    def _difference_band(fst: Path) -> tuple[float, float]:
        """SeaState's WvLowCOffD and WvHiCOffD, if the deck has a SeaState file; else every difference."""
        try:
            sea = DeckFile(DeckFile(fst).file("SeaStFile"))
        except DeckError:
            return 0.0, np.inf
        return sea.number("WvLowCOffD"), sea.number("WvHiCOffD")


@hookimpl
def orcawind_backends() -> list[BackendSpec]:
    return [
        BackendSpec(
            "cummins",
            "hydro",
            Cummins,
            OPTIONS,
            "Linear potential flow from WAMIT data: Cummins equation with radiation memory, "
            "hydrostatics, first-order excitation, HydroDyn's additional damping",
        )
    ]
