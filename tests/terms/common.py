"""Shared pieces of the term tests: dense NumPy kernels and pair geometry, written from the
papers' formulas independently of the Numba code, a random particle set, and
:func:`check_term`, which runs one registered term's compiled pass and compares it with
the NumPy reference of its own test file."""

from __future__ import annotations

import math

import numpy as np

from sph.domain import Domain
from sph.loops import CompiledPass, Pass
from sph.neighbours import CellList
from sph.particles import Particles
from sph.schemes import make_scheme
from sph.state import OPTIONAL, make_state
from sph.terms import TERMS


def wendland_c2(r, h, dim):
    s = 7 / (4 * math.pi * h**2) if dim == 2 else 21 / (16 * math.pi * h**3)
    q = r / h
    u = np.clip(1 - q / 2, 0, None)
    return s * u**4 * (2 * q + 1), -5 * s * u**3 / h**2


def cubic_spline(r, h, dim):
    """Monaghan & Lattanzio (1985): W and F = (dW/dr) / r, support 2h."""
    s = 10 / (7 * math.pi * h**2) if dim == 2 else 1 / (math.pi * h**3)
    q = r / h
    inner, outer = q < 1, (q >= 1) & (q < 2)
    w = np.where(inner, s * (1 - 1.5 * q**2 + 0.75 * q**3),
                 np.where(outer, s * 0.25 * np.clip(2 - q, 0, None) ** 3, 0.0))
    dw = np.where(inner, s / h * (-3 * q + 2.25 * q**2),
                  np.where(outer, -0.75 * s / h * np.clip(2 - q, 0, None) ** 2, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.where(r > 0, dw / r, -3 * s / h**2)
    return w, f


def poly6(r, h, dim):
    c = 4 / (math.pi * h**8) if dim == 2 else 315 / (64 * math.pi * h**9)
    d = np.clip(h * h - r * r, 0, None)
    return c * d**3, -6 * c * d**2, c * d * ((24 + 6 * dim) * r * r - 6 * dim * h * h)


def spiky_f(r, h, dim):
    c = 10 / (math.pi * h**5) if dim == 2 else 15 / (math.pi * h**6)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where((r < h) & (r > 0), -3 * c * np.clip(h - r, 0, None) ** 2 / r, 0.0)


def viscosity_lap(r, h, dim):
    lap = 40 / (math.pi * h**5) * (h - r) if dim == 2 else 45 / (math.pi * h**6) * (h - r)
    return np.where(r < h, lap, 0.0)


def pairs(x, cutoff, include_self=False):
    """Dense pair geometry: xij (n, n, dim), r (n, n) and the mask of pairs in range."""
    xij = x[:, None, :] - x[None, :, :]
    r = np.sqrt((xij**2).sum(-1))
    mask = r < cutoff
    if not include_self:
        np.fill_diagonal(mask, False)
    return xij, r, mask


def surface_weight(nrm, thr):
    """0 below 2/3 of the threshold, 1 above 4/3 of it, smoothstep 3u^2 - 2u^3 between."""
    u = np.clip((np.linalg.norm(nrm, axis=1) - 2 * thr / 3) / (2 * thr / 3), 0, 1)
    return u * u * (3 - 2 * u)


def wall_velocity(st, nf):
    """v_i - vt_j for every pair: vt_j = v_j for fluid j, the wall's extrapolated one else."""
    vt_all = np.where((np.arange(len(st.x)) < nf)[:, None], st.v, st.vt)
    return st.v[:, None, :] - vt_all[None, :, :]


def random_state(rng, dim, n_fluid=150, n_wall=60, dx=0.05):
    """Fluid and wall particles at random in a box, with random velocities, masses,
    densities, pressures and every optional field filled."""
    lo, hi = np.zeros(dim), np.ones(dim) * 0.6
    x = np.vstack([lo + rng.random((n_fluid, dim)) * (hi - lo),
                   lo + rng.random((n_wall, dim)) * (hi - lo) - 0.1])
    kind = np.r_[np.zeros(n_fluid, int), np.ones(n_wall, int)]
    n = len(x)
    parts = Particles(x=x, v=rng.standard_normal((n, dim)),
                      mass=1000 * dx**dim * (1 + 0.1 * rng.random(n)),
                      rho=1000 * (1 + 0.02 * rng.standard_normal(n)),
                      p=1e3 * rng.standard_normal(n), kind=kind)
    state = make_state(parts, set(OPTIONAL))
    state.vt[:] = rng.standard_normal(state.vt.shape)
    for name in OPTIONAL:
        arr = getattr(state, name)
        arr[:] = rng.standard_normal(arr.shape) * (rng.random(n) < 0.6).reshape(
            (n,) + (1,) * (arr.ndim - 1))
    return parts, state, Domain(lo=tuple(lo), hi=tuple(hi))


# the loop form every check runs in: Pass flags ("symmetric", "relative"); the default
# is the one-sided loop over float64 positions (tests/terms/test_loop_forms.py sets others)
LOOP: dict = {}
# and the tolerance it allows, relative to the largest value: float32 offsets within a
# cell of edge e are rounded to 2^-24 e ~ 6e-8 e, and the sums lose a few more digits
# where neighbours' contributions cancel
LOOP_RTOL = 0.0


def run_pass(term, state, domain, consts, nf, dim, include_self=False, finisher=None,
             targets="fluid", sources="all"):
    p = Pass(name=f"test_{term.name}", terms=(term,), include_self=include_self,
             finisher=finisher, targets=targets, sources=sources, **LOOP)
    cells = CellList.for_domain(domain, consts["cutoff"], pad=0.3, skin=p.skin,
                                relative=p.relative)
    cells.build(state.x)
    compiled = CompiledPass(p, dim, consts)
    for _ in range(2 if p.skin else 1):  # with a skin: the record, then a read of it
        compiled(state, cells, nf)


def close(got, want, rtol=1e-12):
    scale = np.abs(want).max()
    np.testing.assert_allclose(got, want, rtol=rtol, atol=rtol * scale)


def term_consts(term, scheme, rng) -> dict:
    """The scheme's constants, and a random value in [0.5, 2) for every parameter of the
    term's pair function that this scheme configuration does not set."""
    consts = dict(scheme.consts)
    for name in term.params:
        consts.setdefault(name, float(rng.uniform(0.5, 2.0)))
    return consts


def check_term(name, reference, rng, dim, scheme="wcsph", include_self=False,
               finisher=None, prepare=None, rtol=1e-12, **options):
    """Run term ``name`` of ``scheme`` (built with ``options``) on a random particle set
    and compare every field its NumPy ``reference(state, consts, nf, dim)`` returns."""
    parts, state, domain = random_state(rng, dim)
    if prepare is not None:
        prepare(state, rng)
    built = make_scheme(scheme, dim=dim, dx=0.05, **options)
    term = TERMS.get(name)(built.cfg)
    consts = term_consts(term, built, rng)
    nf = parts.n_fluid
    want = reference(state, consts, nf, dim)
    fin = finisher(built.cfg) if finisher else None
    run_pass(term, state, domain, consts, nf, dim, include_self=include_self, finisher=fin)
    for field, value in want.items():
        close(getattr(state, field)[:nf], value, max(rtol, LOOP_RTOL))
    return want


def wendland_pairs(st, c, nf, dim, include_self=False):
    """The pair quantities of the wcsph references for fluid targets i < nf: the mask of
    pairs in range M, x_ij X, the kernel value w and gradient factor F, m_j, rho_i, rho_j."""
    xij, r, mask = pairs(st.x, c["cutoff"], include_self)
    w, f = wendland_c2(r, c["h"], dim)
    return (mask[:nf], xij[:nf], w[:nf], f[:nf], st.m[None, :], st.rho[:nf, None],
            st.rho[None, :])
