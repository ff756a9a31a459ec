"""Platform-only speed: the VolturnUS-S with the IEA 15 MW's mass, Cummins hydrodynamics from WAMIT
data, a 3600 s JONSWAP sea (Hs 6 m, Tp 10 s), generalized-alpha at dt 0.2 s, no turbine aerodynamics.

    python benchmarks/bench_platform.py [--tmax 3600]
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import orcawind  # noqa: E402
from orcawind.coupling import Simulation  # noqa: E402

# The platform alone: the decay example's body and hydrodynamics, a linear mooring stand-in
# (MoorPy's linearisation of the deck's lines in surge, sway and yaw) instead of the lines.
CASE = """
[environment.waves]
kind = "jonswap"
hs = 6.0
tp = 10.0
[[bodies]]
name = "platform"
dynamics = "free"
structure = "rosco:IEA-15-240-RWT-UMaineSemi"
[bodies.hydro]
backend = "cummins"
extra_stiffness = [7.2e4, 7.2e4, 0, 0, 0, 2.5e8]
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tmax", type=float, default=3600.0)
    parser.add_argument("--integrator", default="generalized-alpha", choices=("generalized-alpha", "rk4"))
    args = parser.parse_args()
    overrides = [f"simulation.tmax={args.tmax}", f"simulation.integrator={args.integrator}"]
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "platform.toml"
        path.write_text(CASE)
        case = orcawind.load_case(path, overrides)
    start = time.perf_counter()
    sim = Simulation(case)
    setup = time.perf_counter() - start
    start = time.perf_counter()
    sim.run()
    wall = time.perf_counter() - start
    steps = round(case.tmax / case.dt_global)
    print(
        f"{case.tmax:.0f} s of platform motion at dt {case.dt_global} s ({args.integrator}): {wall:.2f} s wall, "
        f"{case.tmax / wall:.0f} x real time, {1e6 * wall / steps:.0f} us per step "
        f"({sim.integrator.iterations} Newton iterations in the last); set-up {setup:.2f} s"
    )
    print(f"peak memory {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB (whole process)")


if __name__ == "__main__":
    main()
