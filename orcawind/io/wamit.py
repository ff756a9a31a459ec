"""WAMIT output files (.1, .3, .hst), redimensionalised as the WAMIT manual (ch. 4) defines:
added mass rho L^k, damping rho omega L^k, hydrostatics rho g L^k', excitation rho g L^m per unit
wave amplitude, with k = 3 + (number of rotational indices), k' = 2 + (that number), m = 2 for forces
and 3 for moments. A period of -1 stands for zero frequency, 0 for infinite frequency. Multi-body data
(NBody > 1) number the DOFs 1 .. 6 NBody, body k's six from 6 (k - 1) + 1: `dofs` says how many."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import DeckError


def _rows(path: Path, columns: tuple[int, ...], what: str) -> list[tuple[int, list[float]]]:
    """(line number, numbers) of every non-blank line; each must hold one of the `columns` counts."""
    try:
        lines = path.read_text(errors="replace").splitlines()
    except OSError as exc:
        raise DeckError(str(path), f"cannot read the WAMIT {what} file: {exc.strerror}") from None
    out = []
    for number, line in enumerate(lines, 1):
        tokens = line.split()
        if not tokens:
            continue
        try:
            values = [float(t.replace("D", "E").replace("d", "e")) for t in tokens]
        except ValueError:
            raise DeckError(
                str(path), f"expected numbers in a WAMIT {what} file, got '{line.strip()}'", number
            ) from None
        if len(values) not in columns:
            expected = " or ".join(str(c) for c in columns)
            raise DeckError(str(path), f"expected {expected} columns, got {len(values)}: '{line.strip()}'", number)
        if not np.all(np.isfinite(values)):
            raise DeckError(str(path), f"non-finite value in '{line.strip()}'", number)
        out.append((number, values))
    if not out:
        raise DeckError(str(path), f"empty WAMIT {what} file")
    return out


def _index(value: float, path: Path, line: int, count: int = 6) -> int:
    i = int(value)
    if i != value or not 1 <= i <= count:
        raise DeckError(str(path), f"DOF index {value:g} outside 1..{count}", line)
    return i - 1


def _rotational(i: int) -> int:
    return 1 if i % 6 >= 3 else 0


@dataclass
class Radiation:
    """A(omega), B(omega) for 0 < omega < inf, and the zero- and infinite-frequency added mass."""

    omega: np.ndarray  # rad/s, increasing
    added_mass: np.ndarray  # (n, dofs, dofs) kg, kg m, kg m^2
    damping: np.ndarray  # (n, dofs, dofs)
    added_mass_zero: np.ndarray | None
    added_mass_infinite: np.ndarray


def radiation_dofs(path: Path) -> int:
    """How many DOFs a .1 file's data have: 6 NBody, from its largest DOF index."""
    rows = _rows(path, (4, 5), "added-mass and damping (.1)")
    largest = max(max(v[1], v[2]) for _, v in rows)
    return 6 * max(1, int(np.ceil(largest / 6)))


def read_radiation(path: Path, rho: float, ulen: float = 1.0, dofs: int = 6) -> Radiation:
    rows = _rows(path, (4, 5), "added-mass and damping (.1)")
    scale = np.array([[ulen ** (3 + _rotational(i) + _rotational(j)) for j in range(dofs)] for i in range(dofs)])
    zero = inf = None
    by_period: dict[float, tuple[np.ndarray, np.ndarray]] = {}
    for line, v in rows:
        period, i, j = v[0], _index(v[1], path, line, dofs), _index(v[2], path, line, dofs)
        if period == -1.0 or period == 0.0:
            target = zero if period == -1.0 else inf
            if target is None:
                target = np.zeros((dofs, dofs))
                if period == -1.0:
                    zero = target
                else:
                    inf = target
            target[i, j] = v[3] * rho * scale[i, j]
            continue
        if period < 0 or len(v) != 5:
            raise DeckError(
                str(path), f"expected period > 0 with added mass and damping, got '{' '.join(map(str, v))}'", line
            )
        a, b = by_period.setdefault(period, (np.zeros((dofs, dofs)), np.zeros((dofs, dofs))))
        omega = 2 * np.pi / period
        a[i, j] = v[3] * rho * scale[i, j]
        b[i, j] = v[4] * rho * omega * scale[i, j]
    if inf is None:
        raise DeckError(str(path), "no infinite-frequency rows (period 0): the Cummins equation needs A(inf)")
    if len(by_period) < 2:
        raise DeckError(str(path), "fewer than two finite frequencies")
    periods = sorted(by_period, reverse=True)  # increasing frequency
    return Radiation(
        omega=np.array([2 * np.pi / p for p in periods]),
        added_mass=np.array([by_period[p][0] for p in periods]),
        damping=np.array([by_period[p][1] for p in periods]),
        added_mass_zero=zero,
        added_mass_infinite=inf,
    )


@dataclass
class Excitation:
    """X(omega, heading): complex force and moment per unit wave amplitude (N/m, N m/m)."""

    omega: np.ndarray  # (n,) rad/s, increasing
    heading: np.ndarray  # (m,) rad, increasing
    force: np.ndarray  # (n, m, dofs) complex

    def at(self, omega: np.ndarray, heading: float) -> np.ndarray:
        """(len(omega), dofs) complex, linear in frequency and heading; zero outside the frequency range."""
        h = np.degrees(heading)
        deg = np.degrees(self.heading)
        j = int(np.clip(np.searchsorted(deg, h) - 1, 0, len(deg) - 2)) if len(deg) > 1 else 0
        if len(deg) > 1:
            f = np.clip((h - deg[j]) / (deg[j + 1] - deg[j]), 0.0, 1.0)
            table = (1 - f) * self.force[:, j, :] + f * self.force[:, j + 1, :]
        else:
            table = self.force[:, 0, :]
        out = np.zeros((len(omega), table.shape[1]), dtype=complex)
        for k in range(table.shape[1]):
            out[:, k] = np.interp(omega, self.omega, table[:, k].real, left=0.0, right=0.0) + 1j * np.interp(
                omega, self.omega, table[:, k].imag, left=0.0, right=0.0
            )
        return out


def read_excitation(path: Path, rho: float, g: float, ulen: float = 1.0, dofs: int = 6) -> Excitation:
    rows = _rows(path, (7,), "excitation (.3)")
    table: dict[tuple[float, float], np.ndarray] = {}
    for line, v in rows:
        period, heading, i = v[0], v[1], _index(v[2], path, line, dofs)
        if period <= 0:
            continue  # zero/infinite-frequency rows carry no excitation
        scale = rho * g * ulen ** (2 + _rotational(i))
        table.setdefault((period, heading), np.zeros(dofs, dtype=complex))[i] = (v[5] + 1j * v[6]) * scale
    periods = sorted({p for p, _ in table}, reverse=True)
    headings = sorted({h for _, h in table})
    force = np.zeros((len(periods), len(headings), dofs), dtype=complex)
    for a, p in enumerate(periods):
        for b, h in enumerate(headings):
            if (p, h) not in table:
                raise DeckError(
                    str(path),
                    f"no excitation rows for period {p:g} s and heading {h:g} deg (the table must be complete)",
                )
            force[a, b] = table[p, h]
    return Excitation(np.array([2 * np.pi / p for p in periods]), np.radians(headings), force)


def read_hydrostatics(path: Path, rho: float, g: float, ulen: float = 1.0, dofs: int = 6) -> np.ndarray:
    rows = _rows(path, (3,), "hydrostatics (.hst)")
    c = np.zeros((dofs, dofs))
    for line, v in rows:
        i, j = _index(v[0], path, line, dofs), _index(v[1], path, line, dofs)
        c[i, j] = v[2] * rho * g * ulen ** (2 + _rotational(i) + _rotational(j))
    return c


@dataclass
class QuadraticTransfer:
    """The difference-frequency QTF T(omega_i, omega_j) at one heading, Hermitian (T_ji = conj T_ij),
    per unit amplitude squared (N/m^2, N m/m^2): F(t) = Re sum_ij A_i conj(A_j) T_ij e^{i (w_i - w_j) t}."""

    omega: np.ndarray  # rad/s, increasing
    values: np.ndarray  # (n, n, 6) complex

    @property
    def mean_drift(self) -> np.ndarray:
        """T_ii (n, 6), real: the mean drift per unit amplitude squared."""
        return np.real(np.einsum("iik->ik", self.values))

    def at(self, omega: np.ndarray, difference: np.ndarray) -> np.ndarray:
        """T(omega + difference, omega) (len(omega), 6), bilinear in frequency, zero outside the table."""
        index = np.arange(len(self.omega), dtype=float)
        hi = np.interp(omega + difference, self.omega, index, left=np.nan, right=np.nan)
        lo = np.interp(omega, self.omega, index, left=np.nan, right=np.nan)
        inside = np.isfinite(hi) & np.isfinite(lo)
        out = np.zeros((len(omega), 6), complex)
        hi, lo = hi[inside], lo[inside]
        i0 = np.minimum(np.floor(hi).astype(int), len(self.omega) - 2)
        j0 = np.minimum(np.floor(lo).astype(int), len(self.omega) - 2)
        fi, fj = (hi - i0)[:, None], (lo - j0)[:, None]
        t = self.values
        out[inside] = (
            (1 - fi) * (1 - fj) * t[i0, j0]
            + fi * (1 - fj) * t[i0 + 1, j0]
            + (1 - fi) * fj * t[i0, j0 + 1]
            + fi * fj * t[i0 + 1, j0 + 1]
        )
        return out


def read_qtf(path: Path, rho: float, g: float, ulen: float = 1.0, heading: float = 0.0) -> QuadraticTransfer:
    """A difference-frequency QTF file (.12d: PER1 PER2 BETA1 BETA2 I MOD PHA RE IM, one triangle or
    both) at the heading `heading` deg for both waves; second-order loads scale as rho g L^m, m = 1 for
    forces, 2 for moments. Pairs missing from both triangles are zero (a file holding only the
    diagonal serves Newman's approximation)."""
    rows = _rows(path, (9,), "second-order (QTF)")
    entries: dict[tuple[float, float], np.ndarray] = {}
    for line, v in rows:
        if v[2] != heading or v[3] != heading:
            continue
        if v[0] <= 0 or v[1] <= 0:
            raise DeckError(str(path), f"periods must be positive, got {v[0]:g} and {v[1]:g}", line)
        i = _index(v[4], path, line)
        scale = rho * g * ulen ** (1 + _rotational(i))
        entries.setdefault((v[0], v[1]), np.zeros(6, complex))[i] = complex(v[7], v[8]) * scale
    periods = sorted({p for pair in entries for p in pair}, reverse=True)
    if not any(a == b for a, b in entries) or len(periods) < 2:
        raise DeckError(str(path), f"fewer than two diagonal (equal-period) rows at heading {heading:g} deg")
    where = {p: k for k, p in enumerate(periods)}
    values = np.zeros((len(periods), len(periods), 6), complex)
    for (a, b), t in entries.items():
        values[where[a], where[b]] = t
        if (b, a) not in entries:
            values[where[b], where[a]] = np.conj(t)
    return QuadraticTransfer(np.array([2 * np.pi / p for p in periods]), values)
