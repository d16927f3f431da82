"""Kernels: unit integral, compact support, gradients and Laplacians against finite
differences, and the spiky gradient near r = 0."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from sph.kernels import KERNELS, get_kernel

pytestmark = pytest.mark.unit
H = 0.37
CASES = [(name, dim) for name in KERNELS.names() for dim in (2, 3)]


def _funcs(name, dim):
    k = get_kernel(name)
    return k, k.norm(dim, H), k.support * H


@pytest.mark.parametrize("name,dim", CASES)
def test_unit_integral(name, dim):
    k, norm, support = _funcs(name, dim)
    shell = (lambda r: 2 * math.pi * r) if dim == 2 else (lambda r: 4 * math.pi * r * r)
    total = quad(lambda r: k.impl.w(r, H, norm, dim) * shell(r), 0, support, limit=400,
                 points=[H] if support > H else None, epsabs=1e-13, epsrel=1e-13)[0]
    assert abs(total - 1.0) < 1e-6


@pytest.mark.parametrize("name,dim", CASES)
def test_vanishes_at_and_beyond_support(name, dim):
    k, norm, support = _funcs(name, dim)
    for r in (support, support * (1 + 1e-9), 1.5 * support, 10 * support):
        assert k.impl.w(r, H, norm, dim) == 0.0
        assert k.impl.f(r, H, norm, dim) == 0.0
        assert k.impl.lap(r, H, norm, dim) == 0.0
    assert k.impl.w(0.5 * support, H, norm, dim) > 0.0


@pytest.mark.parametrize("name,dim", CASES)
def test_gradient_and_laplacian_match_finite_differences(name, dim):
    k, norm, support = _funcs(name, dim)
    w = lambda r: k.impl.w(r, H, norm, dim)  # noqa: E731
    eps = 1e-5 * support
    for q in (0.13, 0.31, 0.52, 0.77, 0.93):
        r = q * support
        if abs(r - H) < 3 * eps:
            continue
        dw = (w(r + eps) - w(r - eps)) / (2 * eps)
        d2w = (w(r + eps) - 2 * w(r) + w(r - eps)) / eps**2
        f = k.impl.f(r, H, norm, dim)
        lap = k.impl.lap(r, H, norm, dim)
        scale = abs(norm) / H**2
        assert f * r == pytest.approx(dw, rel=1e-6, abs=1e-9 * scale * H)
        assert lap == pytest.approx(d2w + (dim - 1) * dw / r, rel=1e-4, abs=1e-6 * scale)


@pytest.mark.parametrize("dim", (2, 3))
def test_spiky_gradient_finite_and_nonzero_near_origin(dim):
    k, norm, support = _funcs("spiky", dim)
    mags = [abs(k.impl.f(r, H, norm, dim) * r) for r in support * np.logspace(-9, -3, 7)]
    assert all(np.isfinite(mags)) and min(mags) > 0
    assert mags[0] == pytest.approx(3 * norm * support**2, rel=1e-6)


@pytest.mark.parametrize("name", ["poly6", "spiky", "viscosity"])
def test_muller_3d_constants_match_the_paper(name):
    paper = {"poly6": 315 / (64 * math.pi * H**9), "spiky": 15 / (math.pi * H**6),
             "viscosity": 15 / (2 * math.pi * H**3)}
    assert get_kernel(name).norm(3, H) == pytest.approx(paper[name], rel=1e-14)


def test_viscosity_kernel_laplacian_is_positive_and_linear():
    for dim, coef in ((2, 40 / (math.pi * H**5)), (3, 45 / (math.pi * H**6))):
        k, norm, support = _funcs("viscosity", dim)
        for r in np.linspace(0.05, 0.95, 7) * support:
            assert k.impl.lap(r, H, norm, dim) == pytest.approx(coef * (H - r), rel=1e-12)
