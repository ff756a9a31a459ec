"""Wave loads in time from the sea's components: first-order excitation, and second-order drift
(mean only, Newman's approximation, or the full difference-frequency QTF).

Everything is tabulated once on a time grid: by inverse FFT when the components sit on a comb
omega_k = k d_omega whose period 2 pi / d_omega is a whole number of grid steps (JONSWAP seas and
records do), else by direct sums."""

from __future__ import annotations

import numpy as np

from orcawind.environment.waves import WaveComponents
from orcawind.errors import OrcawindError
from orcawind.io.wamit import QuadraticTransfer

DRIFT_MODES = ("none", "mean", "newman", "full")
DIRECT_FULL_QTF_LIMIT = 400  # components; the direct double sum is O(n^2) per time


class WaveLoads:
    def __init__(
        self,
        waves: WaveComponents,
        first_order: np.ndarray | None,  # X(omega_k) (n, 6) per unit amplitude, or None
        drift: str = "none",
        qtf: QuadraticTransfer | None = None,
        difference_band: tuple[float, float] = (0.0, np.inf),  # rad/s, the full QTF's difference frequencies
    ):
        if drift not in DRIFT_MODES:
            raise ValueError(f"drift must be one of {DRIFT_MODES}, got {drift!r}")
        if drift != "none" and qtf is None:
            raise ValueError(f"drift {drift!r} needs a QTF")
        self.waves, self.drift, self.qtf, self.band = waves, drift, qtf, difference_band
        amplitudes = waves.complex_amplitudes()
        self._first = first_order * amplitudes[:, None] if first_order is not None else None
        if drift in ("mean", "newman"):
            diagonal = np.stack(
                [np.interp(waves.omega, qtf.omega, qtf.mean_drift[:, k], left=0.0, right=0.0) for k in range(6)], axis=1
            )
            root = amplitudes[:, None] * np.sqrt(np.abs(diagonal))
            self._newman = (root, root * np.sign(diagonal))
            self._mean = (np.abs(amplitudes) ** 2)[:, None] * diagonal

    def table(self, grid: float, count: int) -> np.ndarray:
        """(count, 7) at t = 0, grid, 2 grid, ...: Wave1Elev, then the six loads."""
        out = np.zeros((count, 7))
        if not len(self.waves.omega):
            return out
        comb = _comb(self.waves.omega, grid)
        if comb is None:
            times = grid * np.arange(count)
            return np.concatenate([self.at_times(t) for t in np.array_split(times, max(1, count // 500))])
        n, k = comb
        d_omega = self.waves.omega[0] / k[0]

        def series(coefficients: np.ndarray, index: np.ndarray = k) -> np.ndarray:
            """sum_k c_k e^{i k d_omega t_j} (count, columns), complex: by inverse FFT when the sea repeats
            after a whole number n of grid steps, else summed directly in blocks of times."""
            if n is not None:
                spectrum = np.zeros((n, coefficients.shape[1]), complex)
                np.add.at(spectrum, index % n, coefficients)
                return (n * np.fft.ifft(spectrum, axis=0))[np.arange(count) % n]
            times = grid * np.arange(count)
            return np.concatenate(
                [
                    np.exp(1j * d_omega * np.outer(block, index)) @ coefficients
                    for block in np.array_split(times, max(1, count // 200))
                ]
            )

        out[:, 0] = series(self.waves.complex_amplitudes()[:, None]).real[:, 0]
        if self._first is not None:
            out[:, 1:] = series(self._first).real
        if self.drift == "mean":
            out[:, 1:] += self._mean.sum(axis=0)
        elif self.drift == "newman":
            out[:, 1:] += (series(self._newman[0]) * np.conj(series(self._newman[1]))).real
        elif self.drift == "full":
            differences, coefficients = self._difference_spectrum(k)
            out[:, 1:] += series(coefficients, differences).real
        return out

    def _difference_spectrum(self, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Comb indices d and coefficients S_d with F(t) = Re sum_d S_d e^{i d d_omega t}:
        S_0 = sum |A_i|^2 T_ii, S_d = 2 sum_i A_{i+d} conj(A_i) T(omega_i + d d_omega, omega_i)."""
        d_omega = self.waves.omega[0] / k[0]
        dense = np.zeros(k.max() + 1, complex)
        dense[k] = self.waves.complex_amplitudes()
        omega = d_omega * np.arange(len(dense))
        low, high = self.band
        indices, values = [], []
        last = len(dense) - 1 if not np.isfinite(high) else min(len(dense) - 1, int(high / d_omega + 1e-9))
        for d in range(int(np.ceil(low / d_omega - 1e-9)), last + 1):
            pairs = dense[d:] * np.conj(dense[: len(dense) - d])
            used = np.nonzero(pairs)[0]
            if not len(used):
                continue
            t = self.qtf.at(omega[used], np.full(len(used), d * d_omega))
            indices.append(d)
            values.append((1.0 if d == 0 else 2.0) * (pairs[used, None] * t).sum(axis=0))
        if not indices:
            return np.zeros(1, int), np.zeros((1, 6), complex)
        return np.array(indices), np.array(values)

    def at_times(self, times: np.ndarray) -> np.ndarray:
        """(len(times), 7) summed directly: for times off the table's grid."""
        waves = self.waves
        phasors = np.exp(1j * np.outer(times, waves.omega)) * waves.complex_amplitudes()[None, :]
        out = np.zeros((len(times), 7))
        out[:, 0] = phasors.sum(axis=1).real
        unit = np.exp(1j * np.outer(times, waves.omega))
        if self._first is not None:
            out[:, 1:] = (unit @ self._first).real
        if self.drift == "mean":
            out[:, 1:] += self._mean.sum(axis=0)
        elif self.drift == "newman":
            out[:, 1:] += (unit @ self._newman[0] * np.conj(unit @ self._newman[1])).real
        elif self.drift == "full":
            out[:, 1:] += np.einsum("ti,tj,ijk->tk", phasors, np.conj(phasors), self._pair_matrix()).real
        return out

    def _pair_matrix(self) -> np.ndarray:
        """T(omega_i, omega_j) (n, n, 6) inside the difference band, for seas off a comb."""
        omega = self.waves.omega
        if len(omega) > DIRECT_FULL_QTF_LIMIT:
            raise OrcawindError(
                f"the full QTF on {len(omega)} unequally spaced wave components would take O(n^2) per step; "
                f"use drift = 'newman', or a sea on an equally spaced frequency comb (JONSWAP, a record)"
            )
        if not hasattr(self, "_pairs"):
            wi, wj = np.meshgrid(omega, omega, indexing="ij")
            t = self.qtf.at(wj.ravel(), (wi - wj).ravel()).reshape(len(omega), len(omega), 6)
            difference = np.abs(wi - wj)
            t[(difference < self.band[0]) | (difference > self.band[1])] = 0.0
            self._pairs = t
        return self._pairs


def _comb(omega: np.ndarray, grid: float) -> tuple[int | None, np.ndarray] | None:
    """Integer indices k when omega = k d_omega (a comb: JONSWAP seas, records), with the FFT size when
    2 pi / d_omega is also a whole number of grid steps (else None); None off a comb."""
    steps = np.diff(omega)
    d_omega = np.min(steps[steps > 0]) if len(omega) > 1 else omega[0]
    k = omega / d_omega
    if not np.allclose(k, np.round(k), atol=1e-6):
        return None
    n = 2 * np.pi / (d_omega * grid)
    return (int(round(n)) if abs(n - round(n)) < 1e-6 else None), np.round(k).astype(int)
