"""The still water column's analytic solution, written once for every solver's set-up."""

from __future__ import annotations

import numpy as np


def hydrostatic_pressure(y, rho0: float, g: float, height: float):
    """p = rho0 g (H - y), gauge pressure in still water of depth H under gravity g."""
    return rho0 * g * (height - np.asarray(y))
