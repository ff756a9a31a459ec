"""A progress line on stderr for long runs: simulated time, speed and time left."""

from __future__ import annotations

import sys
import time


class Progress:
    def __init__(self, total: float, label: str = "", stream=None):
        self.total, self.label = total, label
        self.stream = stream or sys.stderr
        self.tty = self.stream.isatty()
        self.start = time.perf_counter()
        self._last = -1.0

    def update(self, t: float) -> None:
        now = time.perf_counter()
        if now - self._last < (0.2 if self.tty else 10.0) and t < self.total:
            return
        self._last = now
        elapsed = now - self.start
        frac = min(t / self.total, 1.0) if self.total > 0 else 1.0
        speed = t / elapsed if elapsed > 0 else 0.0
        left = (self.total - t) / speed if speed > 0 else 0.0
        bar = "#" * int(30 * frac)
        text = f"{self.label} [{bar:<30}] {t:8.1f}/{self.total:.1f} s  {speed:6.1f} sim-s/s  ETA {left:5.0f} s"
        print(("\r" + text) if self.tty else text, end="" if self.tty else "\n", file=self.stream, flush=True)

    def close(self) -> None:
        if self.tty:
            print(file=self.stream)
