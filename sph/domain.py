"""The simulation box: bounds, periodic axes and the cell grid laid over it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Domain:
    """An axis-aligned box ``[lo, hi]`` in 2D or 3D.

    ``periodic[d]`` makes axis d periodic with period ``hi[d] - lo[d]``. On the other
    axes ``lo``/``hi`` are the faces of the container the fluid lives in: reflecting walls
    (Müller) sit on these faces, dummy wall particles (WCSPH) lie just outside them.
    """

    lo: tuple
    hi: tuple
    periodic: tuple = ()

    def __post_init__(self):
        lo, hi = tuple(map(float, self.lo)), tuple(map(float, self.hi))
        if len(lo) not in (2, 3) or len(hi) != len(lo):
            raise ValueError(f"domain: lo and hi must both have 2 or 3 entries, got {lo}, {hi}")
        if any(b <= a for a, b in zip(lo, hi, strict=True)):
            raise ValueError(f"domain: every hi must exceed lo, got lo={lo}, hi={hi}")
        per = tuple(bool(p) for p in self.periodic) or (False,) * len(lo)
        if len(per) != len(lo):
            raise ValueError(f"domain: periodic needs {len(lo)} entries, got {len(per)}")
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)
        object.__setattr__(self, "periodic", per)

    @property
    def dim(self) -> int:
        return len(self.lo)

    @property
    def length(self) -> np.ndarray:
        return np.array(self.hi) - np.array(self.lo)

    def contains(self, x: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """Mask of points inside the box widened by ``margin`` on non-periodic axes."""
        inside = np.ones(len(x), dtype=bool)
        for d in range(self.dim):
            if not self.periodic[d]:
                inside &= (x[:, d] >= self.lo[d] - margin) & (x[:, d] <= self.hi[d] + margin)
        return inside
