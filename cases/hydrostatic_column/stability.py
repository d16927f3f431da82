"""Stability maps of the hydrostatic column, at twice the case's dx, stopped 0.1 s after
the damping ends: wcsph's acoustic CFL coefficient against c0 / U, and, for Müller's
method, h / dx against the stiffness k and a fixed step against k at its default h / dx;
for dfsph, its CFL number on the flow speed against the constant-density solver's
tolerance. The stiffness axis is in units of g H, the hydrostatic pressure head per unit density;
Müller's rule k = (3 U)^2 with U = sqrt(g H) is k = 9 g H."""

from validation.stability import StabilityMap, geom

ACCURACY = ("pressure_l2", 0.03,
            "3% of rho0 g H: three times the full-size gate, since the map's runs are at "
            "twice the case's dx and stop 0.1 s after the damping ends")
K_GH = ("k / (g H)", lambda p: p.g * p.H)
K_AXIS = ("stiffness", tuple(3.0**n for n in range(7)))  # 1 to 729, the rule's 9 among them
CFL_AXIS = ("cfl", (0.1, 0.2, 0.4, 0.7, 1.0))  # the allowed (0, 1], the default 0.4 among them
TOLERANCE_AXIS = ("density_tolerance", geom(1e-5, 1e-2, 7))  # 0.001% to 1%, default 0.01%

MAPS = (
    StabilityMap("wcsph_cfl_c0", "hydrostatic_column", "wcsph",
                 ("cfl", geom(0.1, 3.2, 8)), ("c0_factor", geom(2.5, 40.0, 8)),
                 dx_factor=2.0, t_end=0.6, max_steps=4000, accuracy=ACCURACY,
                 title="wcsph, hydrostatic column: CFL coefficient against c0 / U"),
    StabilityMap("muller_hdx_k", "hydrostatic_column", "muller",
                 ("hdx", (1.5, 2.0, 2.5, 3.0, 4.0, 5.0)), K_AXIS,
                 dx_factor=2.0, t_end=0.6, max_steps=4000, accuracy=ACCURACY,
                 units={"stiffness": K_GH},
                 title="muller, hydrostatic column: support h / dx against stiffness k, "
                       "adaptive step"),
    StabilityMap("muller_dt_k", "hydrostatic_column", "muller",
                 ("dt", geom(5e-4, 0.04, 7)), K_AXIS,
                 dx_factor=2.0, t_end=0.6, max_steps=4000, accuracy=ACCURACY,
                 units={"stiffness": K_GH},
                 title="muller, hydrostatic column: fixed dt against stiffness k at "
                       "h / dx = 3"),
    StabilityMap("dfsph_cfl_tolerance", "hydrostatic_column", "dfsph", CFL_AXIS,
                 TOLERANCE_AXIS, dx_factor=2.0, t_end=0.6, max_steps=4000,
                 accuracy=ACCURACY,
                 title="dfsph, hydrostatic column: CFL number on the flow speed against "
                       "the density tolerance"),
)
