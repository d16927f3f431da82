"""The impact case's page: pressure at the P1 sensor of every method against
Lobovsky et al. (2014), in p / (rho g H) against t sqrt(g / H), with the scatter band
of the first peak over the experiment's 100 repetitions (its Table 2: the 2.5% to 97.5%
percentiles at sensor 1) shaded."""

from __future__ import annotations

import math
from pathlib import Path

from validation.references import load_table
from validation.report import plots as P

PEAKS = Path(__file__).with_name("lobovsky_2014_h300_peak_statistics.csv")
MBAR = 100.0  # Pa


def peak_band(p) -> tuple:
    """(low, high, label) of the first peak at sensor 1 in p / (rho g H)."""
    stats, _ = load_table(PEAKS)
    row = list(stats["sensor"]).index(1.0)
    scale = MBAR / (p.rho0 * p.g * p.H)
    return (stats["p2.5_mbar"][row] * scale, stats["p97.5_mbar"][row] * scale,
            "first peak, 2.5-97.5% of 100 runs")


def plots(runs: list, folder) -> list:
    from cases.dam_break_impact import TABLE, Params

    p = Params()
    ref, _ = load_table(TABLE)
    return [P.series_plot(runs, "p1", (ref["t_star"], ref["p_star"], "Lobovsky et al. (2014)"),
                          "t* = t sqrt(g / H)", "p / (rho g H) at P1",
                          folder / "dam_break_impact_p1.png", math.sqrt(p.g / p.H),
                          1 / (p.rho0 * p.g * p.H), band=peak_band(p))]
