"""The drop's scorer cannot be fooled: its fit starts from the data, and the gates fail
on a still series and on noise, while a damped cosine gives back its own period."""

import math

import numpy as np
import pytest

from validation import metrics as M
from validation.case import check_gates, get_case

pytestmark = pytest.mark.unit
CASE = get_case("droplet_oscillation")
P = CASE.Params()
T = np.linspace(0.0, P.t_end, 200)


def _gates(series):
    out = CASE.score(P, T, series, 0.0)
    return out, check_gates(CASE.GATES, out, "wcsph")


def _mode():
    from cases.droplet_oscillation.analytic import drop_normal_mode_2d

    return drop_normal_mode_2d(P.sigma, P.R, P.rho0, P.nu)


@pytest.mark.parametrize("period", (2.2, 0.7))  # 14% and 73% off Lamb's 2.565
def test_a_damped_cosine_gives_back_its_period_and_amplitude(period):
    gamma, amp = -_mode().real, P.eps * P.R
    y = P.R + amp * np.exp(-gamma * T) * np.cos(2 * math.pi / period * T)
    fit = M.fit_damped_cosine(T, y)
    assert fit["period"] == pytest.approx(period, rel=1e-6)
    assert fit["decay_rate"] == pytest.approx(gamma, rel=1e-5)
    assert fit["initial_amplitude"] == pytest.approx(amp, rel=1e-6)
    out, gates = _gates(y)
    assert out["period_error"] == pytest.approx(abs(period - out["period_ref"]) /
                                                out["period_ref"], rel=1e-5)
    assert [g["metric"] for g in gates if not g["pass"]] == ["period_error"]


def test_the_frequency_guess_does_not_need_the_answer():
    y = np.cos(3.7 * T + 0.4)
    assert M.frequency_guess(T, y) == pytest.approx(3.7, rel=0.02)
    noisy = np.cos(3.7 * T) + np.random.default_rng(4).standard_normal(T.size)
    assert M.frequency_guess(T, noisy) == pytest.approx(3.7, rel=0.05)
    assert math.isnan(M.frequency_guess(T, np.ones_like(T)))


@pytest.mark.parametrize("series", [
    np.full_like(T, P.R),  # perfectly still
    P.R + 1e-9 * np.random.default_rng(1).standard_normal(T.size),  # still, with round-off
    P.R + P.eps * P.R * np.random.default_rng(2).standard_normal(T.size),  # pure noise
])
def test_still_and_noisy_series_fail_the_drop_gates(series):
    out, gates = _gates(series)
    assert not all(g["pass"] for g in gates), out
    # a fit started from the expected period stays there when the data hold none
    assert not out["period_error"] < 0.01, out


def test_too_short_a_series_gives_nan_with_a_reason_not_a_crash():
    out = CASE.score(P, T[:4], np.full(4, P.R), 0.0)
    assert math.isnan(out["period_error"])
    assert "fewer than" in out.reasons["period_error"]


def _lamb(amp, t=T, viscosity=1.0):
    """The case's viscous normal mode with initial displacement ``amp``, its decay rate
    times ``viscosity``."""
    s = _mode()
    return P.R + amp * np.exp(viscosity * s.real * t) * np.cos(s.imag * t)


@pytest.mark.parametrize("viscosity", (0.0, 10.0))
def test_a_drop_without_damping_or_with_ten_times_it_fails_on_the_decay(viscosity):
    out, gates = _gates(_lamb(P.eps * P.R, viscosity=viscosity))
    assert [g["metric"] for g in gates if not g["pass"]] == ["decay_error"], out
    assert _gates(_lamb(P.eps * P.R))[0]["decay_error"] < 1e-3


def test_the_normal_mode_tends_to_lamb_and_to_the_plane_wave():
    """Lamb's irrotational rate as nu -> 0, with a correction of order (nu / omega R^2)^(1/2);
    a mode of short wavelength (n = R = 60) damps as a plane capillary wave of k = 1."""
    import cmath

    from cases.droplet_oscillation.analytic import drop_decay_rate_2d, drop_normal_mode_2d

    rates = {nu: -drop_normal_mode_2d(1.0, 1.0, 1.0, nu).real for nu in (1e-6, 1e-4, 1e-2)}
    assert rates[1e-6] == pytest.approx(drop_decay_rate_2d(1e-6, 1.0), rel=1e-3)
    shortfall = {nu: 1 - g / drop_decay_rate_2d(nu, 1.0) for nu, g in rates.items()}
    assert shortfall[1e-2] / shortfall[1e-4] == pytest.approx(10.0, rel=0.1)
    nu = 0.05  # plane wave: (s + 2 nu k^2)^2 + sigma k^3 / rho = 4 nu^2 k^3 (k^2 + s / nu)^(1/2)
    s = drop_normal_mode_2d(1.0, 60.0, 1.0, nu, mode=60)
    plane = (s + 2 * nu) ** 2 + 1.0 - 4 * nu * nu * cmath.sqrt(1 + s / nu)
    assert abs(plane) < 0.01 and s.real == pytest.approx(-0.0838, rel=0.03)


def test_the_right_period_at_a_tiny_amplitude_fails_on_the_amplitude():
    out, gates = _gates(_lamb(1e-3 * P.eps * P.R))
    assert [g["metric"] for g in gates if not g["pass"]] == ["amplitude_error"], out


def test_the_right_oscillation_buried_in_noise_fails_on_the_residual():
    noise = 0.5 * P.eps * P.R * np.random.default_rng(5).standard_normal(T.size)
    out, gates = _gates(_lamb(P.eps * P.R) + noise)
    assert [g["metric"] for g in gates if not g["pass"]] == ["fit_residual"], out


def test_the_laplace_jump_is_read_away_from_the_interface():
    rng = np.random.default_rng(0)
    xy = rng.uniform(-2.5, 2.5, (4000, 2))
    r = np.hypot(xy[:, 0], xy[:, 1])
    # sigma / R inside, 0.1 outside, and a spike on the interface that must not count
    p = np.where(r < 1.0, 1.0, 0.1) + np.where(np.abs(r - 1.0) < 0.1, 50.0, 0.0)
    assert CASE.pressure_jump(p, np.ones_like(p), r, 1.0) == pytest.approx(0.9)
    assert CASE.pressure_jump(p[r < 1.2], np.ones(np.sum(r < 1.2)), r[r < 1.2], 1.0) == \
        pytest.approx(1.0)  # nothing outside: a drop in vacuum
    out = CASE.static_metrics(P, 0.9 * P.sigma / P.R, 0.5)
    assert out["laplace_jump_error"] == pytest.approx(0.1)
    assert out["spurious_speed"] == pytest.approx(0.5 * P.rho0 * P.nu / P.sigma)
