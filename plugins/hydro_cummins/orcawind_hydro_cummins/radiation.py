"""Radiation memory: the retardation kernel from B(omega), and the host-step recursions that apply it.

    mu(t_n) = integral_0^T K(tau) u(t_n - tau) dtau ~ h/2 K_0 u_n + sum_{k>=1} Y_k u_{n-k}

with Y_k = h w_k K(k h) (trapezoidal weights). `Convolution` sums the past directly; `StateSpace`
replaces the sum by a discrete realization Y_k = C A^(k-1) B found from the Hankel matrix of the Y_k
(Kung 1978, the eigensystem realization algorithm), so a step costs O(states) instead of O(T / h)."""

from __future__ import annotations

import numpy as np

MAX_STATES = 240  # beyond this a realization costs more per step than the direct sum


def retardation_kernel(omega: np.ndarray, damping: np.ndarray, h: float, n: int) -> np.ndarray:
    """K(k h), k = 0..n (n + 1, rows, columns), by the discrete cosine transform of B (frequencies, rows,
    columns: a body's 6 x 6, or its rows of multi-body data) sampled at omega_j = j pi / (n h), j = 0..n, as
    HydroDyn does (its dOmega = pi / RdtnTMax): B linear between the WAMIT frequencies, zero at omega = 0
    and above the highest. On that grid the kernel truncated at T = n h is the transform's exact
    inverse: the trapezoidal convolution of a velocity oscillating at omega_j returns B(omega_j),
    down to B(0) = 0. A kernel from a finer frequency grid, cut at T before it has decayed, adds
    damping where B is nearly zero (the surge and pitch of a moored hull, 100 x B there)."""
    _, rows, columns = damping.shape
    grid = np.pi / (n * h) * np.arange(n + 1)
    b = np.stack(
        [np.interp(grid, np.r_[0.0, omega], np.r_[0.0, damping[:, i, j]], right=0.0)
         for i in range(rows) for j in range(columns)],
        axis=1,
    )  # fmt: skip
    # K_k = 2 / pi sum_j w_j B_j cos(pi j k / n), trapezoidal weights w_j = pi / (n h): a DCT-I, the FFT
    # of B's even extension (O(n log n): the direct sum's n x n cosines are 290 MB at h = 0.01 s)
    even = np.concatenate([b, b[-2:0:-1]])
    return (np.fft.rfft(even, axis=0).real / (n * h)).reshape(n + 1, rows, columns)


def markov_parameters(kernel: np.ndarray, h: float) -> np.ndarray:
    """Y_k = h w_k K_k for k = 1..N (N, 6, 6): the weights of the past velocities."""
    y = h * kernel[1:].copy()
    y[-1] *= 0.5
    return y


class Convolution:
    """The past as a direct sum over a ring of the last N velocities."""

    def __init__(self, markov: np.ndarray):
        n, rows, columns = markov.shape
        self._weights = markov.transpose(1, 0, 2).reshape(rows, columns * n)  # [i, (k, j)]
        self._ring = np.zeros((2 * n, columns))  # every velocity written twice, so the last N are one slice
        self._n, self._at = n, 0

    def reset(self, u: np.ndarray) -> None:
        self._ring[:] = 0.0
        self._at = 0
        self.push(u)

    def push(self, u: np.ndarray) -> None:
        """Commit the velocity of the step just completed."""
        self._at = (self._at - 1) % self._n
        self._ring[self._at] = u
        self._ring[self._at + self._n] = u

    def past(self) -> np.ndarray:
        """sum_{k>=1} Y_k u_{n+1-k} for the next step n+1."""
        return self._weights @ self._ring[self._at : self._at + self._n].reshape(-1)

    def state(self) -> dict[str, np.ndarray]:
        """The remembered velocities (for a checkpoint)."""
        return {"ring": self._ring.copy(), "at": np.array(self._at)}

    def set_state(self, saved: dict[str, np.ndarray]) -> None:
        if saved["ring"].shape != self._ring.shape:
            raise ValueError(f"radiation memory of shape {saved['ring'].shape}, expected {self._ring.shape}")
        self._ring[:], self._at = saved["ring"], int(saved["at"])


def realize(y: np.ndarray, states: int | None, tolerance: float) -> tuple[np.ndarray, ...]:
    """(A, B, C, misfit) with y_k ~ C A^(k-1) B, from the SVD of the Hankel matrix of y (n, p, p): the
    given order, else the smallest stable one within `tolerance` (else the best stable one)."""
    n, p, _ = y.shape
    blocks = n // 2
    hankel = np.block([[y[i + j] for j in range(blocks)] for i in range(blocks)])
    shifted = np.block([[y[i + j + 1] for j in range(blocks)] for i in range(blocks)])
    u, s, vt = np.linalg.svd(hankel)
    best = (None, None, None, np.inf)
    for order in [states] if states else range(2, min(len(s), MAX_STATES) + 1, 2):
        root = np.sqrt(s[:order])
        a = (u[:, :order] / root).T @ shifted @ (vt[:order].T / root)
        b, c = root[:, None] * vt[:order, :p], u[:p, :order] * root
        stable = np.abs(np.linalg.eigvals(a)).max() < 1.0
        misfit = np.linalg.norm(_impulse(a, b, c, n) - y) / np.linalg.norm(y) if stable else np.inf
        if misfit < best[3] or states:
            best = (a, b, c, misfit)
        if states or best[3] <= tolerance:
            break
    return best


def _impulse(a: np.ndarray, b: np.ndarray, c: np.ndarray, n: int) -> np.ndarray:
    out, x = np.empty((n, c.shape[0], b.shape[1])), b
    for k in range(n):
        out[k] = c @ x
        x = a @ x
    return out


def coupled_groups(markov: np.ndarray, threshold: float = 1e-3) -> list[list[int]]:
    """DOFs joined by kernel terms above `threshold` of their diagonal terms (surge-pitch, sway-roll, ...)."""
    norm = np.linalg.norm(markov, axis=0)
    scale = np.sqrt(np.diag(norm)) + 1e-300
    linked = norm / np.outer(scale, scale) > threshold
    groups: list[list[int]] = []
    for dof in range(len(norm)):
        if any(dof in g for g in groups):
            continue
        group, frontier = {dof}, [dof]
        while frontier:
            new = {j for i in frontier for j in np.nonzero(linked[i] | linked[:, i])[0]} - group
            group |= new
            frontier = list(new)
        groups.append(sorted(group))
    return groups


class StateSpace:
    """x_{n+1} = A x_n + B u_n, past_{n+1} = C x_{n+1}, A block-diagonal over the coupled groups of
    DOFs, each realized on its own. `error` is the largest relative misfit of a group's Y_k (each DOF
    pair scaled by its diagonal terms, so surge and pitch weigh alike)."""

    def __init__(self, markov: np.ndarray, states: int | None = None, tolerance: float = 0.01):
        groups = coupled_groups(markov)
        scale = np.sqrt(np.linalg.norm(np.einsum("kii->ki", markov), axis=0)) + 1e-300
        y = markov / scale[None, :, None] / scale[None, None, :]
        share = [None if states is None else max(2, round(states * len(g) / 6)) for g in groups]
        parts = [realize(y[:, g][:, :, g], k, tolerance) for g, k in zip(groups, share)]
        self.error = max(part[3] for part in parts)
        self.stable = bool(np.isfinite(self.error))
        orders = [len(part[0]) for part in parts]
        total = sum(orders)
        self.a, self.b, self.c = np.zeros((total, total)), np.zeros((total, 6)), np.zeros((6, total))
        at = 0
        for g, (a, b, c, _), order in zip(groups, parts, orders):
            block = slice(at, at + order)
            self.a[block, block] = a
            self.b[block, g] = b * scale[None, g]
            self.c[g, block] = scale[g, None] * c
            at += order
        self._x = np.zeros(total)

    @property
    def states(self) -> int:
        return len(self.a)

    def reset(self, u: np.ndarray) -> None:
        self._x = self.b @ u

    def push(self, u: np.ndarray) -> None:
        self._x = self.a @ self._x + self.b @ u

    def past(self) -> np.ndarray:
        return self.c @ self._x

    def state(self) -> dict[str, np.ndarray]:
        return {"x": self._x.copy()}

    def set_state(self, saved: dict[str, np.ndarray]) -> None:
        if saved["x"].shape != self._x.shape:
            raise ValueError(f"radiation state-space of {saved['x'].shape} states, expected {self._x.shape}")
        self._x = saved["x"].copy()
