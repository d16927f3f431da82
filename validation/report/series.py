"""Each case's comparison plots: the probe series of every method against its reference,
in the case's own dimensionless units."""

from __future__ import annotations

import math

import numpy as np

from validation.analytic import (
    drop_decay_rate_2d,
    drop_frequency_2d,
    poiseuille_umax,
    poiseuille_velocity,
)
from validation.case import get_case
from validation.references import load_table, source_of
from validation.report import plots as P


def _dam_break(runs, folder):
    case = get_case("dam_break")
    p = case.Params()
    ref, _ = load_table(case.FRONT_TABLE)
    href, _ = load_table(case.HEIGHT_TABLE)
    return [
        P.series_plot(runs, "front", (ref["T"], ref["Z"], "Martin & Moyce (1952)"),
                      "T = t sqrt(2 g / a)", "front Z = x / a", folder / "dam_break_front.png",
                      math.sqrt(2 * p.g / p.a), 1 / p.a),
        P.series_plot(runs, "height", (href["tau"], href["eta"], "Martin & Moyce (1952)"),
                      "t sqrt(g / a)", "residual height / 2a", folder / "dam_break_height.png",
                      math.sqrt(p.g / p.a), 1 / (2 * p.a)),
    ]


def _impact(runs, folder):
    case = get_case("dam_break_impact")
    p = case.Params()
    ref, _ = load_table(case.TABLE)
    return [P.series_plot(runs, "p1", (ref["t_star"], ref["p_star"], "Lobovsky et al. (2014)"),
                          "t* = t sqrt(g / H)", "p / (rho g H) at P1",
                          folder / "dam_break_impact_p1.png", math.sqrt(p.g / p.H),
                          1 / (p.rho0 * p.g * p.H))]


def _droplet(runs, folder):
    p = get_case("droplet_oscillation").Params()
    t = np.linspace(0, p.t_end, 400)
    w, g = drop_frequency_2d(p.sigma, p.R, p.rho0), drop_decay_rate_2d(p.nu, p.R)
    wd = math.sqrt(w * w - g * g)
    a0 = p.R * (1 + p.eps)
    curve = p.R + (a0 - p.R) * np.exp(-g * t) * np.cos(wd * t)
    return [P.series_plot(runs, "semi_axis", (t, curve, "Lamb (1932), linear, inviscid-limit"),
                          "t", "x semi-axis / R", folder / "droplet_semi_axis.png",
                          1.0, 1 / p.R)]


def _hydrostatic(runs, folder):
    return [P.profile_plot(runs, ["pressure"], lambda name, t, y: 1.0 - y,
                           "p / (rho0 g H)", "y / H", folder / "hydrostatic_pressure.png",
                           transpose=True)]


def _poiseuille(runs, folder):
    p = get_case("poiseuille").Params()
    umax = poiseuille_umax(p.F, p.nu, p.L)
    times = [t for t in get_case("poiseuille").TIMES if t < p.t_end] + [p.t_end]
    names = [f"u_t{t:g}" for t in times]

    def exact(name, t, y):
        return poiseuille_velocity(y * p.L, t, p.F, p.nu, p.L) / umax

    return [P.profile_plot(runs, names, exact, "y / L", "u / u_max (t = "
                           + ", ".join(n[3:] for n in names) + " s)",
                           folder / "poiseuille_profiles.png", vlim=(-0.05, 1.3))]


PLOTS = {"hydrostatic_column": _hydrostatic, "poiseuille": _poiseuille,
         "dam_break": _dam_break, "dam_break_impact": _impact,
         "droplet_oscillation": _droplet}
SOURCES = {
    "dam_break": ["martin_moyce_1952_front_n2-2_table", "martin_moyce_1952_height_n2-2_table"],
    "dam_break_impact": ["lobovsky_2014_h300_p1"],
}


def comparison_plots(name: str, runs: list, folder) -> list:
    return PLOTS[name](runs, folder) if name in PLOTS else []


def sources(name: str) -> list:
    return [source_of(t) for t in SOURCES.get(name, [])]
