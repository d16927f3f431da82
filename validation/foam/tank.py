"""An interFoam tank shared by the cases that hold water in one: open at the top, a water
column against its left wall set by ``setFields``, water under air."""

from __future__ import annotations

from validation.foam.spec import AIR, WATER_NU, FoamSpec, Phase


def tank_spec(case: str, p_rho0: float, g: float, length: float, height: float,
              column: tuple, h: float, t_end: float, probe_dt: float,
              functions: dict, walls: str = "wall") -> FoamSpec:
    """An open tank [0, length] x [0, height] with a water column against the left wall;
    ``walls`` is the walls' role: "wall" (no-slip) or "slip" (free-slip)."""
    return FoamSpec(
        case=case, lo=(0.0, 0.0), hi=(length, height),
        cells=(round(length / h), round(height / h)),
        patches=dict(left=walls, right=walls, bottom=walls, top="atmosphere"),
        water=Phase(rho=p_rho0, nu=WATER_NU), air=AIR, sigma=0.0, g=(0.0, -g),
        t_end=t_end, write_interval=t_end / 40, max_co=0.5, max_dt=probe_dt,
        init="setFields", templates=(("setFieldsDict.j2", "system/setFieldsDict"),),
        context=dict(column=column, probe_dt=probe_dt, **functions),
    )
