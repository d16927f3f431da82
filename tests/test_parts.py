"""A term the physics does not need is not in any compiled pass (so it costs nothing)."""

import pytest

from sph.loops import generate_source
from sph.schemes import make_scheme

pytestmark = pytest.mark.unit


def _sources(scheme):
    return "\n".join(generate_source(p, 2) for _, p in scheme.passes)


@pytest.mark.parametrize("name", ("wcsph", "muller"))
def test_switched_off_terms_are_not_compiled(name):
    full = make_scheme(name, dim=2, dx=0.01, nu=1e-3, sigma=0.07, gravity=(0, -9.81))
    bare = make_scheme(name, dim=2, dx=0.01, nu=0.0, sigma=0.0, gravity=(0, 0))
    src_full, src_bare = _sources(full), _sources(bare)
    visc = "laminar_viscosity" if name == "wcsph" else "muller_viscosity"
    assert visc in src_full and visc not in src_bare
    assert "colour_field" in src_full and "colour_field" not in src_bare
    assert "force:gravity" in full.parts and "force:gravity" not in bare.parts
    assert len(bare.passes) < len(full.passes)
    assert bare.fields < full.fields  # unused State fields are never allocated


def test_wcsph_lists_its_parts_in_order():
    s = make_scheme("wcsph", dim=2, dx=0.01, nu=1e-6, gravity=(0, -9.81))
    assert s.parts == ["term:continuity", "term:density_diffusion", "eos:tait",
                       "term:adami_wall", "walls:adami (no_slip)", "term:pressure_gradient",
                       "term:laminar_viscosity", "force:gravity", "integrator:kdk"]


def test_generated_source_is_the_same_in_every_process():
    """The source is the cache key of a compiled pass: it must not depend on the
    process's string-hash salt (a set's order does), or every start recompiles."""
    import os
    import subprocess
    import sys

    code = ("import hashlib; from sph.loops import generate_source; "
            "from sph.schemes import make_scheme; "
            "s = make_scheme('wcsph', dim=2, dx=0.01, sigma=0.07); "
            "print(hashlib.sha1(''.join(generate_source(p, 2, m) for _, p in s.passes "
            "for m in ('scan', 'record', 'read')).encode()).hexdigest())")
    out = {subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env={**os.environ, "PYTHONHASHSEED": str(seed)},
                          check=True).stdout for seed in (1, 2, 3)}
    assert len(out) == 1
