"""Closed-loop turbine steps per second: the IEA 15 MW rotor, drivetrain and ROSCO (DISCON) at dt = 0.02 s.

Two ways of driving it: the host calling lf_step every 0.02 s (one sub-step per call), and every
0.2 s with libfast sub-stepping ten times inside (the paper's scheme). Also the whole host loop
(`orcawind.simulate`) in simulated seconds per wall-clock second.

    python benchmarks/bench_turbine.py [--seconds 300] [--tower] [--elastic]

--tower adds the same measurement with the flexible tower (the deck's four tower modes) against the rigid one;
--elastic with every structural DOF on (the tower's four modes and the blades' three per blade) against rigid.
"""

from __future__ import annotations

import argparse
import copy
import os
import resource
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from orcawind_control_rosco import prepare_infile  # noqa: E402

import orcawind  # noqa: E402
from orcawind.io.data import discon_library, rosco_deck  # noqa: E402
from orcawind.io.openfast import read_turbine_model  # noqa: E402
from orcawind.libfast import Turbine  # noqa: E402

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "iea15_fixed_rosco" / "case.toml"


def turbine(model, folder: Path) -> Turbine:
    t = Turbine(model.to_text())
    t.kinematics[2] = model.tower_base_height
    t.set_wind_steady(12.0, 150.0, 0.14)
    t.set_rotor_speed(7.56 * np.pi / 30)
    t.set_blade_pitch([np.radians(6.0)] * 3)
    t.set_controller_bladed(
        discon_library(), prepare_infile(Path(model.controller_infile), folder, 0), folder / "bench", 0.0
    )
    t.start(0.0)
    return t


def steps_per_second(model, seconds: float, host_dt: float) -> float:
    with tempfile.TemporaryDirectory() as folder:
        t = turbine(model, Path(folder))
        n = int(round(seconds / host_dt))
        start = time.perf_counter()
        for k in range(1, n + 1):
            t.step(k * host_dt)
        wall = time.perf_counter() - start
        t.end()
    return seconds / 0.02 / wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=300.0, help="simulated time per measurement")
    parser.add_argument("--tower", action="store_true", help="also: flexible tower on against off")
    parser.add_argument("--elastic", action="store_true", help="also: flexible tower and blades against rigid")
    args = parser.parse_args()
    model = read_turbine_model(rosco_deck("IEA-15-240-RWT-UMaineSemi"))
    for wanted, label, blades in ((args.tower, "tower", False), (args.elastic, "tower + blades", True)):
        if not wanted:
            continue
        flexible = copy.deepcopy(model)
        flexible.tower_dof = flexible.deck_tower_dof
        if blades:
            flexible.blade_dof = flexible.deck_blade_dof
        rigid = flex = 0.0
        for _ in range(3):  # interleaved, the best of three: the machine's other load varies
            rigid = max(rigid, steps_per_second(model, args.seconds, 0.2))
            flex = max(flex, steps_per_second(flexible, args.seconds, 0.2))
        print(f"rigid: {rigid:8.0f} sub-steps/s; {label} flexible: {flex:8.0f} sub-steps/s "
              f"({rigid / flex:.2f} x the cost)")  # fmt: skip
    for host_dt in (0.02, 0.2):
        rate = steps_per_second(model, args.seconds, host_dt)
        rate_line = f"{rate:8.0f} turbine steps/s of 0.02 s ({rate * 0.02:6.0f} x real time)"
        print(f"lf_step every {host_dt:4.2f} s, rigid: {rate_line}")
    case = orcawind.load_case(EXAMPLE, [f"simulation.tmax={args.seconds}"])
    start = time.perf_counter()
    orcawind.simulate(case)
    wall = time.perf_counter() - start
    label = "orcawind.simulate of examples/iea15_fixed_rosco (host every 0.2 s, the deck's flexible tower and blades)"
    print(f"{label}: {args.seconds / wall:6.0f} simulated s per wall s")
    print(f"peak memory {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB (whole process)")


if __name__ == "__main__":
    main()
