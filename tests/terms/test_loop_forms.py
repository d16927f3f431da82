"""The other forms of the pair loop against the same NumPy references as the default
one-sided loop: symmetric pairs (each pair once, both particles' sums from it, cells
coloured in slabs), float32 positions relative to the cells, and a record with a skin
(pairs beyond the cut-off in it). Every slot kind is covered (x_ij, v_i - vt_j with wall
velocities, x_ij x_ij^T, (v_i - vt_j) x_ij^T), passes that include the particle itself,
finishers, and the 3D half stencil."""

import importlib
import inspect

import pytest

from terms import common

pytestmark = pytest.mark.unit

# a skin: the record reaches 1.1 cut-offs, and compact terms sum its far pairs as zeros
FORMS = {"symmetric": ({"symmetric": True}, 0.0), "float32": ({"relative": True}, 1e-5),
         "skin": ({"skin": 0.1}, 0.0)}
# the terms whose test takes (dim, rng); the others are checked through these parts
TERMS_2D = ("artificial_viscosity", "continuity", "curvature", "curvature_band",
            "density_diffusion", "dfsph_factor", "dfsph_pressure", "laminar_viscosity",
            "pressure_gradient", "shifting", "summation_density", "surface_tension_csf")
TERMS_3D = ("curvature", "laminar_viscosity", "pressure_gradient", "summation_density")
CASES = ([(t, 2) for t in TERMS_2D] + [(t, 3) for t in TERMS_3D])


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("name,dim", CASES)
def test_term_in_loop_form(name, dim, form, rng, monkeypatch):
    flags, rtol = FORMS[form]
    monkeypatch.setattr(common, "LOOP", flags)
    monkeypatch.setattr(common, "LOOP_RTOL", rtol)
    test = getattr(importlib.import_module(f"terms.test_{name}"), f"test_{name}")
    assert list(inspect.signature(test).parameters) == ["dim", "rng"]
    test(dim, rng)
