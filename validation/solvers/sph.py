"""This suite's own SPH core (``sph/``): every registered scheme and each of its named
variants, at the case's spacing scaled by the sweep's factors (three doublings' worth
of resolution, a factor of 4, in a full validate; the CI size, over a factor of 1.67, in
a quick one, where a named variant runs at the gated level only: its convergence is the
full run's). A case may set its own ``SWEEP`` and ``SWEEP_QUICK``. The gates count at
the case default in a full run and at the finest quick level in a quick one.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from validation.case import check_gates, get_case
from validation.job import Job
from validation.params import as_dict
from validation.reuse import cached, code_digest
from validation.solvers.base import Solver

SWEEP = (2.0, 1.0, 0.5)
SWEEP_QUICK = (2.5, 2.0, 1.5)
GATED = 1.0


def levels(case, quick: bool) -> tuple:
    """(dx factors of ``case``, the factor whose gates count)."""
    if quick:
        factors = getattr(case, "SWEEP_QUICK", SWEEP_QUICK)
        return factors, min(factors)
    return getattr(case, "SWEEP", SWEEP), GATED


def variants(name: str, scheme: str) -> dict:
    """{variant: options} of ``scheme`` that apply to case ``name``: those that set no
    option the case sets itself (a case without walls chooses ``walls=none``, so wall
    variants do not apply to it)."""
    from sph.schemes import SCHEMES

    case = get_case(name)
    own = case.setup(case.Params(), scheme).scheme_options
    return {v: opts for v, opts in SCHEMES.get(scheme).variants.items()
            if not set(opts) & set(own)}


class OwnSPH(Solver):
    name = label = "sph"
    own = True
    colour = "tab:blue"
    expected_order = (1.0, "SPH at a fixed h / dx: the kernel's smoothing error falls as "
                           "h^2 but the error of the particle sums on a disordered set "
                           "does not, so flows with a free surface or walls converge at "
                           "about first order (Quinlan, Basa & Lastiwka 2006)")
    describes = "this suite's Numba SPH core"

    def scheme_names(self) -> tuple:
        from sph.schemes import SCHEMES

        return tuple(SCHEMES.names())

    def default_scheme(self) -> str:
        return "wcsph"

    def sizes(self, case, quick: bool) -> tuple:
        factors, gated = levels(case, quick)
        dx0 = case.Params().dx
        return tuple(dx0 * f for f in factors), dx0 * gated

    def jobs(self, case_name: str, quick: bool) -> list:
        case = get_case(case_name)
        sizes, gated = self.sizes(case, quick)
        return [self.job(case_name, scheme, dx, options, gated=dx == gated)
                for scheme in self.scheme_names()
                for name, options in variants(case_name, scheme).items()
                for dx in (sizes if name == "plain" or not quick else (gated,))]

    def method(self, run: dict) -> str:
        """``sph-<scheme>``, with ``+<variant>`` for a named variant other than plain."""
        variant = run.get("variant") or "plain"
        return f"sph-{run['scheme']}" + ("" if variant == "plain" else f"+{variant}")

    def check(self, case, run: dict) -> list:
        return check_gates(case.GATES, run["metrics"], run["scheme"], run.get("variant"),
                           run["status"])

    def estimate(self, case, params, job: Job) -> dict:
        from validation.preflight import iterations_seen, sph_estimate

        mine = self.folder(case.NAME, job.scheme, 1.0)  # runs/<case>/sph-<scheme>-1

        def history():
            return iterations_seen(mine.parent.glob(f"{mine.name[:-1]}*/result.json"))

        return dict(sph_estimate(case, job.scheme, params, job.scheme_overrides, history,
                                 pilot_run=job.pilot), solver=self.name)

    def execute(self, job: Job, case, params, estimate: dict | None) -> tuple:
        import numba

        from validation.runner import run_sph

        key = key_of(job, params, code_digest(job.case))
        result = cached(job.out, key)
        if result is not None:
            return result, True
        before = numba.get_num_threads()
        numba.set_num_threads(min(job.threads, numba.config.NUMBA_NUM_THREADS))
        try:
            result = run_sph(case, job.scheme, params, job.out, show_progress=False,
                             extra={"input_key": key}, scheme_overrides=job.scheme_overrides,
                             max_steps=job.max_steps, estimate=estimate)
        finally:
            numba.set_num_threads(before)
        return result, False

    def run(self, case, params, job: Job, args, argv, estimate: dict | None) -> tuple:
        from validation.runner import run_sph

        result = run_sph(case, job.scheme, params, job.out, argv=argv,
                         show_progress=not args.quiet, health=args.health_bounds,
                         scheme_overrides=job.scheme_overrides, estimate=estimate)
        return result, job.out


def key_of(job: Job, params, digest: str) -> str:
    """The reuse key of an SPH run: case, scheme, parameters, options, step budget, the
    code digest and this module."""
    own = hashlib.sha1(Path(__file__).read_bytes()).hexdigest()[:8]
    blob = json.dumps([job.case, job.scheme, as_dict(params), job.scheme_overrides,
                       job.max_steps, digest, own]
                      + ([job.threads] if job.threads != 1 else []), sort_keys=True)
    return hashlib.sha1(blob.encode()).hexdigest()[:16]


SOLVER = OwnSPH()
