"""What an unused term costs: the dam-break scene's step with
Morris laminar viscosity (nu = 1e-6) and CSF surface tension (sigma = 0.0728) switched
on, against the same scene with both switched off (no physical viscosity, sigma = 0).

The scheme builder leaves a switched-off term out of the generated loops altogether, so
the "off" step is the step of a scheme that never had the term. Each figure is the
median seconds per step of ``repeats`` runs of a fixed number of steps, after a warm-up.
"""

from __future__ import annotations

from statistics import median

import numba

from validation.bench import scene

ALL_TERMS = dict(viscosity="laminar", nu=1e-6, sigma=0.0728)
SCENE_TERMS = dict(viscosity="none", sigma=0.0)


def _per_step(dx: float, steps: int, opts: dict) -> tuple[float, list]:
    sim = scene.simulation(dx, **opts)
    sim.health.max_steps = steps
    res = sim.run(scene.T_END)
    return res.wall_s / res.steps, sim.scheme.parts


def run(dx: float, steps: int, repeats: int, threads: int) -> dict:
    numba.set_num_threads(threads)
    out = {"dx": dx, "steps": steps, "threads": threads}
    for key, opts in (("all_terms", ALL_TERMS), ("scene_terms", SCENE_TERMS)):
        _per_step(dx, 5, opts)
        times = []
        for _ in range(repeats):
            t, parts = _per_step(dx, steps, opts)
            times.append(t)
        out[f"{key}_s_per_step"] = median(times)
        out[f"{key}_runs_s"] = times
        out[f"{key}_parts"] = parts
    out["ratio"] = out["all_terms_s_per_step"] / out["scene_terms_s_per_step"]
    return out


PLAIN_LOOPS = dict(neighbour_record=False, fastmath=False)


def loop_options(dx: float, repeats: int, threads: int) -> dict:
    """The scene run to its end with the default loops (one neighbour record per
    evaluation, fast-math) and with plain ones (every pass scans the cells, IEEE
    arithmetic): median seconds per step and the front error of each, to show what the
    speed costs in accuracy."""
    numba.set_num_threads(threads)
    out = {"dx": dx, "threads": threads}
    for key, opts in (("plain", PLAIN_LOOPS), ("default", {})):
        scene.simulation(dx, **opts).run(scene.T_END / 50)
        times, err = [], None
        for _ in range(repeats):
            res, series = scene.run_to_end(scene.simulation(dx, **opts), dx)
            times.append(res.wall_s / res.steps)
            err = scene.score(**series)["front_mean_error"]
        out[key] = {"s_per_step": median(times), "runs_s_per_step": times,
                    "front_err": err, "options": opts}
    out["speedup"] = out["plain"]["s_per_step"] / out["default"]["s_per_step"]
    return out
