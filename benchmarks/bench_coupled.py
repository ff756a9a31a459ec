"""Coupled speed: the paper's Case B (examples/iea15_volturnus_case_b) for 3600 s with the paper's
steps (0.2 s host, 0.02 s turbine): free platform with Cummins hydrodynamics and full QTF, the deck's
mooring as lumped lines, the rotor with ROSCO. Reports wall time, real-time factor, peak memory and,
with --profile, where the time goes.

    python benchmarks/bench_coupled.py [--tmax 3600] [--profile] [--set KEY=VALUE ...]
"""

from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import resource
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import orcawind  # noqa: E402
from orcawind.coupling import Simulation  # noqa: E402

CASE = Path(__file__).resolve().parents[1] / "examples" / "iea15_volturnus_case_b" / "case.toml"

# Where a profile's own time is charged, by the file it is spent in.
PARTS = {
    "turbine (libfast: rotor, drivetrain, ROSCO)": ("orcawind/libfast.py", "orcawind_aero_bem"),
    "mooring (its backend's Python)": ("orcawind_mooring_lumped",),
    "hydrodynamics (its backend's Python)": ("orcawind_hydro_cummins",),
    # libhost's step runs the hydrodynamics' and the mooring's native kernels (libcummins, liblumped)
    "bodies (libhost's step with the native kernels, the host's loop)": (
        "orcawind/integrate.py",
        "orcawind/coupling.py",
        "orcawind/bodies.py",
    ),
    "recording (MCAP)": ("orcawind/io/recording.py", "mcap/", "json/"),
}


def breakdown(profile: cProfile.Profile) -> list[tuple[str, float]]:
    stats = pstats.Stats(profile).stats  # (file, line, function) -> (calls, calls, own time, total, callers)
    totals = dict.fromkeys([*PARTS, "other (numpy, Python)"], 0.0)
    for (file, _, _), (_, _, own, _, _) in stats.items():
        part = next((name for name, keys in PARTS.items() if any(k in file for k in keys)), "other (numpy, Python)")
        totals[part] += own
    return sorted(totals.items(), key=lambda kv: -kv[1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tmax", type=float, default=3600.0)
    parser.add_argument("--profile", action="store_true", help="where the time goes (adds ~30 %% overhead)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="case override")
    args = parser.parse_args()
    start = time.perf_counter()
    case = orcawind.load_case(CASE, [f"simulation.tmax={args.tmax}", *args.set])  # the wind box: cached
    sim = Simulation(case)
    setup = time.perf_counter() - start
    profile = cProfile.Profile() if args.profile else None
    start = time.perf_counter()
    if profile:
        profile.enable()
    with tempfile.TemporaryDirectory() as folder:
        sim.run(Path(folder) / "case_b.mcap")  # recorded, as a user's run is
        wall = time.perf_counter() - start
    if profile:
        profile.disable()
    steps = round(case.tmax / case.dt_global)
    print(
        f"Case B, {case.tmax:.0f} s at dt {case.dt_global} s (turbine {case.dt_turbine} s): {wall:.1f} s wall, "
        f"{case.tmax / wall:.0f} x real time, {1e3 * wall / steps:.2f} ms per host step; set-up {setup:.1f} s"
    )
    print(f"peak memory {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB (whole process)")
    print(f"{sim.integrator.evaluations / steps:.2f} evaluations of the platform's loads per host step (Newton)")
    if profile:
        own = sum(t for _, t in breakdown(profile))
        for name, seconds in breakdown(profile):
            print(f"  {100 * seconds / own:5.1f} %  {name}")


if __name__ == "__main__":
    main()
