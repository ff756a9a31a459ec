"""Instructions per host step of Case B, the firm measure on machines whose speed varies from day to day:
the run from t = 10 s to 20 s (50 host steps) inside a C qsort's comparison callback, so that callgrind
can collect that stretch alone. Run it under valgrind (with the Python binary itself, not a shell shim):

    valgrind --tool=callgrind --collect-atstart=no --toggle-collect='qsort*' \\
        --callgrind-out-file=case_b.callgrind "$(python -c 'import sys; print(sys.executable)')" \\
        benchmarks/bench_instructions.py
    callgrind_annotate case_b.callgrind | head      # PROGRAM TOTALS / 50: instructions per host step

Without valgrind it just runs (a check that it works)."""

from __future__ import annotations

import ctypes
import os
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import orcawind  # noqa: E402
from orcawind.coupling import Simulation  # noqa: E402

CASE = Path(__file__).resolve().parents[1] / "examples" / "iea15_volturnus_case_b" / "case.toml"
START, END = 10.0, 20.0  # s: past the start's transient


def main() -> None:
    sim = Simulation(orcawind.load_case(CASE, ["simulation.tmax=60"]))
    sim.run(until=START)
    compare = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p)

    def measured(_a, _b) -> int:
        sim.run(until=END)
        return 0

    callback = compare(measured)
    two = (ctypes.c_int * 2)()
    ctypes.CDLL(None).qsort(two, 2, ctypes.sizeof(ctypes.c_int), callback)  # one comparison: the stretch
    steps = round((END - START) / sim.case.dt_global)
    print(f"ran Case B from {START:g} to {sim.checkpoint_time:g} s ({steps} host steps) inside qsort")
    sim.finalize()


if __name__ == "__main__":
    main()
