"""Analytic solutions, each written once and imported wherever it is needed."""

from __future__ import annotations

import math

import numpy as np


def hydrostatic_pressure(y, rho0: float, g: float, height: float):
    """p = rho0 g (H - y), gauge pressure in still water of depth H under gravity g."""
    return rho0 * g * (height - np.asarray(y))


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


def drop_frequency_2d(sigma: float, radius: float, rho_in: float, rho_out: float = 0.0,
                      mode: int = 2) -> float:
    """Rayleigh/Lamb frequency of mode n of a 2D (cylindrical) drop:
    omega^2 = n (n^2 - 1) sigma / ((rho_in + rho_out) R^3)."""
    return math.sqrt(mode * (mode**2 - 1) * sigma / ((rho_in + rho_out) * radius**3))


def drop_decay_rate_2d(nu: float, radius: float, mode: int = 2) -> float:
    """Viscous decay rate of mode n of a 2D drop, 2 n (n - 1) nu / R^2 (Lamb 1932, art. 355,
    in two dimensions)."""
    return 2 * mode * (mode - 1) * nu / radius**2


def drop_period_2d(sigma, radius, rho_in, nu, rho_out=0.0, mode=2) -> float:
    """Period of the damped oscillation, 2 pi / sqrt(omega^2 - gamma^2)."""
    w = drop_frequency_2d(sigma, radius, rho_in, rho_out, mode)
    g = drop_decay_rate_2d(nu, radius, mode)
    return 2 * math.pi / math.sqrt(max(w * w - g * g, 1e-300))
