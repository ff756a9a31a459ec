"""Channel statistics, as OpenFAST post-processing tools report them."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np


def statistics(channels: Mapping[str, np.ndarray]) -> dict[str, dict[str, float]]:
    """min, max, mean and population std of every channel."""
    out = {}
    for name, v in channels.items():
        v = np.asarray(v, dtype=float)
        if v.size == 0:
            continue
        out[name] = {"min": float(v.min()), "max": float(v.max()), "mean": float(v.mean()), "std": float(v.std())}
    return out


def format_table(stats: Mapping[str, Mapping[str, float]], units: Mapping[str, str]) -> str:
    width = max([len(n) for n in stats] + [7])
    head = f"{'channel':<{width}}  {'unit':<6} {'min':>13} {'max':>13} {'mean':>13} {'std':>13}"
    lines = [head, "-" * len(head)]
    for name, s in stats.items():
        numbers = " ".join(f"{s[k]:>13.6g}" for k in ("min", "max", "mean", "std"))
        lines.append(f"{name:<{width}}  {units.get(name, ''):<6} {numbers}")
    return "\n".join(lines)
