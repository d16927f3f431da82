"""The impact case's page: pressure at the P1 sensor of every method against
Lobovsky et al. (2014), in p / (rho g H) against t sqrt(g / H)."""

from __future__ import annotations

import math

from validation.references import load_table
from validation.report import plots as P


def plots(runs: list, folder) -> list:
    from cases.dam_break_impact import TABLE, Params

    p = Params()
    ref, _ = load_table(TABLE)
    return [P.series_plot(runs, "p1", (ref["t_star"], ref["p_star"], "Lobovsky et al. (2014)"),
                          "t* = t sqrt(g / H)", "p / (rho g H) at P1",
                          folder / "dam_break_impact_p1.png", math.sqrt(p.g / p.H),
                          1 / (p.rho0 * p.g * p.H))]
