"""The regression tier: the quick suite's gated SPH runs reproduce the metrics stored in
``cases/<case>/regression.json`` within their measured tolerances
(:mod:`validation.regression`). A drift prints expected, got and tolerance; after an
intended change, ``make regression-update`` rewrites the files and the diff shows what
moved."""

import json

import pytest

from validation.case import case_names
from validation.regression import _check, drift

pytestmark = pytest.mark.regression


@pytest.mark.parametrize("name", case_names())
def test_quick_suite_reproduces_the_stored_metrics(name, quick_report):
    work, _ = quick_report
    runs = json.loads((work / "reports" / "results.json").read_text())["runs"]
    problems = drift(name, runs)
    assert not problems, "\n".join(problems)


def test_the_check_fails_on_drift_and_on_a_lost_nan():
    want = {"value": 0.05, "tolerance": 1e-6}
    assert _check("m", want, 0.05 + 5e-7) == []
    assert _check("m", want, 0.05 + 2e-6)
    assert _check("m", want, float("nan"))
    assert _check("m", {"value": None, "tolerance": None}, float("nan")) == []
    assert _check("m", {"value": None, "tolerance": None}, 0.1)
