"""Loop options against the default loops, A/B and alternating: each option is kept in
the code as a scheme option, and only one that wins becomes a default.

Every option is measured the same way as the fused pass (:mod:`validation.bench.fused`):

* speed: the bench scene run to its end, without and with the option alternating, ``repeats``
  runs each at every thread count, median seconds per step and the front error of each;
* accuracy: the gated metrics of the hydrostatic column (pressure_l2) and of the dam
  break (front_speed_error, height_mean_error) at their default resolutions, one run in
  each form, and their relative differences.

The options:

* ``neighbour_skin``: a Verlet list. The neighbour record reaches (1 + s) cut-offs and
  serves every evaluation until a particle has moved s/2 cut-offs (Verlet 1967); the
  passes skip the recorded pairs beyond the cut-off, so the sums are the same sums.
* ``position_precision=float32``: the loops read float32 offsets from each particle's
  cell and one byte per recorded neighbour for its cell offset, instead of float64
  positions (13 bytes per pair instead of 20 in 2D).
* ``pair_evaluation=symmetric``: each pair found and its kernel evaluated once for both
  particles, cells coloured in slabs so that no two threads write to one particle.
"""

from __future__ import annotations

from statistics import median

import numba

from validation.bench import scene

# name: (the loops without the option, with it)
TRIALS = {
    "neighbour_skin": ({"neighbour_skin": 0.0}, {"neighbour_skin": 0.1}),
    "position_precision": ({"position_precision": "float64"},
                           {"position_precision": "float32"}),
    "pair_evaluation": ({"pair_evaluation": "one_sided"}, {"pair_evaluation": "symmetric"}),
}
CASES = {"hydrostatic_column": ("pressure_l2",),
         "dam_break": ("front_speed_error", "height_mean_error")}


def _scene_run(dx: float, opts: dict) -> tuple[float, float]:
    res, series = scene.run_to_end(scene.simulation(dx, **opts), dx)
    return res.wall_s / res.steps, scene.score(**series)["front_mean_error"]


def speed(dx: float, threads: int, repeats: int, forms: dict) -> dict:
    """Median seconds per step of each of ``forms`` ({name: options}, the base first),
    runs alternating, after a warm-up of each; ``speedup`` is base over the other."""
    numba.set_num_threads(threads)
    for opts in forms.values():
        scene.simulation(dx, **opts).run(scene.T_END / 50)
    runs = {name: [] for name in forms}
    err = {}
    for _ in range(repeats):
        for name, opts in forms.items():
            t, err[name] = _scene_run(dx, opts)
            runs[name].append(t)
    out = {"threads": threads, "dx": dx}
    for name in forms:
        out[name] = {"s_per_step": median(runs[name]), "runs_s_per_step": runs[name],
                     "front_err": err[name]}
    base, other = list(forms)
    out["speedup"] = out[base]["s_per_step"] / out[other]["s_per_step"]
    return out


def accuracy(forms: dict, coarsen: float = 1.0) -> dict:
    """The gated metrics of the two cases in each of ``forms`` (base first), and their
    relative differences; ``coarsen`` multiplies the cases' default spacing."""
    import functools
    from dataclasses import replace

    from validation.case import case_metrics, get_case
    from validation.runner import build_simulation, run_companion

    base, other = list(forms)
    out = {}
    for name, metrics in CASES.items():
        case = get_case(name)
        params = case.Params()
        params = replace(params, dx=params.dx * coarsen)
        row = {}
        for form, opts in forms.items():
            sim, setup = build_simulation(case, "wcsph", params, opts, None)
            res = sim.run(params.t_end, callbacks=setup.probes)
            values = case_metrics(case, params, sim, setup, functools.partial(
                run_companion, case, "wcsph", opts, None))
            row[form] = {"status": res.status, **{m: values[m] for m in metrics}}
        row["relative_difference"] = {
            m: abs(row[other][m] - row[base][m]) / abs(row[base][m]) for m in metrics}
        out[name] = row
    return out


def run(dx: float, threads: tuple, repeats: int, log=print, coarsen: float = 1.0,
        names: tuple = tuple(TRIALS)) -> dict:
    """Each trial of ``names`` (all by default): its options, speed rows, accuracy, and
    whether wcsph (the scene's scheme) has the option by default."""
    from sph.config import all_options
    from sph.schemes import SCHEMES

    defaults = {k: v for k, (v, _) in all_options().items()} | SCHEMES.get("wcsph").defaults
    out = {}
    for name in names:
        off, opts = TRIALS[name]
        forms = {"base": off, "option": opts}
        rows = [speed(dx, t, repeats, forms) for t in threads]
        for r in rows:
            log(f"bench: {name}, {r['threads']} thread(s): without / with the option per "
                f"step = {r['speedup']:.2f}")
        acc = accuracy(forms, coarsen)
        worst = max(d for row in acc.values() for d in row["relative_difference"].values())
        out[name] = {"options": opts, "speed": rows, "accuracy": acc,
                     "largest_relative_difference": worst,
                     "faster_at_every_thread_count": all(r["speedup"] > 1 for r in rows),
                     "is_default": all(defaults[k] == v for k, v in opts.items())}
    return out
