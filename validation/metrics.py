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


def first_crossing(t, y, level: float) -> float:
    """The first time ``y`` reaches ``level`` (linear between samples); NaN if never."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    above = np.nonzero(y >= level)[0]
    if not above.size:
        return math.nan
    k = int(above[0])
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (level - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1]))


def window_slope(t, y, lo: float, hi: float) -> float:
    """Least-squares slope dy/dt of the samples with lo <= t <= hi; NaN with fewer than
    three of them."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    keep = (t >= lo) & (t <= hi) & np.isfinite(y)
    return float(np.polyfit(t[keep], y[keep], 1)[0]) if keep.sum() >= 3 else math.nan


def mean_gap(t_sim, y_sim, t_ref, y_ref, lo: float, hi: float) -> float:
    """mean |y_sim - y_ref(t_sim)| / y_ref over the simulated samples with lo <= t <= hi
    inside the reference series (linear interpolation of the reference); NaN when none."""
    t_sim, y_sim = np.asarray(t_sim, float), np.asarray(y_sim, float)
    t_ref, y_ref = np.asarray(t_ref, float), np.asarray(y_ref, float)
    keep = (t_sim >= max(lo, t_ref[0])) & (t_sim <= min(hi, t_ref[-1])) & np.isfinite(y_sim)
    if not np.any(keep):
        return math.nan
    ref = np.interp(t_sim[keep], t_ref, y_ref)
    return float(np.mean(np.abs(y_sim[keep] - ref) / np.abs(ref)))


def time_lag(t_sim, y_sim, t_ref, y_ref, t_min: float) -> float:
    """How much later the reference reaches each of its values than the simulation does:
    the mean of t_ref - t_sim(y_ref) over reference points with t_ref >= t_min inside the
    simulated range, with t_sim(y) the first time the running maximum of y_sim reaches y.
    Positive when the simulation leads; NaN when no point qualifies."""
    t_sim, y_sim = np.asarray(t_sim, float), np.asarray(y_sim, float)
    t_ref, y_ref = np.asarray(t_ref, float), np.asarray(y_ref, float)
    ok = np.isfinite(y_sim)
    t_sim, run = t_sim[ok], np.maximum.accumulate(y_sim[ok]) if ok.any() else y_sim[ok]
    keep = (t_ref >= t_min) & (y_ref >= run[0]) & (y_ref <= run[-1]) if run.size else []
    if not np.any(keep):
        return math.nan
    # the running maximum is non-decreasing: interpolate time against it (ties broken by
    # the first sample that reaches a value)
    first = np.concatenate(([True], np.diff(run) > 0))
    reach = np.interp(y_ref[keep], run[first], t_sim[first])
    return float(np.mean(t_ref[keep] - reach))


def damped_cosine(t, mean, amp, gamma, omega, phase):
    return mean + amp * np.exp(-gamma * t) * np.cos(omega * t + phase)


MIN_FIT_POINTS = 8  # five parameters, and at least one period's worth of samples


def no_fit(reason: str) -> dict:
    nan = math.nan
    return {"period": nan, "decay_rate": nan, "omega": nan, "amplitude": nan,
            "initial_amplitude": nan, "residual": nan, "reason": reason}


def frequency_guess(t, y) -> float:
    """The angular frequency of ``y(t)`` read from the data alone: the peak of the
    spectrum of the windowed, zero-padded series (robust to noise, which the crossings of
    the mean are not); NaN when the series does not vary."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    d = y - np.mean(y)
    if len(d) < 3 or not np.any(d):
        return math.nan
    pad = 16 * len(d)
    spectrum = np.abs(np.fft.rfft(d * np.hanning(len(d)), n=pad))
    k = int(np.argmax(spectrum[1:])) + 1
    dt = (t[-1] - t[0]) / (len(t) - 1)
    return float(2 * math.pi * k / (pad * dt))


def fit_damped_cosine(t, y) -> dict:
    """Least-squares fit of y = m + A exp(-gamma t) cos(omega t + phi) with
    ``scipy.optimize.curve_fit``, started from the data (:func:`frequency_guess`), never
    from an expected answer. Returns the period, the decay rate, the amplitude A, the
    fitted initial displacement A cos(phi), and the residual rms(fit - y) / |A|; NaN
    values and a ``reason`` when the series is too short or shows no oscillation."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    if len(t) < MIN_FIT_POINTS:
        return no_fit(f"{len(t)} samples, fewer than the {MIN_FIT_POINTS} a fit needs")
    omega0 = frequency_guess(t, y)
    if not omega0 > 0 or np.ptp(y) == 0:
        return no_fit("the series shows no oscillation")
    mean0 = float(np.mean(y))
    p0 = [mean0, float(y[0] - mean0) or float(np.std(y)), 0.0, omega0, 0.0]
    try:
        popt, _ = curve_fit(damped_cosine, t, y, p0=p0, maxfev=20000)
    except (RuntimeError, ValueError, TypeError) as exc:
        return no_fit(f"the fit did not converge ({type(exc).__name__})")
    mean, amp, gamma, omega, phase = popt
    resid = float(np.sqrt(np.mean((damped_cosine(t, *popt) - y) ** 2)) / (abs(amp) + 1e-300))
    return {"period": float(2 * math.pi / abs(omega)), "decay_rate": float(gamma),
            "omega": float(abs(omega)), "amplitude": float(abs(amp)),
            "initial_amplitude": float(amp * math.cos(phase)), "residual": resid,
            "reason": ""}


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
