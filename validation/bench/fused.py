"""The fused pass against the two passes it replaces, A/B and alternating.

With continuity density, the default evaluation walks the neighbour record twice: the
density pass sums d rho / dt (and the delta-SPH diffusion), the density advances and the
EOS gives the pressure, then the force pass sums the pressure and viscous forces. The
fused pass (``fused_pass=true``) sums both in one traversal. Its pressure must then come
before the pass, so it is the pressure of the density predicted with the last rate,
rho* = rho^n + dt drho^(n-1), corrected to rho^n + dt drho^n after the pass: within O(dt^2)
of the two-pass pressure, so the results are close but not equal to round-off. This part
measures both sides of that trade:

* speed: the bench scene run to its end, the two forms alternating, ``repeats`` runs
  each at every thread count, median seconds per step and the front error of each;
* accuracy: the gated metrics of the hydrostatic column (pressure_l2) and of the dam
  break (front_speed_error, height_mean_error) at their default resolutions, run once in
  each form, with their relative differences.
"""

from __future__ import annotations

from statistics import median

import numba

from validation.bench import scene

FORMS = {"two_passes": {"fused_pass": False}, "fused": {"fused_pass": True}}
CASES = {"hydrostatic_column": ("pressure_l2",),
         "dam_break": ("front_speed_error", "height_mean_error")}


def _scene_run(dx: float, opts: dict) -> tuple[float, float]:
    res, series = scene.run_to_end(scene.simulation(dx, **opts), dx)
    return res.wall_s / res.steps, scene.score(**series)["front_mean_error"]


def speed(dx: float, threads: int, repeats: int) -> dict:
    """Median seconds per step of each form, runs alternating, after a warm-up of each."""
    numba.set_num_threads(threads)
    for opts in FORMS.values():
        scene.simulation(dx, **opts).run(scene.T_END / 50)
    runs = {name: [] for name in FORMS}
    err = {}
    for _ in range(repeats):
        for name, opts in FORMS.items():
            t, err[name] = _scene_run(dx, opts)
            runs[name].append(t)
    out = {"threads": threads, "dx": dx}
    for name in FORMS:
        out[name] = {"s_per_step": median(runs[name]), "runs_s_per_step": runs[name],
                     "front_err": err[name]}
    out["speedup"] = out["two_passes"]["s_per_step"] / out["fused"]["s_per_step"]
    return out


def accuracy(coarsen: float = 1.0) -> dict:
    """The gated metrics of the two cases in each form, and their relative differences;
    ``coarsen`` multiplies the cases' default spacing (1 in ``make bench``)."""
    from dataclasses import replace

    from validation.case import get_case
    from validation.runner import build_simulation

    out = {}
    for name, metrics in CASES.items():
        case = get_case(name)
        params = case.Params()
        params = replace(params, dx=params.dx * coarsen)
        row = {}
        for form, opts in FORMS.items():
            sim, setup = build_simulation(case, "wcsph", params, opts, None)
            res = sim.run(params.t_end, callbacks=setup.probes)
            values = case.metrics(params, sim, setup)
            row[form] = {"status": res.status, **{m: values[m] for m in metrics}}
        row["relative_difference"] = {
            m: abs(row["fused"][m] - row["two_passes"][m]) / abs(row["two_passes"][m])
            for m in metrics}
        out[name] = row
    return out


def run(dx: float, threads: tuple, repeats: int, log=print, coarsen: float = 1.0) -> dict:
    rows = [speed(dx, t, repeats) for t in threads]
    for r in rows:
        log(f"bench: fused pass, {r['threads']} thread(s): two passes / fused per step = "
            f"{r['speedup']:.2f}")
    acc = accuracy(coarsen)
    for name, row in acc.items():
        log(f"bench: fused pass, {name}: relative differences {row['relative_difference']}")
    return {"speed": rows, "accuracy": acc, "default": "two_passes", "coarsen": coarsen}
