"""Runs a case in OpenFOAM's interFoam and writes the same ``result.json`` as an SPH run,
with ``cells`` in place of ``particles`` and the case's own metric names.

The case folder is generated from the case's ``foam_spec(params, cells)`` into
``DIR/case``; ``DIR/case/Allrun`` reruns it by hand. A missing tool, a crash or a
divergence gives ``status: failed`` with the log's last lines in ``reason``.
"""

from __future__ import annotations

import math
import traceback
from pathlib import Path

from validation.case import split_metrics
from validation.foam.generate import case_key, render_case
from validation.foam.tool import foam_version, missing_tools, run_case, steps
from validation.params import InputError
from validation.result import envelope, grid_folder, with_estimate, write_json
from validation.solvers.grid import GridSolver

QUICK = 0.5  # a quick validate runs the two coarsest meshes at half their cells


def foam_module(case):
    """``cases.<case>.foam``: the case's interFoam set-up, metrics, meshes and gates."""
    return SOLVER.module(case)


def build_case(foam, params, cells: int, nprocs: int, version: str):
    """The rendered files and their cache key."""
    try:
        spec = foam.foam_spec(params, cells)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    spec.foam_api = version
    files = render_case(spec, nprocs)
    return spec, files, case_key(files, version)


def _execute(foam, params, spec, files, case_dir: Path, nprocs: int, timeout):
    """Run the generated case; returns (status, reason, metrics, series, profiles, wall)."""
    status, reason, wall = run_case(spec, files, case_dir, nprocs, timeout)
    if status != "ok":
        return status, reason, {}, {}, {}, wall
    try:
        metrics, series, profiles = post_process(foam, params, spec, case_dir)
    except Exception as exc:  # a metric that cannot be read is a failed run
        (case_dir.parent / "metrics_error.txt").write_text(traceback.format_exc())
        return "failed", f"metrics: {exc!r}", {}, {}, {}, wall
    return "ok", "", metrics, series, profiles, wall


def run_interfoam(case, params, cells: int, out_dir: Path, nprocs: int = 1, argv=None,
                  extra: dict | None = None, timeout: float | None = None,
                  estimate: dict | None = None) -> dict:
    """Run one case in interFoam; returns the result dictionary (also on disk)."""
    foam = foam_module(case)
    if cells < 4:
        raise InputError(f"--cells must be an integer >= 4, got {cells}")
    if nprocs < 1:
        raise InputError(f"--np must be an integer >= 1, got {nprocs}")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    version = foam_version()
    spec, files, key = build_case(foam, params, cells, nprocs, version)
    case_dir = out_dir / "case"
    status, reason, metrics, series, profiles, wall = _execute(
        foam, params, spec, files, case_dir, nprocs, timeout)
    result = envelope(
        case, "interfoam", "interfoam", params, status, reason, metrics,
        SOLVER.check(case, {"metrics": metrics, "status": status}), argv,
        cells_across=cells, cells=spec.n_cells, nprocs=nprocs, steps=steps(case_dir),
        t_end=spec.t_end, wall_s=wall, series=series, profiles=profiles, openfoam=version,
        post_key=SOLVER.post_key(case), case_dir="case", input_key=key, **(extra or {}))
    write_json(out_dir / "result.json", with_estimate(result, estimate))
    return with_companions(case, params, result, out_dir, timeout)


def with_companions(case, params, result: dict, out_dir: Path, timeout=None) -> dict:
    """``result`` with the metrics of the case's companion runs merged in: the extra
    interFoam cases that its ``foam_companions(params, cells)`` names ({name: FoamSpec},
    such as the drop at rest), each run in ``out_dir/<name>`` and read by
    ``foam_companion_metrics(params, name, spec, case_dir)``. Each companion has its own
    input key, so that adding or changing one never reruns the main case; an unchanged
    finished companion is read again, not rerun. A failed companion leaves its metrics
    (``COMPANION_METRICS[name]``) NaN, with the reason."""
    foam = foam_module(case)
    if result.get("status") != "ok" or not hasattr(foam, "foam_companions"):
        return result
    version, nprocs = result.get("openfoam", foam_version()), result.get("nprocs", 1)
    done, reader, changed = dict(result.get("companions", {})), SOLVER.post_key(case), False
    metrics, notes = dict(result["metrics"]), dict(result.get("metric_notes", {}))
    for name, spec in foam.foam_companions(params, result["cells_across"]).items():
        spec.foam_api = version
        files = render_case(spec, nprocs)
        key, case_dir = case_key(files, version), Path(out_dir) / name
        previous = done.get(name, {})
        wanted = foam.COMPANION_METRICS[name]
        if previous.get("input_key") == key and previous.get("status") == "ok" and \
                case_dir.is_dir():
            if previous.get("post_key") == reader and all(k in metrics for k in wanted):
                continue  # unchanged and already read
            status, reason, wall = "ok", "", previous["wall_s"]
        else:
            status, reason, wall = run_case(spec, files, case_dir, nprocs, timeout)
        found = {}
        if status == "ok":
            try:
                found = foam.foam_companion_metrics(params, name, spec, case_dir)
            except Exception as exc:  # a metric that cannot be read is a failed run
                status, reason = "failed", f"metrics: {exc!r}"
        if status == "ok":
            for k in found:
                notes.pop(k, None)
        else:
            found = dict.fromkeys(wanted, float("nan"))
            notes.update(dict.fromkeys(found, f"the {name} run {status}: {reason}"))
        metrics.update(found)
        done[name] = {"input_key": key, "post_key": reader, "status": status,
                      "reason": reason, "wall_s": wall}
        changed = True
    if not changed:
        return result
    result = dict(result, metrics=metrics, metric_notes=notes, companions=done,
                  gates=SOLVER.check(case, {"metrics": metrics, "status": result["status"]}))
    write_json(Path(out_dir) / "result.json", result)
    return result


def post_process(foam, params, spec, case_dir: Path):
    """(metrics, series, profiles) of a finished case folder."""
    series = foam.foam_series(params, spec, case_dir) if hasattr(foam, "foam_series") else {}
    metrics = foam.foam_metrics(params, spec, case_dir, series)
    profiles = foam.foam_profiles(params, spec, case_dir) if hasattr(foam, "foam_profiles") \
        else {}
    return metrics, series, profiles


def default_foam_dir(case_name: str, cells: int, nprocs: int) -> Path:
    return grid_folder(case_name, SOLVER.name, cells, nprocs)


class InterFoam(GridSolver):
    name, label, part = "interfoam", "interFoam", "foam"
    refs_command = "openfoam-refs"
    size, size_range, result_size, summary_sizes = "cells", (4, None), "cells_across", \
        "meshes"
    readers = ("validation.foam.read",)
    command = "make openfoam-refs  (python -m validation openfoam-refs)"
    colour = "tab:green"
    expected_order = (1.0, "finite volumes of second order for smooth fields, first order "
                           "at a VOF interface that MULES limits: about first order for "
                           "interface metrics")
    describes = ("algebraic VOF (MULES); curvature from the gradient of the volume "
                 "fraction")

    def version(self) -> str:
        return foam_version()

    def version_key(self) -> str:
        return "openfoam"

    def missing(self) -> str:
        tools = missing_tools()
        return f"OpenFOAM tools not found on PATH: {', '.join(tools)} (install with: " \
            "apt-get install -y openfoam)" if tools else ""

    def sizes(self, case, quick: bool) -> tuple:
        meshes = tuple(self.module(case).CELLS)
        if quick:
            meshes = tuple(sorted({max(4, round(c * QUICK)) for c in sorted(meshes)[:2]}))
        return meshes, max(meshes)

    def default_size(self, case):
        return self.module(case).CELLS[0]

    def size_fields(self, job) -> dict:
        return {"cells_across": int(job.size)}

    def input_key(self, case, params, size) -> str:
        return build_case(self.module(case), params, int(size), 1, foam_version())[2]

    def run_one(self, case, params, size, out, estimate=None, argv=None, nprocs=1) -> dict:
        return run_interfoam(case, params, int(size), out, nprocs=nprocs, argv=argv,
                             estimate=estimate)

    def check_args(self, args) -> None:
        from validation.params import InputError

        try:
            nprocs = int(args.np)
        except ValueError:
            raise InputError(f"--np must be an integer >= 1, got {args.np!r}") from None
        if nprocs < 1:
            raise InputError(f"--np must be an integer >= 1, got {args.np!r}")

    def run(self, case, params, job, args, argv, estimate: dict | None) -> tuple:
        self.check_args(args)
        nprocs = int(args.np)
        given = str(self.folder(case.NAME, job.scheme, job.size))  # plus the --set suffix
        suffix = job.out[len(given):] if job.out.startswith(given) else ""
        out = Path(args.out or f"{default_foam_dir(case.NAME, int(job.size), nprocs)}{suffix}")
        if not args.quiet:
            print(f"{case.NAME}: interFoam, {int(job.size)} cells across, {nprocs} "
                  f"rank(s), in {out}/case")
        return self.run_one(case, params, job.size, out, estimate, argv, nprocs), out

    def reread(self, case, params, result: dict, case_dir) -> dict:
        foam = self.module(case)
        spec = foam.foam_spec(params, result["cells_across"])
        metrics, series, profiles = post_process(foam, params, spec, case_dir)
        metrics, notes = split_metrics(metrics)
        return dict(result, metrics=metrics, metric_notes=notes, series=series,
                    profiles=profiles)

    def completed(self, case, params, result: dict, out) -> dict:
        return with_companions(case, params, result, Path(out))

    def interface(self, run: dict, t: float):
        """(time written nearest ``t``, cell centres, alpha.water) of a finished run."""
        from validation.foam.read import cell_fields, written_times

        case_dir = Path(run["out"]) / run["case_dir"]
        t_hit = min(written_times(case_dir), key=lambda s: abs(s - t))
        f = cell_fields(case_dir, t_hit)
        return t_hit, f.xy, f["alpha.water"]

    def header_extra(self, part, runs: list) -> dict:
        return {"cells": [r.get("cells") for r in runs], "nprocs": 1}

    def estimate(self, case, params, job) -> dict:
        """Its mesh, and steps and seconds per cell-step scaled from the committed run of
        the same case nearest in mesh (the step follows the Courant number, so steps grow
        with the cells across, and never take fewer than the set-up's largest step
        allows, as where the probes' sampling caps it); without one, t_end over that
        largest step, and a rough rate."""
        from validation.preflight import BASE_MEMORY, BYTES_PER_CELL, START_S

        cells = int(job.size)
        spec = self.module(case).foam_spec(params, cells)
        refs = [r for r in self.committed_runs() if r["case"] == case.NAME
                and r.get("steps") and r.get("cells") and r.get("wall_s")]
        fewest = math.ceil(spec.t_end / (spec.max_dt or spec.t_end / 100))
        if refs:
            ref = min(refs, key=lambda r: abs(r["cells_across"] - cells))
            steps = max(math.ceil(ref["steps"] * cells / ref["cells_across"] * params.t_end
                                  / ref["params"]["t_end"]), fewest)
            rate = ref["wall_s"] / (ref["cells"] * ref["steps"])
            source = "committed interFoam runs"
        else:
            steps = fewest
            rate, source = SECONDS_PER_CELL_STEP, "built-in defaults (rough)"
        return {"solver": self.name, "cells": spec.n_cells, "steps": steps,
                "memory_bytes": BASE_MEMORY + spec.n_cells * BYTES_PER_CELL,
                "wall_s": START_S + spec.n_cells * steps * rate, "source": source}


SECONDS_PER_CELL_STEP = 4.0e-6  # rough, without a committed run to scale from
SOLVER = InterFoam()
