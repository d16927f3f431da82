"""A Gerris tank shared by the cases that hold water in one: a closed tank of square boxes
with a water column against its left wall, water under air (the densities and
viscosities of the interFoam set-ups), no-slip walls, and ``OutputLocation`` probes."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from validation.foam.spec import AIR, WATER_NU
from validation.gerris.read import points


@dataclass(frozen=True)
class Tank:
    """A closed tank of ``boxes`` (along x, y) square Gerris boxes of ``side``, with a
    water column (width, height) against its left wall."""

    side: float
    boxes: tuple
    column: tuple
    rho: float
    g: float
    t_end: float
    slip: bool = False  # free-slip walls (Gerris's default boundary) instead of no-slip


def tank_files(name: str, title: str, level: int, tank: Tank, probe_event: str,
               probes: dict) -> list:
    """The tank's ``.gfs`` file and the point lists of its ``OutputLocation`` probes
    ({name: [(x, y)]} in tank coordinates, origin at the tank's lower-left corner), written
    at ``probe_event`` (Gerris's event syntax: "step = 0.01", "start = end")."""
    folder = Path(__file__).parent
    nx, ny = tank.boxes
    ids = [[1 + i + nx * j for i in range(nx)] for j in range(ny)]
    edges = [(ids[j][i], ids[j][i + 1], "right") for j in range(ny) for i in range(nx - 1)]
    edges += [(ids[j][i], ids[j + 1][i], "top") for j in range(ny - 1) for i in range(nx)]
    outer = [[side for side, edge in (("left", i == 0), ("right", i == nx - 1),
                                      ("bottom", j == 0), ("top", j == ny - 1)) if edge]
             for j in range(ny) for i in range(nx)]
    half = 0.5 * tank.side
    context = dict(title=title, length=nx * tank.side, height=ny * tank.side, nx=nx, ny=ny,
                   side=tank.side, half=half, rho=tank.rho, rho_air=AIR.rho,
                   mu=tank.rho * WATER_NU, mu_air=AIR.rho * AIR.nu, g=tank.g,
                   column=tank.column, t_end=tank.t_end, probe_event=probe_event,
                   probes=list(probes), edges=edges, outer=outer, slip=tank.slip)
    files = [(str(folder / "tank.gfs.j2"), f"{name}.gfs", context)]
    for probe, xy in probes.items():
        shifted = [(x - half, y - half) for x, y in xy]
        files.append(points(f"{probe}.points", shifted))
    return files
