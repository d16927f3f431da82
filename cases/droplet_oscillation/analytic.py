"""The 2D drop's linear theory (Rayleigh 1879, Lamb 1932), written once for every
solver's set-up, the case page and the tests."""

from __future__ import annotations

import cmath
import math

import numpy as np


def drop_frequency_2d(sigma: float, radius: float, rho_in: float, rho_out: float = 0.0,
                      mode: int = 2) -> float:
    """Rayleigh/Lamb frequency of mode n of a 2D (cylindrical) drop:
    omega^2 = n (n^2 - 1) sigma / ((rho_in + rho_out) R^3)."""
    return math.sqrt(mode * (mode**2 - 1) * sigma / ((rho_in + rho_out) * radius**3))


def drop_decay_rate_2d(nu: float, radius: float, mode: int = 2) -> float:
    """Lamb's irrotational decay rate of mode n of a 2D drop, 2 n (n - 1) nu / R^2 (Lamb
    1932, art. 355, in two dimensions): the dissipation of the inviscid mode's potential
    flow, the limit nu / (omega R^2) -> 0 of :func:`drop_normal_mode_2d`."""
    return 2 * mode * (mode - 1) * nu / radius**2


def drop_period_2d(sigma, radius, rho_in, nu, rho_out=0.0, mode=2) -> float:
    """Period of the damped oscillation, 2 pi / sqrt(omega^2 - gamma^2)."""
    w = drop_frequency_2d(sigma, radius, rho_in, rho_out, mode)
    g = drop_decay_rate_2d(nu, radius, mode)
    return 2 * math.pi / math.sqrt(max(w * w - g * g, 1e-300))


def _mode_matrix(s: complex, sigma, radius, rho, nu, n) -> np.ndarray:
    """The linear conditions on (A, B, H) at r = R for phi = A r^n cos n theta, psi =
    B I_n(k r) sin n theta (k^2 = s / nu) and the surface r = R + H cos n theta, all
    times e^(s t): kinematic, zero shear stress, normal stress against the capillary
    pressure sigma (n^2 - 1) H / R^2. The column of B holds I_n and I_n' scaled by
    exp(-Re kR), which scales the determinant alike and keeps it finite for small nu."""
    from scipy.special import ive

    mu, k = rho * nu, cmath.sqrt(s / nu)
    x = k * radius
    big, slope = ive(n, x), 0.5 * (ive(n - 1, x) + ive(n + 1, x))
    shear = k * k * big + 2 * n * n * big / radius**2 - 2 * k * slope / radius
    return np.array([
        [n * radius ** (n - 1), n * big / radius, -s],
        [-2 * n * (n - 1) * radius ** (n - 2), -shear, 0.0],
        [rho * s * radius**n + 2 * mu * n * (n - 1) * radius ** (n - 2),
         2 * mu * n * (k * slope / radius - big / radius**2), sigma * (n * n - 1) / radius**2],
    ], dtype=complex)


def drop_normal_mode_2d(sigma: float, radius: float, rho: float, nu: float,
                        mode: int = 2) -> complex:
    """The growth rate s = -gamma + i omega of mode n of a viscous 2D drop in vacuum, the
    normal-mode problem of Lamb (1932, art. 355) solved without the irrotational
    approximation (as Chandrasekhar 1959 and Prosperetti 1980 do for the sphere): the
    root of det M(s) = 0 (:func:`_mode_matrix`) next to the inviscid s = i omega_0 -
    2 n (n - 1) nu / R^2. At nu / (omega R^2) = 0.004 the rate is 4.6% below Lamb's, a
    boundary-layer correction of order (nu / (omega R^2))^(1/2)."""
    from scipy.optimize import fsolve
    from scipy.special import ive

    def residual(v):
        s = complex(*v)
        d = np.linalg.det(_mode_matrix(s, sigma, radius, rho, nu, mode))
        d /= ive(mode, cmath.sqrt(s / nu) * radius)  # the B column's scale out
        return [d.real, d.imag]

    start = [-drop_decay_rate_2d(nu, radius, mode), drop_frequency_2d(sigma, radius, rho,
                                                                       mode=mode)]
    root, _, found, why = fsolve(residual, start, full_output=True, xtol=1e-12)
    if found != 1:
        raise ArithmeticError(f"the 2D drop's normal mode was not found: {why}")
    return complex(*root)
