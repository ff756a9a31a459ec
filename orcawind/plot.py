"""Time-series plots of a recording's channels, one panel per channel, to a PNG."""

from __future__ import annotations

from pathlib import Path

from .errors import OrcawindError
from .io.recording import Recording


def plot_channels(rec: Recording, channels: list[str], out: Path, title: str = "") -> Path:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise OrcawindError('plotting needs matplotlib: pip install "orcawind[plot]"') from None
    missing = [c for c in channels if c not in rec.channels]
    if missing:
        raise OrcawindError(f"no channel(s) {missing} in the recording; recorded: {', '.join(rec.names)}")
    time = rec.channels["Time"]
    fig, axes = plt.subplots(len(channels), 1, sharex=True, figsize=(9, 1.9 * len(channels) + 0.6), squeeze=False)
    for ax, name in zip(axes[:, 0], channels):
        ax.plot(time, rec.channels[name], lw=0.9)
        ax.set_ylabel(f"{name}\n({rec.units.get(name, '')})", fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("Time (s)")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    try:
        fig.savefig(out, dpi=110)
    except OSError as exc:
        raise OrcawindError(f"{out}: cannot write the plot: {exc.strerror}") from None
    finally:
        plt.close(fig)
    return out
