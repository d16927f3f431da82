"""Stability maps on the dam break, at twice the case's dx (a/12.5) and run to its end
time. Müller's method: h / dx against the stiffness k with the adaptive step, and a
fixed step against k at the default h / dx = 3. dfsph: its CFL number on the flow speed
against the constant-density solver's tolerance. The stiffness axis is in units of g H,
H = 2a the column's height; Müller's rule k = (3 U)^2 with U = sqrt(2 g H) is
k = 18 g H."""

from validation.stability import StabilityMap, geom

ACCURACY = ("front_speed_error", 0.10,
            "10% of Martin & Moyce's front speed, the graphics-grade limit of Müller's "
            "dam-break gate")
K_GH = ("k / (g H)", lambda p: p.g * 2 * p.a)
K_AXIS = ("stiffness", tuple(2.0 * 3.0**n for n in range(7)))  # 2 to 1458, with the rule's 18

DFSPH_ACCURACY = ("front_speed_error", 0.10,
                  "10% of Martin & Moyce's front speed: twice the 5% gate of the engineering "
                  "schemes, since the map's runs are at twice the case's dx")

MAPS = (
    StabilityMap("muller_dam_hdx_k", "dam_break", "muller",
                 ("hdx", (1.5, 2.0, 2.5, 3.0, 4.0, 5.0)), K_AXIS,
                 dx_factor=2.0, max_steps=8000, accuracy=ACCURACY, units={"stiffness": K_GH},
                 title="muller, dam break: support h / dx against stiffness k, adaptive "
                       "step"),
    StabilityMap("muller_dam_dt_k", "dam_break", "muller",
                 ("dt", geom(5e-5, 4e-3, 7)), K_AXIS,
                 dx_factor=2.0, max_steps=8000, accuracy=ACCURACY, units={"stiffness": K_GH},
                 title="muller, dam break: fixed dt against stiffness k at h / dx = 3"),
    StabilityMap("dfsph_dam_cfl_tolerance", "dam_break", "dfsph",
                 ("cfl", (0.1, 0.2, 0.4, 0.7, 1.0)), ("density_tolerance", geom(1e-5, 1e-2, 7)),
                 dx_factor=2.0, max_steps=8000, accuracy=DFSPH_ACCURACY,
                 title="dfsph, dam break: CFL number on the flow speed against the density "
                       "tolerance"),
)
