"""Why a run ended where it did: numbers of the mechanisms that make a compressible SPH run
diverge, measured on every SPH run and stated on the case page for those that did not
reach their end time.

* the density deviation at the start, max |rho - rho0| / rho0 over the fluid after the
  first density evaluation: with summation density, the deficit where a wall or the free
  surface cuts the kernel support, deepest at a corner;
* the tension it produces with the linear law p = k (rho - rho0), k rho0 times that
  deficit, in units of rho0 U^2 (zero with a clamped law);
* the kinetic energy's peak over 1/2 M U^2 (M the fluid's mass, U the scene's velocity
  scale): well above 1, the flow gained energy that gravity or the start did not give
  it;
* the closest pair of fluid particles at the end, over dx: far below 1, particles have
  paired up under negative pressure (the tensile instability, Swegle et al. 1995);
* a fluid particle past a wall face (``sph.simulation.Simulation.past_wall``): when it was
  first seen, how deep the deepest went (in dx) and through which face, flagged on the
  case page for every run, finished or not.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree


def closest_pair(x: np.ndarray) -> float:
    """The smallest distance between two of the points ``x`` (inf for fewer than two)."""
    if len(x) < 2 or not np.all(np.isfinite(x)):
        return math.inf if len(x) < 2 else math.nan
    d, _ = cKDTree(x).query(x, k=2)
    return float(d[:, 1].min())


def diagnose(sim, log: list) -> dict:
    """The mechanism numbers of the module docstring for the run ``sim`` with its step
    ``log`` (rows of ``sph.simulation.LOG_COLUMNS``)."""
    cfg, nf = sim.scheme.cfg, sim.nf
    s = sim.state
    mass = float(s.m[:nf].sum())
    scale = 0.5 * mass * cfg.U**2
    deviation = float(log[0][5]) if log else math.nan
    linear = cfg.eos == "linear"
    tension = sim.scheme.consts["b_tait"] * deviation / (cfg.rho0 * cfg.U**2) if linear else 0.0
    peak = max((row[4] for row in log), default=math.nan)
    return {
        "density_deviation_start": deviation,
        "tension_start": tension,
        "kinetic_energy_peak": float(peak) / scale if scale > 0 else math.nan,
        "closest_pair": closest_pair(s.x[:nf]) / cfg.dx,
        "past_wall": dict(getattr(sim, "past_wall", {})),
    }


def _g(value, fmt: str) -> str:
    """``value`` in ``fmt``; "not finite" for a value a run's state left as NaN (null)."""
    return "not finite" if value is None or not math.isfinite(value) else format(value, fmt)


def past_wall(r: dict) -> str:
    """One line for a run in which a fluid particle passed a wall face, else ''."""
    flag = (r.get("diagnosis") or {}).get("past_wall") or {}
    if not flag:
        return ""
    return (f"fluid past the wall face {flag['face']} from t = {flag['first_t']:.4g} s "
            f"(step {flag['first_step']}); the deepest {flag['depth']:.2g} dx past it "
            f"at t = {flag['at_t']:.4g} s, up to {flag['particles']} particles at once.")


def sentence(r: dict) -> str:
    """One line for a run that did not reach its end time: where it stopped, why, and the
    mechanism's numbers."""
    d = r.get("diagnosis") or {}
    at = (f"stopped at t = {r.get('t_reached', math.nan):.4g} s of {r.get('t_end', math.nan):.4g}"
          f" (step {r.get('steps', 0)}): {r.get('reason') or r.get('status')}")
    if not d:
        return at + "."
    parts = [f"at the start the density deviated from rho0 by up to "
             f"{100 * d['density_deviation_start']:.0f}% (where a wall or the surface cuts "
             "the kernel support)"]
    if d.get("tension_start"):
        parts.append(f"a tension of up to {d['tension_start']:.3g} rho0 U^2 under the "
                     "linear law")
    parts.append(f"the kinetic energy peaked at {_g(d.get('kinetic_energy_peak'), '.3g')} "
                 "times 1/2 M U^2")
    parts.append(f"the closest fluid particles were {_g(d.get('closest_pair'), '.2g')} dx "
                 "apart at the end")
    return f"{at}; " + "; ".join(parts) + "."
