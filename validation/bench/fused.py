"""The fused pass against the two passes it replaces, A/B and alternating.

With continuity density, the default evaluation walks the neighbour record twice: the
density pass sums d rho / dt (and the delta-SPH diffusion), the density advances and the
EOS gives the pressure, then the force pass sums the pressure and viscous forces. The
fused pass (``fused_pass=true``) sums both in one traversal. Its pressure must then come
before the pass, so it is the pressure of the density predicted with the last rate,
rho* = rho^n + dt drho^(n-1), corrected to rho^n + dt drho^n after the pass: within O(dt^2)
of the two-pass pressure, so the results are close but not equal to round-off. This part
measures both sides of that trade:

the speed of the bench scene and the gated metrics of two cases, each form alternating,
measured as every loop option is (:mod:`validation.bench.trials`).
"""

from __future__ import annotations

from validation.bench import trials

FORMS = {"two_passes": {"fused_pass": False}, "fused": {"fused_pass": True}}


def run(dx: float, threads: tuple, repeats: int, log=print, coarsen: float = 1.0) -> dict:
    rows = [trials.speed(dx, t, repeats, FORMS) for t in threads]
    for r in rows:
        log(f"bench: fused pass, {r['threads']} thread(s): two passes / fused per step = "
            f"{r['speedup']:.2f}")
    acc = trials.accuracy(FORMS, coarsen)
    for name, row in acc.items():
        log(f"bench: fused pass, {name}: relative differences {row['relative_difference']}")
    return {"speed": rows, "accuracy": acc, "default": "two_passes", "coarsen": coarsen}
