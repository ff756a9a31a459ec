"""BEM rotor evaluations per second for the IEA 15 MW (3 blades x 50 elements) on one core.

Each evaluation is one libfast sub-step: element kinematics, a BEM solve per element, loads
integrated to the tower base. "warm": time-marching with the previous sub-step's inflow angles
as starting points (how a simulation runs); "jumping": the blade pitch jumps 3 deg between
evaluations, so every solve starts far from its answer. The warm case runs with each unsteady model
(quasi-steady BEM, DBEMT, DBEMT + dynamic stall as the deck sets them) to show what they cost, on the
rigid turbine (the rotor evaluation alone) and with the deck's flexible tower and blades (the whole
turbine sub-step of a coupled run, the structure solved with the rotor).

    python benchmarks/bench_rotor.py [--seconds 3] [--rounds 6]
"""

from __future__ import annotations

import argparse
import copy
import os
import platform
import resource
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # numpy's idle BLAS threads would share the core

import numpy as np  # noqa: E402

from orcawind.io.data import rosco_deck  # noqa: E402
from orcawind.io.openfast import read_turbine_model  # noqa: E402
from orcawind.libfast import Turbine  # noqa: E402


def turbine(model, dt: float) -> Turbine:
    t = Turbine(model.to_text())
    t.kinematics[2] = model.tower_base_height
    t.set_wind_steady(12.0, 150.0, 0.14)
    t.set_rotor_speed(7.56 * np.pi / 30)
    t.set_blade_pitch([np.radians(6.3)] * 3)
    t.set_time_step(dt)
    t.start(0.0)
    return t


def warm(model, seconds: float) -> float:
    """Sub-steps of 0.02 s inside 0.2 s host steps with the platform surging and pitching."""
    t = turbine(model, 0.02)
    k = t.kinematics
    n, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        n += 10
        tt = 0.02 * n
        k[0], k[12] = 2.0 * np.sin(0.1 * tt), 0.2 * np.cos(0.1 * tt)
        pitch = np.radians(3.0) * np.sin(0.2 * tt)
        c, s = np.cos(pitch), np.sin(pitch)
        k[3:12] = [c, 0, s, 0, 1, 0, -s, 0, c]
        t.step(tt)
    return n / (time.perf_counter() - start), t.output("BEMIter")


def jumping(model, seconds: float) -> float:
    """Re-evaluations at one time with the pitch jumping by 3 deg each time."""
    t = turbine(model, 0.02)
    n, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        t.set_blade_pitch([np.radians(6.3 + 3.0 * (n % 2))] * 3)
        t.step(t.time)
        n += 1
    return n / (time.perf_counter() - start), t.output("BEMIter")


MODELS = (("quasi-steady BEM", 0, 0), ("DBEMT", 2, 0), ("DBEMT + B-L stall", 2, 3), ("DBEMT + Oye stall", 2, 6))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0, help="per configuration, spread over the rounds")
    parser.add_argument("--rounds", type=int, default=6)
    args = parser.parse_args()
    deck = read_turbine_model(rosco_deck("IEA-15-240-RWT-UMaineSemi"))
    elements = deck.num_blades * len(deck.blade)
    print(f"IEA 15 MW rotor, {elements} elements, {platform.processor() or platform.machine()}")
    # The configurations take turns, each keeping its best round: a shared machine's slow spells then
    # fall on all of them instead of deciding their ratios.
    configurations = {}
    for structure in ("rigid", "flexible"):
        for label, dbemt, ua in MODELS:
            model = copy.deepcopy(deck)
            model.bem.dbemt_mode, model.bem.ua_mode = dbemt, ua
            if structure == "flexible":  # the deck's tower and blade modes, as a coupled run takes them
                model.tower_dof, model.blade_dof = model.deck_tower_dof, model.deck_blade_dof
            configurations[structure, label] = model
    best = dict.fromkeys(configurations, (0.0, 0.0))
    for _ in range(args.rounds):
        for key, model in configurations.items():
            rate, iters = warm(model, args.seconds / args.rounds)
            best[key] = max(best[key], (rate, iters))
    for structure in ("rigid", "flexible"):
        baseline = best[structure, MODELS[0][0]][0]
        for label, _, _ in MODELS:
            rate, iters = best[structure, label]
            print(
                f"warm, {structure:8s} {label:18s} {rate:8.0f} sub-steps/s  ({rate * elements / 1e6:.2f} M element "
                f"solves/s, {iters:.1f} residual evaluations per element; cost {baseline / rate:.2f}x quasi-steady)"
            )
    rate, iters = jumping(deck, args.seconds)
    print(f"jumping inputs (deck, rigid) {rate:8.0f} rotor evaluations/s  ({iters:.1f} residual evaluations each)")
    print(f"peak memory {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB (whole process)")


if __name__ == "__main__":
    main()
