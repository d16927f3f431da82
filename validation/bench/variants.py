"""The cost per step of each named variant of the bench scene's scheme (wcsph) against the
scheme as defined, on the bench scene, measured as the loop options are
(:func:`validation.bench.trials.speed`: the scene run to its end in both forms,
alternating, ``repeats`` runs each at every thread count, medians). A variant changes
the results, so its front error is reported beside its cost; its verdicts on the cases
are those of ``make validate`` (the variants table of the report).
"""

from __future__ import annotations

from validation.bench import trials

SCHEME = "wcsph"  # the scheme of the bench scene (validation.bench.scene)


def run(dx: float, threads: tuple, repeats: int, log=print) -> dict:
    """{variant: {options, speed rows, cost ratio per thread count}} for every named
    variant of the scene's scheme other than ``plain``."""
    from sph.schemes import SCHEMES

    out = {}
    for name, opts in SCHEMES.get(SCHEME).variants.items():
        if name == "plain":
            continue
        rows = []
        for t in threads:
            r = trials.speed(dx, t, repeats, {"base": {}, "option": opts})
            r["cost_ratio"] = 1.0 / r["speedup"]
            log(f"bench: {SCHEME} {name}, {t} thread(s): variant / plain per step = "
                f"{r['cost_ratio']:.2f}")
            rows.append(r)
        out[name] = {"scheme": SCHEME, "options": opts, "speed": rows}
    return out
