"""The clamped linear EOS against NumPy: p = max(0, k (rho - rho0))."""

import numpy as np
import pytest

from sph.eos.clamped import clamped_pressure
from sph.schemes import make_scheme

pytestmark = pytest.mark.unit


def test_clamped_pressure_matches_numpy_and_is_never_negative():
    rng = np.random.default_rng(3)
    rho = 1000.0 * (1 + 0.2 * (rng.random(500) - 0.5))
    p = np.full(500, np.nan)
    clamped_pressure(rho, p, 400, 1000.0, 37.0)
    expected = np.maximum(0.0, 37.0 * (rho[:400] - 1000.0))
    np.testing.assert_allclose(p[:400], expected, rtol=1e-14, atol=0.0)
    assert (p[:400] >= 0).all() and np.isnan(p[400:]).all()  # walls untouched
    assert (p[:400] == 0).sum() > 100  # the sample does reach the clamp


def test_the_muller_scheme_lists_the_clamped_eos_and_wcsph_refuses_it():
    s = make_scheme("muller", dim=2, dx=0.01, eos="clamped")
    assert "eos:clamped" in s.parts and "eos:linear" not in s.parts
    with pytest.raises(ValueError, match="eos=clamped .* use eos=tait or eos=linear"):
        make_scheme("wcsph", dim=2, dx=0.01, eos="clamped")
