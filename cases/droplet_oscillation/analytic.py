"""The 2D drop's linear theory (Rayleigh 1879, Lamb 1932), written once for every
solver's set-up, the case page and the tests."""

from __future__ import annotations

import math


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
