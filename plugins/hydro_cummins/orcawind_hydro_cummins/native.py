"""cffi (ABI mode) binding of libcummins: the backend's trial loads as a libhost kernel (cummins.h)."""

from __future__ import annotations

import os
from functools import cache
from importlib.resources import files
from pathlib import Path

import cffi
import numpy as np

from orcawind import cabi
from orcawind.errors import OrcawindError
from orcawind.integrate import Kernel, address


@cache
def _load() -> tuple[cffi.FFI, object]:
    folder = Path(str(files("orcawind_hydro_cummins") / "_lib"))
    library = os.environ.get("ORCAWIND_LIBCUMMINS") or folder / "libcummins.so"
    return cabi.load(folder / "include" / "cummins.h", library)


class TrialKernel:
    """One body's loads in the host's Newton iterations, computed in libcummins."""

    def __init__(self, body: list[int], origin: np.ndarray, own: int, **matrices: np.ndarray):
        """`matrices`: stiffness and instant (6 x 6 count), restoring, linear_damping, quadratic_damping
        (6 x 6) and buoyancy (6), as cummins.h's lc_create takes them."""
        ffi, lib = self._ffi, self._lib = _load()
        names = ("stiffness", "instant", "restoring", "buoyancy", "linear_damping", "quadratic_damping")
        arrays = [np.ascontiguousarray(matrices[n], float) for n in names]
        error = ffi.new("char[]", 256)
        handle = lib.lc_create(
            len(body), ffi.new("int[]", body), self._pointer(np.ascontiguousarray(origin, float)), own,
            *(self._pointer(a) for a in arrays), error, 256,
        )  # fmt: skip
        if handle == ffi.NULL:
            raise OrcawindError(f"hydrodynamics kernel: {ffi.string(error).decode()}")
        self._handle = ffi.gc(handle, lib.lc_destroy)
        n = 6 * len(body)
        self._q, self._u, self._load, self._t = np.zeros(n), np.zeros(n), np.zeros(6), ffi.new("double*")
        self._last = [self._pointer(a) for a in (self._q, self._u, self._load)]

    def _pointer(self, array: np.ndarray):
        return self._ffi.cast("double*", self._ffi.from_buffer(array))

    def kernel(self) -> Kernel:
        ffi, lib = self._ffi, self._lib
        return Kernel(address(ffi, lib.lc_loads), address(ffi, lib.lc_error), address(ffi, self._handle), self)

    def prepare(self, times: list[float], constants: np.ndarray) -> None:
        """The loads the motion does not change, at each of the step's evaluation times."""
        constants = np.ascontiguousarray(constants, float)
        times_c = self._ffi.new("double[]", times)
        if self._lib.lc_prepare(self._handle, len(times), times_c, self._pointer(constants)) != 0:
            raise OrcawindError(self._ffi.string(self._lib.lc_error(self._handle)).decode())

    def last(self) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
        """The last evaluation's time, motion (q, u) and load."""
        self._lib.lc_last(self._handle, self._t, *self._last)
        return self._t[0], self._q.copy(), self._u.copy(), self._load.copy()
