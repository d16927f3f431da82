"""Every case runs for a few steps with both schemes and writes a complete result.json."""

import json

import pytest

from validation.case import case_names, get_case
from validation.params import build_params
from validation.runner import run_sph

pytestmark = pytest.mark.smoke
KEYS = {"case", "solver", "scheme", "params", "status", "reason", "particles", "steps",
        "t_end", "wall_s", "metrics", "gates", "provenance"}


@pytest.mark.parametrize("scheme", ("wcsph", "muller"))
@pytest.mark.parametrize("name", case_names())
def test_case_runs_a_few_steps(name, scheme, tmp_path):
    case = get_case(name)
    defaults = case.Params()
    params = build_params(case.Params, {"t_end": defaults.t_end / 400})
    result = run_sph(case, scheme, params, tmp_path, show_progress=False)
    on_disk = json.loads((tmp_path / "result.json").read_text())
    assert KEYS <= set(on_disk)
    assert on_disk["status"] == "ok", on_disk["reason"]
    assert on_disk["steps"] >= 1 and on_disk["particles"] > 0
    assert on_disk["params"] == result["params"] and on_disk["params"]["t_end"] == params.t_end
    assert {"git_commit", "packages", "cpu", "threads", "date", "command"} <= set(
        on_disk["provenance"])
    assert (tmp_path / "snapshots.pvd").exists() and (tmp_path / "log.csv").exists()
    assert len(list(tmp_path.glob("snap_*.vtu"))) >= 2
    for metric, value in on_disk["metrics"].items():  # a run too short for a metric
        assert value is not None or on_disk["metric_notes"].get(metric), metric
    for gate in on_disk["gates"]:
        assert {"metric", "value", "limit", "pass", "why"} <= set(gate) and gate["why"]
