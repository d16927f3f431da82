"""Plane Poiseuille flow's analytic solution (its start-up and its steady state), written
once for every solver's set-up and the case page."""

from __future__ import annotations

import math

import numpy as np


def poiseuille_velocity(y, t: float, force: float, nu: float, width: float, terms: int = 200):
    """Start-up of body-force-driven flow between plates at y = 0 and y = L
    (Morris, Fox & Zhu 1997, eq. 21):

    u(y,t) = F/(2 nu) y (L - y)
             - sum_n 4 F L^2 / (nu pi^3 (2n+1)^3) sin((2n+1) pi y / L)
               exp(-(2n+1)^2 pi^2 nu t / L^2)
    """
    y = np.asarray(y, dtype=float)
    u = force / (2 * nu) * y * (width - y)
    if math.isinf(t):
        return u
    for n in range(terms):
        k = 2 * n + 1
        u = u - 4 * force * width**2 / (nu * math.pi**3 * k**3) * np.sin(
            k * math.pi * y / width
        ) * math.exp(-(k**2) * math.pi**2 * nu * t / width**2)
    return u


def poiseuille_umax(force: float, nu: float, width: float) -> float:
    """Steady centreline speed F L^2 / (8 nu)."""
    return force * width**2 / (8 * nu)
