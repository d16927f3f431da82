"""Every registered term has its test file here, with a NumPy reference in it, and every
pair-function parameter of every term is bound when the schemes build it."""

import importlib
from pathlib import Path

import pytest

from sph.config import all_options
from sph.terms import TERMS

pytestmark = pytest.mark.unit
HERE = Path(__file__).parent


@pytest.mark.parametrize("name", TERMS.names())
def test_term_has_a_numpy_reference(name):
    assert (HERE / f"test_{name}.py").exists(), f"tests/terms/test_{name}.py is missing"
    module = importlib.import_module(f"terms.test_{name}")
    assert callable(getattr(module, "reference", None)), f"test_{name}.py has no reference"


def test_pair_parameters_are_named_constants_or_options():
    from sph.schemes import make_scheme

    for scheme, opts in (("wcsph", dict(sigma=0.07, nu=1e-3, gravity=(0, -9.8))),
                         ("wcsph", dict(viscosity="artificial")),
                         ("muller", dict(sigma=0.07, nu=1e-3))):
        built = make_scheme(scheme, dim=2, dx=0.05, **opts)
        for _, p in built.passes:
            missing = [n for n in p.param_names() if n not in built.consts]
            assert not missing, (scheme, p.name, missing)
    assert "hdx" in all_options() and "pressure_form" in all_options()
