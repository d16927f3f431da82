"""Start-up cost: from process start to the end of the first step of
the dam-break case, per scheme.

Cold: an empty Numba cache and an empty generated-pass cache (``NUMBA_CACHE_DIR`` and
``SPH_CACHE_DIR`` point at a new folder), so every compiled function is compiled.
Warm: the same command again on the now filled caches, so every one is loaded.
Both are wall times of a fresh Python process, imports included.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from statistics import median


def first_step(scheme: str) -> None:
    from cases import dam_break
    from validation.runner import build_simulation

    p = dam_break.Params(dx=dam_break.Params().a / 8)
    sim, _ = build_simulation(dam_break, scheme, p)
    sim.health.max_steps = 1
    sim.run(p.t_end)


def _timed(scheme: str, cache: str) -> float:
    env = {**os.environ, "NUMBA_CACHE_DIR": cache, "SPH_CACHE_DIR": cache}
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "validation.bench.startup", "--scheme", scheme],
                   env=env, check=True, capture_output=True)
    return time.perf_counter() - t0


def run(schemes, repeats: int, log=print) -> dict:
    out = {}
    for scheme in schemes:
        cold, warm = [], []
        for _ in range(repeats):
            cache = tempfile.mkdtemp(prefix="sph-cold-")
            try:
                cold.append(_timed(scheme, cache))
                warm.append(_timed(scheme, cache))
            finally:
                shutil.rmtree(cache, ignore_errors=True)
        out[scheme] = {"cold_s": median(cold), "warm_s": median(warm),
                       "cold_runs_s": cold, "warm_runs_s": warm}
        log(f"bench: start-up {scheme}: cold {out[scheme]['cold_s']:.1f} s, "
            f"warm {out[scheme]['warm_s']:.1f} s")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scheme", required=True)
    first_step(ap.parse_args().scheme)


if __name__ == "__main__":
    main()
