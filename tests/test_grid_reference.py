"""The dam break's comparison with the grid reference: against the committed interFoam
summary by default, against this validate's own interFoam run only on the finest mesh."""

import math

import numpy as np
import pytest

from cases.dam_break import Params, score_series
from cases.dam_break.foam import CELLS
from validation.params import as_dict
from validation.rescore import against_grid_runs

pytestmark = pytest.mark.unit
P = Params()


def _series(scale: float) -> dict:
    t = np.linspace(0, P.t_end, 120)
    T = t * math.sqrt(2 * P.g / P.a)
    front = P.a * (1 + 0.4 * T**2 / (1 + 0.3 * T)) * scale
    height = 2 * P.a * np.exp(-0.3 * t * math.sqrt(P.g / P.a))
    return {"front": {"t": t.tolist(), "y": front.tolist()},
            "height": {"t": t.tolist(), "y": height.tolist()}}


def _run(solver: str, scale: float, cells: int = 0) -> dict:
    return {"case": "dam_break", "solver": solver, "scheme": "wcsph" if solver == "sph"
            else "interfoam", "status": "ok", "group": "sweep", "params": as_dict(P),
            "cells_across": cells, "series": _series(scale), "metrics": {}, "gates": []}


def test_a_front_two_percent_ahead_of_the_reference_is_two_percent_off():
    out = score_series(P, _series(1.02), grid=_series(1.0))
    assert out["front_vs_reference"] == pytest.approx(0.02, rel=1e-9)


@pytest.mark.parametrize("cells, replaced", [(max(CELLS), True), (min(CELLS), False)])
def test_only_a_fresh_run_on_the_finest_mesh_replaces_the_committed_reference(cells,
                                                                               replaced):
    sph, foam = _run("sph", 1.02), _run("interfoam", 1.0, cells)
    sph["metrics"] = score_series(P, sph["series"])  # against the committed summary
    committed = sph["metrics"]["front_vs_reference"]
    out = against_grid_runs([sph, foam])
    got = out[0]["metrics"]["front_vs_reference"]
    if replaced:
        assert got == pytest.approx(0.02, rel=1e-9) and "run by this validate" in \
            out[0]["grid_reference"]
        assert [g["metric"] for g in out[0]["gates"]] == ["front_speed_error",
                                                          "front_vs_reference",
                                                          "height_mean_error"]
    else:
        assert got == committed and "grid_reference" not in out[0]


def test_rescoring_keeps_each_grid_solvers_own_gates():
    """A Gerris run scored again against this validate's interFoam run is checked with
    Gerris's gates, an interFoam run with interFoam's, as they were before."""
    from cases.dam_break import foam as foam_part
    from cases.dam_break import gerris as gerris_part

    gerris = dict(_run("gerris", 1.05), scheme="gerris")
    foam = _run("interfoam", 1.0, max(CELLS))
    out = {r["solver"]: r for r in against_grid_runs([gerris, foam])}
    for solver, part in (("gerris", gerris_part), ("interfoam", foam_part)):
        assert [g["metric"] for g in out[solver]["gates"]] == [g.metric for g in part.GATES]
    [gap] = [g for g in out["gerris"]["gates"] if g["metric"] == "front_vs_reference"]
    assert gap["value"] == pytest.approx(0.05, rel=1e-9) and not gap["pass"]


def test_rescoring_keeps_the_metrics_every_run_has_and_the_variant_gates():
    """A Müller run in the clamped variant, scored again against this validate's
    interFoam run, keeps its ``unfinished`` (which series scoring does not compute) and
    is checked with the gates that name its variant."""
    sph = dict(_run("sph", 1.02), scheme="muller", variant="clamped",
               metrics={"unfinished": 0.0})
    foam = _run("interfoam", 1.0, max(CELLS))
    [out] = [r for r in against_grid_runs([sph, foam]) if r["solver"] == "sph"]
    assert out["metrics"]["unfinished"] == 0.0 and "front_speed_error" in out["metrics"]
    gates = {g["metric"]: g for g in out["gates"]}
    assert set(gates) == {"unfinished", "front_speed_error"} and gates["unfinished"]["pass"]
