"""Accuracy gates of every case that gates wcsph, at the gate resolution (the case
defaults), against the references only. The regression tier (``test_regression.py``)
compares against stored results and is kept apart from these.

The known failures are those of each case's ledger (``cases/<case>/known_failures.toml``,
:mod:`validation.ledger`) at the gate resolution: each is a strict expected failure, and
its bound (the measured value plus its measured spread) is checked before the gate, so
that a known failure that gets worse, or ends with another status, fails loudly, and one
that passes fails as an unexpected pass until the ledger loses it.
"""

import math

import pytest

from validation.case import case_names, get_case
from validation.ledger import case_verdict
from validation.params import build_params
from validation.runner import run_sph

pytestmark = pytest.mark.gates


def known_here(name: str, method: str) -> list:
    """[(metric, level, cause)] of the ledger of case ``name`` for ``method`` at the
    case's default resolution."""
    case = get_case(name)
    p = case.Params()
    across = getattr(p, case.SCALE) / p.dx
    return [(k.metric, k.level(across), k.cause) for k in case_verdict(name).known
            if k.method == method and k.level(across) is not None]


def param(name: str, method: str, *rest):
    """A test parameter, a strict expected failure when the ledger knows one here."""
    known = known_here(name, method)
    if not known:
        return pytest.param(name, *rest)
    why = "; ".join(f"{m}: {cause}" for m, _, cause in known)
    return pytest.param(name, *rest, marks=pytest.mark.xfail(reason=why, strict=True,
                                                             raises=AssertionError))


def within(value: float, level) -> bool:
    """Whether ``value`` lies within a ledger level's bound; a metric that has no value
    where the ledger recorded none is within it, as the verdict judges it."""
    return value <= level.bound or (math.isnan(value) and math.isnan(level.value))


def _within_known_bounds(name: str, method: str, result: dict) -> None:
    """A known failure beyond its bound, or with another status than the ledger's, raises
    a RuntimeError: not an AssertionError, so that a strict expected failure cannot
    absorb it; so does a run that did not finish where the ledger expects it to."""
    known = known_here(name, method)
    statuses = {s for _, level, _ in known for s in (level.status, *level.also)} or {"ok"}
    if result["status"] not in statuses:
        raise RuntimeError(f"{name} {method}: {result['status']} {result['reason']}; the "
                           f"ledger expects {', '.join(sorted(statuses))}")
    worse = {m: level.quantity(result, m) for m, level, _ in known
             if not within(level.quantity(result, m), level)}
    if worse:
        raise RuntimeError(f"{name} {method}: beyond the bound of a known failure: {worse}")


GATED = [n for n in case_names() if any("wcsph" in g.scored() for g in get_case(n).GATES)]
CASES = [param(name, "sph-wcsph") for name in GATED]


@pytest.mark.parametrize("name", CASES)
def test_wcsph_gates(name, tmp_path, record_property):
    case = get_case(name)
    params = build_params(case.Params, {})
    result = run_sph(case, "wcsph", params, tmp_path, show_progress=False)
    for gate in result["gates"]:
        record_property(gate["metric"], gate["value"])
    _within_known_bounds(name, "sph-wcsph", result)
    assert result["gates"], "every case here has at least one wcsph gate"
    failed = [g for g in result["gates"] if not g["pass"]]
    assert not failed, failed


def test_a_column_that_does_nothing_passes_the_hydrostatic_start_and_fails_the_uniform():
    """A scheme that leaves every particle as it started keeps the hydrostatic start's
    exact pressure (pressure_l2 = 0) but the uniform start's p = 0, an L2 error of 0.58:
    the companion's gate fails it."""
    from validation.case import CompanionRun, check_gates
    from validation.runner import build_simulation

    case = get_case("hydrostatic_column")
    params = build_params(case.Params, {})
    sim, setup = build_simulation(case, "wcsph", params)
    still, _ = build_simulation(case, "wcsph", case.companions(params)["uniform"].params)
    metrics = case.metrics(params, sim, setup, companions={
        "uniform": CompanionRun(still, "ok", "", [])})
    verdict = {g["metric"]: g["pass"] for g in check_gates(case.GATES, metrics, "wcsph")}
    assert metrics["pressure_l2"] < 1e-6 and verdict["pressure_l2"]
    assert metrics["pressure_l2_uniform"] > 0.5 and not verdict["pressure_l2_uniform"]


MULLER_GATED = [param(n, f"sph-muller+{v}", v) if v != "plain" else param(n, "sph-muller", v)
                for n, v in sorted({(n, g.variant or "plain") for n in case_names()
                                    for g in get_case(n).GATES if "muller" in g.scored()})]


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
    _within_known_bounds(name, "sph-muller" + ("" if variant == "plain" else f"+{variant}"),
                         result)
    gates = [g for g in result["gates"] if g.get("variant", "plain") == variant]
    assert gates, "every pair here has a gate"
    failed = [g for g in gates if not g["pass"]]
    assert not failed, (result["status"], result["reason"], failed)


# the impact and the drop take 30 s and more with dfsph: make validate scores them
DFSPH_CASES = [param(name, "sph-dfsph") for name in ("hydrostatic_column", "poiseuille",
                                                      "dam_break")]


@pytest.mark.parametrize("name", DFSPH_CASES)
def test_dfsph_meets_the_engineering_gates(name, tmp_path):
    case = get_case(name)
    params = build_params(case.Params, {})
    result = run_sph(case, "dfsph", params, tmp_path, show_progress=False)
    _within_known_bounds(name, "sph-dfsph", result)
    assert result["gates"], "every case here gates dfsph"
    failed = [g for g in result["gates"] if not g["pass"]]
    assert not failed, failed
