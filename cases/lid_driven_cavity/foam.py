"""interFoam set-up of the lid-driven cavity: one phase (alpha = 1 everywhere) in the
square, no-slip walls, the lid's ``fixedValue`` velocity U written by the case's own
``U.j2`` over the shared one. interFoam is a two-phase solver run here with one phase,
which reduces it to the incompressible Navier-Stokes equations (PIMPLE, second order in
space); with no open boundary its pressure is pinned in the first cell. The centreline
series is sampled from the cell fields written every SAMPLE_EVERY (bilinear, with the
walls' values), the primary vortex from the last one.
"""

from __future__ import annotations

from validation.case import Gate
from validation.foam.read import cell_fields, written_times
from validation.foam.spec import AIR, FoamSpec, Phase

CELLS = (16, 32, 64)  # meshes of make validate, cells across L


def foam_spec(p, cells: int) -> FoamSpec:
    """``cells`` across the side L."""
    from cases.lid_driven_cavity import SAMPLE_EVERY

    every = SAMPLE_EVERY * p.L / p.U
    return FoamSpec(
        case="lid_driven_cavity", lo=(0.0, 0.0), hi=(p.L, p.L), cells=(cells, cells),
        patches=dict(left="wall", right="wall", bottom="wall", top="wall"),
        water=Phase(rho=p.rho0, nu=p.nu), air=AIR, sigma=0.0, g=(0.0, 0.0),
        t_end=p.t_end, write_interval=every, max_co=0.5, max_dt=every, alpha0=1.0,
        momentum_predictor=True, templates=(("U.j2", "0/U"),), context=dict(speed=p.U),
    )


def _sampler(p, frame):
    from cases.lid_driven_cavity.sampling import cell_sampler

    return cell_sampler(frame.xy[:, :2], frame["U"][:, :2], p.L, p.U)


def foam_series(p, spec: FoamSpec, case_dir) -> dict:
    from cases.lid_driven_cavity import ghia
    from cases.lid_driven_cavity.sampling import centreline_values

    ref = ghia.centrelines(p.Re)
    t, y = [], []
    for when in written_times(case_dir):
        frame = cell_fields(case_dir, when)
        u, v = centreline_values(_sampler(p, frame), p.L, ref["u"][0], ref["v"][0])
        t.append(frame.t)
        y.append([*u.tolist(), *v.tolist()])
    return {"centrelines": {"t": t, "y": y}}


def foam_metrics(p, spec: FoamSpec, case_dir, series: dict) -> dict:
    from cases.lid_driven_cavity import score_series, vortex_metrics

    out = score_series(p, series)
    out.update(vortex_metrics(p, _sampler(p, cell_fields(case_dir))))
    return out


def foam_profiles(p, spec: FoamSpec, case_dir) -> dict:
    from cases.lid_driven_cavity import field_profiles

    frame = cell_fields(case_dir)
    return field_profiles(p, _sampler(p, frame), frame.t)


GATES = [
    Gate("profile_error", 0.02,
         "the same 2% of U as SPH: second-order finite volumes resolve the Re = 100 "
         "cavity's boundary layers, the lid's included, by 64 cells"),
    Gate("vortex_error", 0.02, "the same 0.02 L as SPH"),
]
