"""Writes an interFoam case folder (``system/``, ``constant/``, ``0/``, ``Allrun``) from a
:class:`FoamSpec`. The shared dictionaries live in ``validation/foam/templates``; a case
adds or overrides templates in its own ``cases/<case>/openfoam/`` folder.
"""

from __future__ import annotations

import hashlib
import shutil
from pathlib import Path

import jinja2

from validation.foam.spec import FoamSpec

COMMON = Path(__file__).with_name("templates")
CASES = Path(__file__).resolve().parents[2] / "cases"

# Faces of the one-block mesh, by side (vertex numbering of blockMeshDict.j2).
FACES = {"left": "(0 4 7 3)", "right": "(1 2 6 5)", "bottom": "(0 1 5 4)", "top": "(3 7 6 2)"}

# Boundary conditions of each field, by patch role.
FIELDS = {
    "U": dict(cls="volVectorField", dims="[0 1 -1 0 0 0 0]", internal="(0 0 0)", bc={
        "wall": "        type noSlip;",
        "slip": "        type slip;",
        "atmosphere": "        type pressureInletOutletVelocity;\n        value uniform (0 0 0);",
        "cyclic": "        type cyclic;",
    }),
    "p_rgh": dict(cls="volScalarField", dims="[1 -1 -2 0 0 0 0]", internal="0", bc={
        "wall": "        type fixedFluxPressure;\n        value uniform 0;",
        "slip": "        type fixedFluxPressure;\n        value uniform 0;",
        "atmosphere": "        type totalPressure;\n        p0 uniform 0;",
        "cyclic": "        type cyclic;",
    }),
    "alpha.water": dict(cls="volScalarField", dims="[0 0 0 0 0 0 0]", internal="0", bc={
        "wall": "        type zeroGradient;",
        "slip": "        type zeroGradient;",
        "atmosphere": "        type inletOutlet;\n        inletValue uniform 0;\n"
                      "        value uniform 0;",
        "cyclic": "        type cyclic;",
    }),
}

SYSTEM = ("controlDict", "fvSchemes", "fvSolution", "blockMeshDict", "decomposeParDict")
CONSTANT = ("transportProperties", "g", "hRef", "turbulenceProperties")


def _env(spec: FoamSpec) -> jinja2.Environment:
    folders = [CASES / spec.case / "openfoam", COMMON]
    loaders = [jinja2.FileSystemLoader(str(f)) for f in folders]
    return jinja2.Environment(loader=jinja2.ChoiceLoader(loaders), trim_blocks=True,
                              lstrip_blocks=True, undefined=jinja2.StrictUndefined,
                              keep_trailing_newline=True)


def render_case(spec: FoamSpec, nprocs: int = 1) -> dict:
    """All files of the case as {relative path: text}."""
    env = _env(spec)
    ctx = dict(spec=spec, nprocs=nprocs, faces=FACES, **spec.context)
    ctx["functions"] = _maybe(env, "functions.j2", ctx)
    files = {f"system/{n}": env.get_template(f"{n}.j2").render(ctx) for n in SYSTEM}
    files.update({f"constant/{n}": env.get_template(f"{n}.j2").render(ctx) for n in CONSTANT})
    for name, fld in FIELDS.items():
        fld = dict(fld, name=name)
        if name == "alpha.water":
            fld["internal"] = f"{spec.alpha0:g}"
        files[f"0/{name}"] = env.get_template("field.j2").render(dict(ctx, field=fld))
    for src, dst in spec.templates:
        files[dst] = env.get_template(src).render(ctx)
    files["Allrun"] = env.get_template("Allrun.j2").render(ctx)
    files["case.foam"] = ""
    return files


def _maybe(env, name, ctx) -> str:
    try:
        return env.get_template(name).render(ctx)
    except jinja2.TemplateNotFound:
        return ""


def case_key(files: dict, foam_version: str) -> str:
    """Hash of the generated case files and the OpenFOAM version."""
    h = hashlib.sha1(foam_version.encode())
    for path in sorted(files):
        h.update(path.encode())
        h.update(files[path].encode())
    return h.hexdigest()[:16]


def write_case(files: dict, folder: Path) -> Path:
    """A fresh case folder holding exactly ``files``."""
    folder = Path(folder)
    if folder.exists():
        shutil.rmtree(folder)
    for rel, text in files.items():
        path = folder / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    (folder / "Allrun").chmod(0o755)
    return folder
