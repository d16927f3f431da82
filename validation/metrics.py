"""Metrics shared by the cases: relative norms, interpolated comparisons and fits."""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import curve_fit


def rel_l2(values, exact, scale: float) -> float:
    """sqrt(mean((values - exact)^2)) / scale."""
    values, exact = np.asarray(values), np.asarray(exact)
    return float(np.sqrt(np.mean((values - exact) ** 2)) / scale)


def rel_linf(values, exact, scale: float) -> float:
    return float(np.max(np.abs(np.asarray(values) - np.asarray(exact))) / scale)


def compare_series(t_sim, y_sim, t_ref, y_ref, t_min: float = -math.inf):
    """Relative errors |y_sim(t_ref) - y_ref| / y_ref at the reference points with
    t_min <= t_ref <= the end of the simulated series (linear interpolation)."""
    t_sim, y_sim = np.asarray(t_sim), np.asarray(y_sim)
    t_ref, y_ref = np.asarray(t_ref), np.asarray(y_ref)
    keep = (t_ref >= t_min) & (t_ref <= t_sim[-1])
    if not np.any(keep):
        return np.array([])
    return np.abs(np.interp(t_ref[keep], t_sim, y_sim) - y_ref[keep]) / np.abs(y_ref[keep])


def damped_cosine(t, mean, amp, gamma, omega, phase):
    return mean + amp * np.exp(-gamma * t) * np.cos(omega * t + phase)


def fit_damped_cosine(t, y, omega_guess: float) -> dict:
    """Least-squares fit of y = m + A exp(-gamma t) cos(omega t + phi) with
    ``scipy.optimize.curve_fit``; returns the parameters, the period and the fit residual."""
    t, y = np.asarray(t), np.asarray(y)
    mean0 = float(np.mean(y))
    amp0 = float(y[0] - mean0) or float(np.std(y))
    p0 = [mean0, amp0, 0.0, omega_guess, 0.0]
    try:
        popt, _ = curve_fit(damped_cosine, t, y, p0=p0, maxfev=20000)
    except (RuntimeError, ValueError):
        return {"period": math.nan, "decay_rate": math.nan, "omega": math.nan,
                "amplitude": math.nan, "residual": math.nan}
    mean, amp, gamma, omega, _ = popt
    resid = float(np.sqrt(np.mean((damped_cosine(t, *popt) - y) ** 2)) / (abs(amp) + 1e-300))
    return {"period": float(2 * math.pi / abs(omega)), "decay_rate": float(gamma),
            "omega": float(abs(omega)), "amplitude": float(abs(amp)), "residual": resid}


def binned_profile(coord, values, lo: float, hi: float, width: float) -> dict:
    """Mean of ``values`` in bins of ``width`` along ``coord`` over [lo, hi]: a profile
    {"coord": bin centres, "value": means} with empty bins left out, for the report."""
    coord, values = np.asarray(coord, float), np.asarray(values, float)
    edges = np.arange(lo, hi + 0.5 * width, width)
    if len(edges) < 2:
        edges = np.array([lo, hi])
    count, _ = np.histogram(coord, edges)
    total, _ = np.histogram(coord, edges, weights=values)
    keep = count > 0
    mid = 0.5 * (edges[1:] + edges[:-1])
    return {"coord": mid[keep].tolist(), "value": (total[keep] / count[keep]).tolist()}
