"""Per-particle compiled updates (no neighbours): EOS, body force, kicks, drifts, walls,
reductions. Each loops over the fluid particles ``0 <= i < nf`` in parallel.
"""

import numpy as np
from numba import njit, prange


@njit(cache=True, inline="always")
def power(x, gamma):
    """x^gamma, by repeated squaring where gamma is a whole number from 1 to 16 (Tait's 7
    takes four multiplications instead of a call to pow), by pow otherwise."""
    n = int(gamma)
    if n != gamma or n < 1 or n > 16:
        return x**gamma
    out = 1.0
    base = x
    while n > 0:
        if n & 1:
            out *= base
        base *= base
        n >>= 1
    return out


@njit(cache=True, parallel=True)
def tait_pressure(rho, p, nf, rho0, b, gamma):
    """Tait EOS p = B ((rho / rho0)^gamma - 1) (Monaghan 1994; Batchelor 1967).

    gamma = 1 with B = k rho0 is the linear law p = k (rho - rho0) of Müller et al. (2003).
    """
    for i in prange(nf):
        if gamma == 1.0:
            p[i] = b * (rho[i] / rho0 - 1.0)
        else:
            p[i] = b * (power(rho[i] / rho0, gamma) - 1.0)


@njit(cache=True, parallel=True)
def add_body_force(acc, nf, g):
    for i in prange(nf):
        for d in range(acc.shape[1]):
            acc[i, d] += g[d]


@njit(cache=True, parallel=True)
def colour_tension(acc, nrm, lapc, rho, nf, sigma, threshold):
    """Müller et al. (2003), eq. (19): f = -sigma lap(c) n / |n| where |n| > threshold;
    a = f / rho."""
    dim = acc.shape[1]
    for i in prange(nf):
        n2 = 0.0
        for d in range(dim):
            n2 += nrm[i, d] * nrm[i, d]
        norm = np.sqrt(n2)
        if norm > threshold:
            c = -sigma * lapc[i] / (norm * rho[i])
            for d in range(dim):
                acc[i, d] += c * nrm[i, d]


@njit(cache=True, parallel=True)
def kick(v, acc, nf, dt):
    for i in prange(nf):
        for d in range(v.shape[1]):
            v[i, d] += dt * acc[i, d]


@njit(cache=True, parallel=True)
def drift(x, v, nf, dt, lo, box, periodic):
    """x += dt v, then wrap periodic axes into [lo, lo + box)."""
    for i in prange(nf):
        for d in range(x.shape[1]):
            x[i, d] += dt * v[i, d]
            if periodic[d]:
                if x[i, d] < lo[d]:
                    x[i, d] += box[d]
                elif x[i, d] >= lo[d] + box[d]:
                    x[i, d] -= box[d]


@njit(cache=True, parallel=True)
def integrate_density(rho, drho, nf, dt):
    for i in prange(nf):
        rho[i] += dt * drho[i]


@njit(cache=True, parallel=True)
def predict_density(rho, drho, drho_prev, nf, dt):
    """rho += dt drho (the last rate), which is kept in drho_prev."""
    for i in prange(nf):
        rho[i] += dt * drho[i]
        drho_prev[i] = drho[i]


@njit(cache=True, parallel=True)
def correct_density(rho, drho, drho_prev, nf, dt):
    """rho += dt (drho - drho_prev): the predicted density becomes rho^n + dt drho."""
    for i in prange(nf):
        rho[i] += dt * (drho[i] - drho_prev[i])


@njit(cache=True, parallel=True)
def reflect(x, v, nf, lo, hi, periodic, restitution, offset):
    """Reflecting walls on the box faces (the seed's solid objects): a particle closer to a
    face than ``offset`` is put back at that distance and the normal component of its
    velocity, if it points into the wall, is reversed and scaled by ``restitution``."""
    for i in prange(nf):
        for d in range(x.shape[1]):
            if periodic[d]:
                continue
            if x[i, d] < lo[d] + offset:
                x[i, d] = lo[d] + offset
                if v[i, d] < 0.0:
                    v[i, d] = -restitution * v[i, d]
            elif x[i, d] > hi[d] - offset:
                x[i, d] = hi[d] - offset
                if v[i, d] > 0.0:
                    v[i, d] = -restitution * v[i, d]


@njit(cache=True, parallel=True)
def fluid_stats(v, acc, m, rho, nf, rho0):
    """(max |v|, max |a|, kinetic energy, max |rho - rho0| / rho0, max (rho - rho0) / rho0,
    all finite?) of the fluid."""
    vmax2 = 0.0
    amax2 = 0.0
    ke = 0.0
    drho = 0.0
    comp = 0.0
    bad = 0
    for i in prange(nf):
        v2 = 0.0
        a2 = 0.0
        for d in range(v.shape[1]):
            v2 += v[i, d] * v[i, d]
            a2 += acc[i, d] * acc[i, d]
        vmax2 = max(vmax2, v2)
        amax2 = max(amax2, a2)
        ke += 0.5 * m[i] * v2
        drho = max(drho, abs(rho[i] - rho0) / rho0)
        comp = max(comp, (rho[i] - rho0) / rho0)
        if not (np.isfinite(v2) and np.isfinite(a2) and np.isfinite(rho[i])):
            bad += 1
    return np.sqrt(vmax2), np.sqrt(amax2), ke, drho, comp, bad == 0
