"""The decaying Taylor-Green vortex of a periodic square of side L (Taylor & Green 1937),
an exact solution of the incompressible Navier-Stokes equations:

u = -U e^(b t) cos(k x) sin(k y),  v = U e^(b t) sin(k x) cos(k y),
p = -rho U^2 e^(2 b t) (cos(2 k x) + cos(2 k y)) / 4,

with k = 2 pi / L and b = -2 nu k^2 = -8 pi^2 / Re for L = 1, Re = U L / nu. The speed
decays at the rate b, the kinetic energy at 2 b."""

from __future__ import annotations

import math

import numpy as np


def decay_rate(nu: float, length: float) -> float:
    """b = -2 nu k^2, k = 2 pi / L: the rate of e^(b t) of every velocity."""
    return -2.0 * nu * (2.0 * math.pi / length) ** 2


def velocity(x, y, t: float, speed: float, nu: float, length: float) -> np.ndarray:
    """(u, v) at the points (x, y) and time t, stacked as an (n, 2) array."""
    k, a = 2.0 * math.pi / length, speed * math.exp(decay_rate(nu, length) * t)
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    return np.stack([-a * np.cos(k * x) * np.sin(k * y), a * np.sin(k * x) * np.cos(k * y)],
                    axis=-1)


def pressure(x, y, t: float, speed: float, nu: float, length: float, rho: float):
    """p = -rho U^2 e^(2 b t) (cos(2 k x) + cos(2 k y)) / 4 (zero mean)."""
    k = 2.0 * math.pi / length
    a2 = (speed * math.exp(decay_rate(nu, length) * t)) ** 2
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    return -0.25 * rho * a2 * (np.cos(2 * k * x) + np.cos(2 * k * y))


def max_speed(t, speed: float, nu: float, length: float):
    """The largest speed over the square, U e^(b t)."""
    return speed * np.exp(decay_rate(nu, length) * np.asarray(t, dtype=float))


def kinetic_energy(t, speed: float, nu: float, length: float, rho: float):
    """The kinetic energy per unit depth, rho U^2 L^2 e^(2 b t) / 4 (the mean of
    |v|^2 / 2 over the square is U^2 e^(2 b t) / 4)."""
    return 0.25 * rho * length**2 * max_speed(t, speed, nu, length) ** 2
