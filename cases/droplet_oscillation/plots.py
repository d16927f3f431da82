"""The drop's page: the x semi-axis of every method against the damped linear
oscillation of Lamb (1932)."""

from __future__ import annotations

import math

import numpy as np

from validation.analytic import drop_decay_rate_2d, drop_frequency_2d
from validation.report import plots as P


def plots(runs: list, folder) -> list:
    from cases.droplet_oscillation import Params

    p = Params()
    t = np.linspace(0, p.t_end, 400)
    w, g = drop_frequency_2d(p.sigma, p.R, p.rho0), drop_decay_rate_2d(p.nu, p.R)
    wd = math.sqrt(w * w - g * g)
    a0 = p.R * (1 + p.eps)
    curve = p.R + (a0 - p.R) * np.exp(-g * t) * np.cos(wd * t)
    return [P.series_plot(runs, "semi_axis", (t, curve, "Lamb (1932), linear, inviscid-limit"),
                          "t", "x semi-axis / R", folder / "droplet_semi_axis.png",
                          1.0, 1 / p.R)]
