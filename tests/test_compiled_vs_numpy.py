"""The parts that are not a single pair term, against slow dense NumPy versions: the Adami
wall extrapolation, and a pass on a periodic box against explicit images."""

import numpy as np
import pytest
from terms.common import close as _close
from terms.common import pairs, wendland_c2
from terms.common import random_state as _random_state
from terms.common import run_pass as _run

from sph.domain import Domain
from sph.particles import Particles
from sph.schemes import make_scheme
from sph.state import make_state
from sph.terms import TERMS

pytestmark = pytest.mark.unit


def reference_adami(st, c, nf, dim, free_slip=False, suction=True):
    """Wall pressure, density and velocity of Adami et al. (2012), eqs. (22)-(23); the
    free-slip velocity keeps the fluid's tangential and the wall's normal component;
    without suction the fluid's pressures and the wall's are clamped at zero."""
    x, v, rho, p = st.x, st.v, st.rho, st.p
    xij, r, mask = pairs(x, c["cutoff"])
    w, _ = wendland_c2(r, c["h"], dim)
    W = np.where(mask[nf:, :nf], w[nf:, :nf], 0.0)
    g = np.array([c["gx"], c["gy"], c["gz"]][:dim])
    sumw = W.sum(1)
    pf = p[:nf] if suction else np.maximum(p[:nf], 0.0)
    sump = (W * pf[None, :]).sum(1)
    sumrx = ((W * rho[None, :nf])[..., None] * xij[nf:, :nf]).sum(1)
    pw = np.where(sumw > 0, (sump + sumrx @ g) / np.where(sumw > 0, sumw, 1), 0.0)
    pw = pw if suction else np.maximum(pw, 0.0)
    vf = (W[..., None] * v[None, :nf]).sum(1) / np.where(sumw > 0, sumw, 1)[:, None]
    if free_slip:
        n = -sumrx / np.linalg.norm(sumrx, axis=1)[:, None]
        vt = vf - ((vf - v[nf:]) * n).sum(1)[:, None] * n
    else:
        vt = 2 * v[nf:] - vf
    vt = np.where((sumw > 0)[:, None], vt, v[nf:])
    rhow = c["rho0"] * (1 + pw / c["b_tait"]) ** c["inv_gamma"]
    return {"p": pw, "rho": rhow, "vt": vt}


@pytest.mark.parametrize("dim", (2, 3))
@pytest.mark.parametrize("wall_velocity", ("no_slip", "free_slip"))
@pytest.mark.parametrize("suction", (True, False))
def test_adami_wall_extrapolation(dim, wall_velocity, suction, rng):
    from sph.builder import SchemeBuilder
    from sph.walls.dummy_adami import contribute

    parts, state, domain = _random_state(rng, dim)
    scheme = make_scheme("wcsph", dim=dim, dx=0.05, gravity=(0, -9.81, 0)[:dim], U=2.0,
                         wall_velocity=wall_velocity, wall_suction=suction)
    b = SchemeBuilder(scheme.cfg)
    contribute(b)
    nf = parts.n_fluid
    want = reference_adami(state, scheme.consts, nf, dim, wall_velocity == "free_slip",
                           suction)
    raw = reference_adami(state, scheme.consts, nf, dim)["p"]
    assert (raw < 0).any() and (raw > 0).any()  # the clamp has work to do
    _run(b.terms["walls"][0], state, domain, scheme.consts, nf, dim,
         finisher=b.finishers["walls"], targets="wall", sources="fluid")
    for field, value in want.items():
        _close(getattr(state, field)[nf:], value)


@pytest.mark.parametrize("dim", (2, 3))
@pytest.mark.parametrize("name", ("continuity", "pressure_gradient", "artificial_viscosity"))
def test_periodic_pass_equals_explicit_images(name, dim, rng):
    """A pass on a fully periodic box equals the same pass over the particles plus their
    3^dim - 1 shifted images placed explicitly (no periodic axis): this checks the wrap of
    the cell stencil, including the contiguous-row path at the ends of axis 0."""
    L, n, dx = 0.5, 120, 0.05
    x = rng.random((n, dim)) * L
    v = rng.standard_normal((n, dim))
    rho = 1000 * (1 + 0.02 * rng.standard_normal(n))
    p = 1e3 * rng.standard_normal(n)
    m = 1000 * dx**dim * (1 + 0.1 * rng.random(n))
    scheme = make_scheme("wcsph", dim=dim, dx=dx, U=2.0, viscosity="artificial", alpha=0.1)
    consts = {**scheme.consts, "alpha": 0.1, "c0": scheme.cfg.c0}
    term = TERMS.get(name)(scheme.cfg)
    periodic = Domain(lo=(0.0,) * dim, hi=(L,) * dim, periodic=(True,) * dim)
    state = make_state(Particles(x=x, v=v, mass=m, rho=rho, p=p), {"drho"})
    _run(term, state, periodic, consts, n, dim)
    shifts = np.array(np.meshgrid(*[(-L, 0.0, L)] * dim, indexing="ij")).reshape(dim, -1).T
    shifts = shifts[np.any(shifts != 0, axis=1)]
    k = len(shifts)
    images = Particles(x=np.vstack([x] + [x + s for s in shifts]), v=np.tile(v, (k + 1, 1)),
                       mass=np.tile(m, k + 1), rho=np.tile(rho, k + 1), p=np.tile(p, k + 1),
                       kind=np.r_[np.zeros(n, int), np.ones(k * n, int)])
    flat = make_state(images, {"drho"})
    _run(term, flat, Domain(lo=(-L,) * dim, hi=(2 * L,) * dim), consts, n, dim)
    field = "drho" if name == "continuity" else "acc"
    _close(getattr(state, field)[:n], getattr(flat, field)[:n])
