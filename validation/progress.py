"""A one-line progress bar on stderr: simulated time, steps and the step rate."""

from __future__ import annotations

import sys
import time


class Progress:
    def __init__(self, t_end: float, label: str, stream=None, every_s: float = 0.5):
        self.t_end, self.label = t_end, label
        self.stream = stream or sys.stderr
        self.every_s = every_s
        self.start = self.last = time.perf_counter()
        self.enabled = self.stream.isatty()

    def __call__(self, sim):
        now = time.perf_counter()
        if not self.enabled or now - self.last < self.every_s:
            return
        self.last = now
        frac = min(sim.t / self.t_end, 1.0)
        bar = "#" * int(30 * frac) + "-" * (30 - int(30 * frac))
        rate = sim.step_count / max(now - self.start, 1e-9)
        self.stream.write(f"\r{self.label} [{bar}] t={sim.t:.4g}/{self.t_end:.4g} "
                          f"steps={sim.step_count} {rate:.0f} steps/s")
        self.stream.flush()

    def close(self):
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()
