"""Scores that compare a run with another run of the same validate: each run scored
itself against the committed grid reference; when OpenFOAM ran the finest mesh here,
the runs are scored again against that run. Redone on every validate, so it is not one
of the inputs that decide whether a run is reused."""

from __future__ import annotations

from validation.case import check_gates, get_case, optional_part


def against_grid_runs(results: list) -> list:
    """Every run of a case that scores against a grid reference, scored again against
    this validate's own interFoam run on the finest mesh (``CELLS``) when OpenFOAM ran
    it here (that run too: its gap to itself is 0); the runs scored themselves against
    the committed summary's, which a quick suite, with its coarser meshes, keeps."""
    from validation.foam.refs import rescored

    out = list(results)
    for name in {r["case"] for r in results}:
        case = get_case(name)
        foam = optional_part(case, "foam")
        if foam is None or not hasattr(case, "score_series"):
            continue
        fresh = next((r for r in results if r["case"] == name and r["solver"] == "interfoam"
                      and r.get("cells_across") == max(foam.CELLS) and r["status"] == "ok"
                      and "source" not in r), None)
        if fresh is None:
            continue
        grid_gates = {"interfoam": getattr(foam, "GATES", []),
                      "gerris": getattr(optional_part(case, "gerris"), "GATES", [])}
        for k, r in enumerate(out):
            if r["case"] != name or r.get("group") != "sweep":
                continue
            r = rescored(case, r, fresh["series"])
            grid = r["solver"] in grid_gates
            gates = grid_gates[r["solver"]] if grid else case.GATES
            out[k] = dict(r, gates=check_gates(gates, r["metrics"], None if grid
                                               else r["scheme"], r.get("variant")),
                          grid_reference=f"interFoam {fresh['cells_across']} cells across, "
                                         "run by this validate")
    return out

