"""The CTMS case study of paper section 4: run the full constant-tension mooring (winch wires, clump
weight) and the simplified one the paper ran in OpenFAST (fixed-length lines, Line 1 with the
triphasic EA of Fig. 14) in the same wind and sea, then write the equivalents of paper Figs. 15-18,
a layout drawing and the statistics table of README.md.

    python examples/ctms/compare.py                  # both runs (1-2 min each on one core), then plots
    python examples/ctms/compare.py --reuse          # plots and table again from the recordings kept
    python examples/ctms/compare.py --tmax 800       # a shorter look (statistics after the first 200 s)

Recordings go to --runs (default: the system's temporary folder); figures and the table to this folder."""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np

import orcawind
from orcawind.coupling import Simulation
from orcawind.io.recording import read_recording
from orcawind.plot import welch

HERE = Path(__file__).resolve().parent
CASES = {"full": "ctms_full.toml", "simplified": "ctms_simplified.toml"}
LABELS = {"full": "full CTMS (winch wires, clump)", "simplified": "simplified (fixed length, triphasic EA)"}
COLOURS = {"full": "tab:blue", "simplified": "tab:orange"}
DOFS = ["PtfmSurge", "PtfmHeave", "PtfmPitch", "PtfmYaw"]
TENSIONS = ["FAIRTEN1", "FAIRTEN2", "FAIRTEN3"]
START = 200.0  # s: the start-up left out of every statistic (the sea starts at full height)
CLUMP_WEIGHT = 300.0e3 * 9.81  # N, submerged (paper Table 3)
HANG = -14.0 - 22.0  # m: the clump hanging on the 22 m auxiliary chain from Fairlead 5, platform at rest
TABLE_BEGIN, TABLE_END = "<!-- compare.py: table begin -->", "<!-- compare.py: table end -->"


def mooring_of(sim: Simulation):
    return next(backend for _, backend in sim.body_backends if hasattr(backend, "free_points"))


def coupled_positions(mooring, states) -> np.ndarray:
    """Where the body points of the mooring are for the bodies' states."""
    rows = []
    for pid in mooring.coupled:
        state = states[mooring.bodies[pid]]
        rows.append(state.position + state.orientation @ mooring.local[pid])
    return np.array(rows)


def run(name: str, runs: Path, tmax: float | None) -> float:
    overrides = [f"simulation.tmax={tmax}"] if tmax else []
    case = orcawind.load_case(HERE / CASES[name], overrides)
    start = time.perf_counter()
    sim = Simulation(case)
    print(f"{name}: {case.tmax:g} s simulated ...", flush=True)
    sim.run(runs / f"ctms_{name}.mcap")
    wall = time.perf_counter() - start
    print(f"{name}: {wall:.0f} s wall time ({case.tmax / wall:.1f} x real time)", flush=True)
    return wall


def window(path: Path) -> dict[str, np.ndarray]:
    rec = read_recording(path)
    keep = rec.channels["Time"] >= START
    return {k: np.asarray(v)[keep] for k, v in rec.channels.items()}


def stats(x: np.ndarray) -> dict[str, float]:
    return {"max": float(x.max()), "min": float(x.min()), "mean": float(x.mean()), "std": float(x.std())}


def plot_series(data, channels, scale, units, out: Path, title: str, weight_line: bool = False) -> None:
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(channels), 1, figsize=(11, 2.2 * len(channels)), sharex=True)
    for ax, channel in zip(axes, channels):
        for name, d in data.items():
            ax.plot(d["Time"], d[channel] * scale, lw=0.5, color=COLOURS[name], label=LABELS[name])
        ax.set_ylabel(f"{channel}\n({units})", fontsize=8)
        ax.grid(alpha=0.3)
    if weight_line:
        axes[0].axhline(CLUMP_WEIGHT * scale, color="k", ls="--", lw=0.8, label="clump's submerged weight")
    axes[0].legend(fontsize=8, loc="upper right", ncol=3)
    axes[0].set_title(title)
    axes[-1].set_xlabel("Time (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_statistics(table, out: Path) -> None:
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(DOFS), figsize=(13, 3.2))
    kinds = ["max", "min", "mean", "std"]
    for ax, dof in zip(axes, DOFS):
        for k, name in enumerate(table):
            values = [table[name][dof][kind] for kind in kinds]
            ax.bar(np.arange(4) + 0.38 * (k - 0.5), values, 0.38, color=COLOURS[name], label=LABELS[name])
        ax.set_xticks(range(4), kinds)
        ax.set_title(f"{dof} ({'m' if dof in ('PtfmSurge', 'PtfmHeave') else 'deg'})", fontsize=9)
        ax.axhline(0, color="k", lw=0.5)
        ax.grid(alpha=0.3, axis="y")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_spectra(data, out: Path) -> None:
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(DOFS), 1, figsize=(8, 9), sharex=True)
    for ax, dof in zip(axes, DOFS):
        for name, d in data.items():
            fs = 1.0 / float(np.median(np.diff(d["Time"])))
            f, p = welch(d[dof], fs)
            keep = (f > 0) & (f <= 0.2)
            ax.semilogy(f[keep], p[keep], lw=0.9, color=COLOURS[name], label=LABELS[name])
        ax.set_ylabel(f"{dof}\n({'m' if dof in ('PtfmSurge', 'PtfmHeave') else 'deg'})²/Hz", fontsize=8)
        ax.grid(alpha=0.3, which="both")
    axes[0].legend(fontsize=8)
    axes[0].set_title("Platform motion spectra (paper Fig. 17)")
    axes[-1].set_xlabel("Frequency (Hz)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_layout(out: Path) -> None:
    """The full CTMS from its case: the lines, wires, pulleys and clump in static equilibrium at rest
    and with the platform pushed 20 m downwind (the clump lifted), in elevation, whole and near the hull."""
    import matplotlib.pyplot as plt

    from orcawind.bodies import BodyState

    case = orcawind.load_case(HERE / CASES["full"], ["simulation.tmax=0.2"])
    sim = Simulation(case)
    mooring = mooring_of(sim)
    ids = mooring.ids
    fig, (whole, near) = plt.subplots(1, 2, figsize=(13, 4.6), gridspec_kw={"width_ratios": [1.6, 1]})
    for offset, style in ((0.0, "-"), (20.0, "--")):
        state = BodyState(position=np.array([offset, 0.0, 0.0]))
        x = coupled_positions(mooring, {"platform": state})
        mooring.system.set_coupled(x, np.zeros_like(x))
        mooring.system.statics(1e-7 * mooring.weight, 1000)  # a drawing: to 1.3 N
        where = {pid: mooring.system.point_state(ids.index(pid))[0] for pid in ids}
        label = "at rest" if offset == 0 else "platform 20 m downwind"
        for ax in (whole, near):
            for i, nodes in enumerate(mooring.line_nodes()):
                ax.plot(nodes[:, 0], nodes[:, 2], style, color="tab:blue", lw=1.2, label=f"chain, {label}" * (i == 0))
            for k, winch in enumerate(case.moorings[0].backend.options["winches"]):
                path = np.array([where[int(p)] for p in winch["path"]])
                kind = "winch wire" if k < 3 else "stroke limiter"
                colour = "tab:red" if k < 3 else "tab:gray"
                ax.plot(path[:, 0], path[:, 2], style, color=colour, lw=0.9, label=f"{kind}, {label}" * (k in (0, 3)))
            clump = where[6]
            ax.plot(clump[0], clump[2], "s", ms=9 if ax is near else 5, color="k", mfc="none" if offset else "k")
    for ax in (whole, near):
        ax.axhline(-45.0, color="saddlebrown", lw=1.5)
        ax.axhline(0.0, color="tab:cyan", lw=0.8)
        ax.set_xlabel("x (m), wind and waves towards +x")
        ax.set_ylabel("z (m)")
        ax.grid(alpha=0.3)
    hull_x, hull_z = [-58, -58, 58, 58], [15, -20, -20, 15]
    near.fill(hull_x, hull_z, color="0.85", zorder=0)
    near.set_xlim(-110, 60)
    near.set_ylim(-47, 5)
    near.set_title("near the platform: fairlead pulleys, centre pulley, clump (square)", fontsize=9)
    whole.set_title("CTMS in elevation: Line 1 (windward, -x) and Lines 2, 3 seen from the side", fontsize=9)
    whole.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    sim.finalize()


def percent(a: float, b: float) -> str:
    return f"{100.0 * (a - b) / abs(b):+.0f} %" if abs(b) > 1e-6 * max(abs(a), 1.0) else "n/a"


def markdown(table, data, walls, tmax: float) -> str:
    full, simple = table["full"], table["simplified"]
    rows = [
        ("PtfmSurge", "max", "m", "-31 %"),
        ("PtfmSurge", "std", "m", "-16 %"),
        ("PtfmSurge", "mean", "m", ""),
        ("PtfmHeave", "std", "m", "close"),
        ("PtfmPitch", "max", "deg", ""),
        ("PtfmPitch", "std", "deg", ""),
        ("PtfmYaw", "std", "deg", ""),
        ("FAIRTEN1", "max", "kN", "simplified: about the clump's weight"),
        ("FAIRTEN1", "min", "kN", "simplified: zero troughs"),
        ("FAIRTEN1", "mean", "kN", ""),
        ("FAIRTEN2", "mean", "kN", "+5 to +7 %"),
        ("FAIRTEN3", "mean", "kN", "+5 to +7 %"),
        ("FAIRTEN2", "std", "kN", ""),
    ]
    lines = [
        f"Statistics over {START:g}-{tmax:g} s ({tmax - START:g} s), same wind and sea; the last column is the paper's"
        " OpenFAST (simplified) against OrcaWind (full).",
        "",
        "| channel | statistic | full CTMS | simplified | simplified vs full | paper |",
        "|---|---|---:|---:|---:|---|",
    ]
    for channel, kind, unit, paper in rows:
        scale = 1e-3 if unit == "kN" else 1.0
        a, b = full[channel][kind], simple[channel][kind]
        versus = "n/a" if kind == "min" else percent(b, a)  # a trough near zero: no ratio means anything
        lines.append(f"| {channel} ({unit}) | {kind} | {a * scale:.2f} | {b * scale:.2f} | {versus} | {paper} |")
    d = data["full"]
    rise = d["POINT6PZ"] - (d["PtfmHeave"] + HANG)  # above where the auxiliary chain holds it
    limiter = max(full[f"WINCHTEN{k}"]["max"] for k in (4, 5, 6))
    slack = {name: int(np.sum(data[name]["FAIRTEN1"] < 0.05 * CLUMP_WEIGHT)) for name in data}
    lines += [
        "",
        f"Full CTMS: the clump rose up to {rise.max():.1f} m above its hanging position (lifted "
        f"{100.0 * np.mean(rise > 0.5):.0f} % of the time); Line 1's tension peaked at "
        f"{100.0 * full['FAIRTEN1']['max'] / CLUMP_WEIGHT:.0f} % of the clump's submerged weight (2943 kN); the "
        f"stroke limiters (WINCHTEN4-6) took at most {limiter * 1e-3:.0f} kN. Samples with Line 1 below 5 % of W: "
        f"full {slack['full']}, simplified {slack['simplified']} (of {len(d['Time'])}).",
        "",
        "| run | wall time | real-time factor |",
        "|---|---:|---:|",
    ]
    for name, wall in walls.items():
        lines.append(f"| {name} ({tmax:g} s, one core) | {wall:.0f} s | {tmax / wall:.1f} x |")
    return "\n".join(lines)


def write_table(text: str) -> None:
    readme = HERE / "README.md"
    body = readme.read_text()
    head, rest = body.split(TABLE_BEGIN, 1)
    _, tail = rest.split(TABLE_END, 1)
    readme.write_text(f"{head}{TABLE_BEGIN}\n{text}\n{TABLE_END}{tail}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tmax", type=float, help="simulated time of both runs (default: the cases', 3800 s)")
    parser.add_argument("--runs", type=Path, default=Path(tempfile.gettempdir()) / "orcawind-ctms")
    parser.add_argument("--reuse", action="store_true", help="plot the recordings in --runs without running")
    parser.add_argument("--no-readme", action="store_true", help="print the table instead of writing README.md")
    args = parser.parse_args()
    args.runs.mkdir(parents=True, exist_ok=True)
    walls_file = args.runs / "wall_times.json"
    if args.reuse:
        walls = json.loads(walls_file.read_text())
    else:
        walls = {name: run(name, args.runs, args.tmax) for name in CASES}
        walls_file.write_text(json.dumps(walls))
    data = {name: window(args.runs / f"ctms_{name}.mcap") for name in CASES}
    tmax = float(data["full"]["Time"][-1])
    table = {name: {c: stats(d[c]) for c in d if c != "Time"} for name, d in data.items()}
    plot_series(data, DOFS, 1.0, "m, deg", HERE / "fig15_motions.png", "Platform motions (paper Fig. 15)")
    plot_statistics(table, HERE / "fig16_statistics.png")
    plot_spectra(data, HERE / "fig17_psd.png")
    plot_series(data, TENSIONS, 1e-3, "kN", HERE / "fig18_tensions.png", "Fairlead tensions (paper Fig. 18)", True)
    plot_layout(HERE / "layout.png")
    text = markdown(table, data, walls, tmax)
    if args.no_readme:
        print(text)
    else:
        write_table(text)
        print(text)
        print(f"wrote the figures and the table of {HERE / 'README.md'}")


if __name__ == "__main__":
    main()
