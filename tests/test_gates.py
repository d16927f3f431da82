"""Accuracy gates of every case that gates wcsph, at the gate resolution (the case
defaults), against the references only. The regression tier (``test_regression.py``)
compares against stored results and is kept apart from these.

A gate the method is known to fail is a strict expected failure that names its
exception, and it carries a bound: the measured value plus a stated margin, asserted
before the gate, so that a known failure that gets worse fails loudly.
"""

import pytest

from validation.case import case_names, get_case
from validation.params import build_params
from validation.runner import run_sph

pytestmark = pytest.mark.gates
# case: (reason, {metric: bound}); each bound is the value measured at the gate
# resolution plus a margin of about 15% of it
KNOWN_FAILURES = {
    "dam_break_impact": ("the mean pressure at P1 after the run-up is 56% above Lobovsky et "
                         "al.'s at dx = H/60 with free-slip walls (0.93 against 0.59 rho g "
                         "H); with no-slip walls it is within 3% at H/30: the load after "
                         "the run-up depends on dissipation at the walls that the 2D "
                         "model does not have", {"p1_plateau_error": 0.65,
                                                 "p1_impact_time_error": 0.03}),
}
GATED = [n for n in case_names() if any("wcsph" in g.schemes for g in get_case(n).GATES)]
CASES = [
    pytest.param(name, marks=pytest.mark.xfail(reason=KNOWN_FAILURES[name][0], strict=True,
                                               raises=AssertionError))
    if name in KNOWN_FAILURES else name
    for name in GATED
]


def _finished_within_known_bounds(name: str, result: dict, known: dict) -> None:
    """A run that did not finish, or a known failure beyond its bound, raises a
    RuntimeError: not an AssertionError, so that a strict expected failure cannot absorb
    it."""
    bounds = known.get(name, ("", {}))[1]
    worse = {m: result["metrics"].get(m) for m, b in bounds.items()
             if not result["metrics"].get(m, float("inf")) <= b}
    if result["status"] != "ok" or worse:
        raise RuntimeError(f"{name}: {result['status']} {result['reason']}; beyond the "
                           f"bound of a known failure: {worse}")


@pytest.mark.parametrize("name", CASES)
def test_wcsph_gates(name, tmp_path, record_property):
    case = get_case(name)
    params = build_params(case.Params, {})
    result = run_sph(case, "wcsph", params, tmp_path, show_progress=False)
    for gate in result["gates"]:
        record_property(gate["metric"], gate["value"])
    _finished_within_known_bounds(name, result, KNOWN_FAILURES)
    assert result["gates"], "every case here has at least one wcsph gate"
    failed = [g for g in result["gates"] if not g["pass"]]
    assert not failed, failed


def test_wcsph_hydrostatic_column_from_uniform_density_settles(tmp_path):
    """Started at rho0 everywhere (zero pressure), the column must reach the hydrostatic
    pressure by the end of the damping, within the same gate: a scheme that did nothing
    would keep p = 0, an L2 error of 0.58."""
    case = get_case("hydrostatic_column")
    params = build_params(case.Params, {"start": "uniform"})
    result = run_sph(case, "wcsph", params, tmp_path, show_progress=False)
    assert result["status"] == "ok", result["reason"]
    [gate] = [g for g in case.GATES if g.metric == "pressure_l2"]
    assert result["metrics"]["pressure_l2_damped"] <= gate.limit, result["metrics"]
    assert result["metrics"]["pressure_l2"] <= gate.limit, result["metrics"]


MULLER_GATED = sorted({(n, g.variant or "plain") for n in case_names()
                       for g in get_case(n).GATES if "muller" in g.schemes})


@pytest.mark.parametrize("name, variant", MULLER_GATED)
def test_muller_gates_in_the_variant_they_name(name, variant, tmp_path):
    """Müller's graphics-grade gates, run in the variant each names, at the gate
    resolution."""
    from sph.schemes import variant_options

    case = get_case(name)
    params = build_params(case.Params, {})
    result = run_sph(case, "muller", params, tmp_path, show_progress=False,
                     scheme_overrides=variant_options("muller", variant))
    assert result["variant"] == variant
    gates = [g for g in result["gates"] if g.get("variant", "plain") == variant]
    assert gates, "every pair here has a gate"
    failed = [g for g in gates if not g["pass"]]
    assert not failed, (result["status"], result["reason"], failed)


# dfsph meets the engineering gates on the Poiseuille channel and the dam break; on the
# column at rest it is known to fail
DFSPH_KNOWN = {
    "hydrostatic_column": ("the pressure of the column at rest scatters from particle to "
                           "particle and grows too steep with depth: pressure_l2 0.23 at "
                           "H/30; the constant-density system barely sees a particle-scale "
                           "pattern of stiffness", {"pressure_l2": 0.27}),
}
# the impact and the drop take 30 s and more with dfsph: make validate scores them
DFSPH_CASES = [
    pytest.param(name, marks=pytest.mark.xfail(reason=DFSPH_KNOWN[name][0], strict=True,
                                               raises=AssertionError))
    if name in DFSPH_KNOWN else name
    for name in ("hydrostatic_column", "poiseuille", "dam_break")
]


@pytest.mark.parametrize("name", DFSPH_CASES)
def test_dfsph_meets_the_engineering_gates(name, tmp_path):
    case = get_case(name)
    params = build_params(case.Params, {})
    result = run_sph(case, "dfsph", params, tmp_path, show_progress=False)
    _finished_within_known_bounds(name, result, DFSPH_KNOWN)
    assert result["gates"], "every case here gates dfsph"
    failed = [g for g in result["gates"] if not g["pass"]]
    assert not failed, failed
