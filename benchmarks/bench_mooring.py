"""Mooring speed: the UMaineSemi's three lines (50 segments each) on a platform moved by a prescribed
surge (10 m, 100 s) and heave (2 m, 20 s), 3600 s at the host's 0.2 s step, no hydrodynamics.

    python benchmarks/bench_mooring.py [--tmax 3600] [--scheme implicit|explicit]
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

CASE = """
[[bodies]]
name = "platform"
[bodies.motion]
amplitude = [10, 0, 2, 0, 0, 0]
period = [100, 0, 20, 0, 0, 0]
[mooring]
backend = "lumped"
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tmax", type=float, default=3600.0)
    parser.add_argument("--scheme", default="implicit", choices=("implicit", "explicit"))
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "mooring.toml"
        path.write_text(CASE)
        case = orcawind.load_case(path, [f"simulation.tmax={args.tmax}", f'mooring.scheme="{args.scheme}"'])
    start = time.perf_counter()
    sim = Simulation(case)
    mooring = sim.body_backends[0][1]
    nodes = sum(line.segments + 1 for line in mooring.system.lines)
    setup = time.perf_counter() - start
    start = time.perf_counter()
    sim.run()
    wall = time.perf_counter() - start
    steps = round(case.tmax / case.dt_global)
    print(
        f"{case.tmax:.0f} s of the UMaineSemi mooring ({len(mooring.system.lines)} lines, {nodes} nodes) at "
        f"dt {case.dt_global} s, {args.scheme}: {wall:.2f} s wall, {case.tmax / wall:.0f} x real time, "
        f"{1e6 * wall / steps:.0f} us per step; set-up (incl. statics) {setup:.2f} s"
    )
    print(f"peak memory {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB (whole process)")


if __name__ == "__main__":
    main()
