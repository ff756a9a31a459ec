"""The `cummins` hydro backend: linear potential flow from WAMIT data, in the time domain.

    (M + A_inf) qdd + integral K(tau) qd(t - tau) dtau + C q = F_exc(t) + rho g V0 e_z + F_visc

K(tau) = 2/pi integral B(omega) cos(omega tau) domega (Cummins 1962; Ogilvie 1964). A_inf goes to
the host's mass matrix (`added_mass`); the rest are the loads. First-order excitation comes from the
same wave components as the elevation. HydroDyn's additional AddF0, AddCLin, AddBLin and AddBQuad
are applied about the platform reference point."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from orcawind.bodies import BodyState
from orcawind.io.data import resolve
from orcawind.io.openfast import DeckFile
from orcawind.io.wamit import read_excitation, read_hydrostatics, read_qtf_diagonal, read_radiation
from orcawind.plugins import BackendContext, BackendSpec, hookimpl
from orcawind.schema import Option

OPTIONS = {
    "model": Option(
        "string",
        "rosco:IEA-15-240-RWT-UMaineSemi",
        "OpenFAST deck whose HydroDyn file and WAMIT data to use: `rosco:NAME` or a .fst path relative to the case",
    ),
    "radiation_tmax": Option(
        "number", None, "length of the radiation kernel; default HydroDyn's RdtnTMax", "s", positive=True
    ),
    "excitation": Option("bool", True, "first-order wave excitation"),
    "drift": Option(
        "string",
        "deck",
        "second-order drift: `newman` (mean and slow drift, Newman's approximation "
        "from the QTF diagonal), `none`, or `deck` (newman when HydroDyn's MnDrift, NewmanApp or DiffQTF "
        "names a QTF file)",
        choices=("deck", "newman", "none"),
    ),
    "additional_damping": Option("bool", True, "HydroDyn's AddBLin and AddBQuad (the deck's viscous damping)"),
    "extra_damping": Option(
        "vector", [0.0] * 6, "diagonal linear damping added on top (N s/m, N m s/rad)", length=6, minimum=0.0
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


def retardation_kernel(omega: np.ndarray, damping: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """K(tau) (len(tau), 6, 6) by the cosine transform of B(omega), B linear between the WAMIT
    frequencies and to zero at omega = 0, truncated at the highest frequency."""
    fine = np.linspace(0.0, omega[-1], 4000)
    b = np.stack(
        [np.interp(fine, np.r_[0.0, omega], np.r_[0.0, damping[:, i, j]]) for i in range(6) for j in range(6)], axis=1
    )  # (n, 36)
    weights = np.full(len(fine), fine[1] - fine[0])
    weights[[0, -1]] *= 0.5
    cosine = np.cos(np.outer(tau, fine)) * weights  # (len(tau), n)
    return (2 / np.pi * cosine @ b).reshape(len(tau), 6, 6)


def matrix_after(deck: DeckFile, key: str, rows: int = 6) -> np.ndarray:
    """HydroDyn's 6x6 matrices: the key's line holds the first row, the next lines the others."""
    from orcawind.errors import DeckError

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
        rho, g = case.water_density, case.gravity
        ulen = hd.number("WAMITULEN")
        root = Path(hd.path.parent / hd.string("PotFile"))
        radiation = read_radiation(root.with_suffix(".1"), rho, ulen)
        self.added_mass_infinite = radiation.added_mass_infinite
        self.hydrostatics = read_hydrostatics(root.with_suffix(".hst"), rho, g, ulen) + np.diag(opts["extra_stiffness"])
        self.volume = hd.number("PtfmVol0")
        self.cob = np.array([hd.number("PtfmCOBxt"), hd.number("PtfmCOByt")])
        self.buoyancy = rho * g * self.volume * np.array([0.0, 0.0, 1.0, self.cob[1], -self.cob[0], 0.0])
        self.preload = np.array([float(hd.lines[hd.find("AddF0") + k].split()[0]) for k in range(6)])
        self.hydrostatics = self.hydrostatics + matrix_after(hd, "AddCLin")
        damping = opts["additional_damping"]
        self.linear_damping = (matrix_after(hd, "AddBLin") if damping else np.zeros((6, 6))) + np.diag(
            opts["extra_damping"]
        )
        self.quadratic_damping = matrix_after(hd, "AddBQuad") if damping else np.zeros((6, 6))
        self.origin = case.body(ctx.name).position
        # Radiation memory on the host's step.
        self.h = case.dt_global
        tmax = opts["radiation_tmax"] or hd.number("RdtnTMax")
        n = int(np.ceil(tmax / self.h))
        self.kernel = retardation_kernel(radiation.omega, radiation.damping, self.h * np.arange(n + 1))
        self.kernel[-1] *= 0.5  # trapezoidal end weight; the k = 0 weight is applied in `_radiation`
        self.history = np.zeros((n + 1, 6))  # history[k] = velocity k steps back (history[0]: current step)
        waves = case.waves
        excitation = read_excitation(root.with_suffix(".3"), rho, g, ulen) if opts["excitation"] else None
        self.waves = waves
        self.wave_force = (
            excitation.at(waves.omega, waves.direction) * waves.complex_amplitudes()[:, None]
            if excitation is not None and len(waves.omega)
            else np.zeros((0, 6), complex)
        )
        self.drift = self._drift_amplitudes(opts["drift"], hd, root, rho, g, ulen)
        # The excitation on the half-step grid the integrators ask for, computed once.
        self._grid = 0.5 * self.h
        times = np.arange(0.0, case.tmax + 2 * self.h, self._grid)
        self._exc_table = self._excitation_grid(len(times))
        self._past = np.zeros(6)
        self._load = np.zeros(6)
        self._time = 0.0

    # --- the host's interface ------------------------------------------------------------------
    def added_mass(self) -> dict[str, np.ndarray]:
        return {self.body: self.added_mass_infinite}

    def linearization(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Stiffness and damping estimates for the implicit solver's iteration matrix."""
        u = self.history[0]
        damping = self.linear_damping + 2.0 * self.quadratic_damping * np.abs(u)[None, :]
        return {self.body: (self.hydrostatics, damping + 0.5 * self.h * self.kernel[0])}

    def initialize(self, t0: float, bodies: Mapping[str, BodyState]) -> None:
        self._time = t0
        self.history[:] = 0.0
        self.history[0] = self._velocity(bodies[self.body])
        self._past = self.h * np.einsum("kij,kj->i", self.kernel[1:], self.history[:-1])
        self._load = self.trial_loads(t0, bodies)[self.body]

    def trial_loads(self, t: float, bodies: Mapping[str, BodyState]) -> dict[str, np.ndarray]:
        """Loads at time t (within the current step) for trial body states, without committing them."""
        state = bodies[self.body]
        q = state.dofs(self.origin)
        u = self._velocity(state)
        radiation = 0.5 * self.h * self.kernel[0] @ u + self._past
        viscous = self.linear_damping @ u + self.quadratic_damping @ (np.abs(u) * u)
        load = self._excitation(t) + self.buoyancy + self.preload - self.hydrostatics @ q - radiation - viscous
        return {self.body: load}

    def advance(self, t: float, bodies: Mapping[str, BodyState]) -> None:
        self._load = self.trial_loads(t, bodies)[self.body]
        self.history = np.roll(self.history, 1, axis=0)
        self.history[0] = self._velocity(bodies[self.body])
        # the memory of the next step: velocities one and more steps back
        self._past = self.h * np.einsum("kij,kj->i", self.kernel[1:], self.history[:-1])
        self._time = t

    def loads(self) -> dict[str, np.ndarray]:
        return {self.body: self._load}

    def outputs(self) -> dict[str, float]:
        values = [float(self.waves.elevation(self._time)[0]) if len(self.waves.omega) else 0.0, *self._load.tolist()]
        return dict(zip(CHANNELS, values))

    def units(self) -> dict[str, str]:
        return dict(zip(CHANNELS, UNITS))

    def finalize(self) -> None:
        pass

    # --- parts ---------------------------------------------------------------------------------
    @staticmethod
    def _velocity(state: BodyState) -> np.ndarray:
        return np.concatenate([state.velocity, state.angular_velocity])

    def _excitation(self, t: float) -> np.ndarray:
        k = t / self._grid
        i = int(round(k))
        if abs(k - i) < 1e-6 and i < len(self._exc_table):
            return self._exc_table[i]
        return self._excitation_direct(np.array([t]))[0]

    def _excitation_direct(self, times: np.ndarray) -> np.ndarray:
        """First order, sum of Re(X a e^{i (omega t + phase)}), plus the Newman drift Re(Z1 conj(Z2)) with
        Z1 = sum a sqrt|T_ii| e^{i (omega t + phase)} and Z2 the same with the sign of T_ii: its i = j terms
        are the mean drift a^2 T_ii, the others Newman's slow drift. (len(times), 6)."""
        if not len(self.waves.omega):
            return np.zeros((len(times), 6))
        phasors = np.exp(1j * np.outer(times, self.waves.omega))
        out = (phasors @ self.wave_force).real if len(self.wave_force) else np.zeros((len(times), 6))
        if self.drift is not None:
            root, signed = self.drift
            out += (phasors @ root * np.conj(phasors @ signed)).real
        return out

    def _excitation_grid(self, count: int) -> np.ndarray:
        """The excitation at t = 0, grid, 2 grid, ...: by inverse FFT when the components sit on a
        frequency comb d_omega k whose period 2 pi / d_omega is a whole number of grid steps (JONSWAP
        and records do), else summed directly."""
        omega = self.waves.omega
        if not len(omega):
            return np.zeros((count, 6))
        d_omega = np.min(np.diff(omega)) if len(omega) > 1 else omega[0]
        k = omega / d_omega
        n = 2 * np.pi / (d_omega * self._grid)
        if np.allclose(k, np.round(k), atol=1e-6) and abs(n - round(n)) < 1e-6:
            n, k = int(round(n)), np.round(k).astype(int)

            def series(coefficients: np.ndarray) -> np.ndarray:  # sum_k c_k e^{i omega_k t_j}, complex
                spectrum = np.zeros((n, 6), complex)
                np.add.at(spectrum, k % n, coefficients)
                return (n * np.fft.ifft(spectrum, axis=0))[np.arange(count) % n]  # the sea repeats after n steps

            out = series(self.wave_force).real if len(self.wave_force) else np.zeros((count, 6))
            if self.drift is not None:
                out += (series(self.drift[0]) * np.conj(series(self.drift[1]))).real
            return out
        times = self._grid * np.arange(count)
        return np.concatenate([self._excitation_direct(c) for c in np.array_split(times, max(1, count // 500))])

    def _drift_amplitudes(self, mode: str, hd: DeckFile, root: Path, rho: float, g: float, ulen: float):
        """(a sqrt|T_ii| e^{i phase}, the same times sign T_ii) per component and DOF, or None."""
        suffix = None
        if mode in ("deck", "newman"):
            for key in ("MnDrift", "NewmanApp", "DiffQTF"):
                number = int(hd.number(key))
                if number:
                    suffix = f".{number}d" if number in (10, 11, 12) else f".{number}"
                    break
            if suffix is None and mode == "newman":
                suffix = ".12d"
        if suffix is None or not len(self.waves.omega):
            return None
        omega, t = read_qtf_diagonal(root.with_suffix(suffix), rho, g, ulen, np.degrees(self.waves.direction))
        tii = np.stack([np.interp(self.waves.omega, omega, t[:, k], left=0.0, right=0.0) for k in range(6)], axis=1)
        amplitude = self.waves.complex_amplitudes()[:, None] * np.sqrt(np.abs(tii))
        return amplitude, amplitude * np.sign(tii)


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
