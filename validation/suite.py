"""``python -m validation validate``: every case with both SPH schemes at the case
defaults (``--quick``: the same at a coarser CI size), gates checked, results collected
in ``reports/results.json``. Runs whose inputs (parameters and code) have not changed are
reused from ``runs/``. Sweeps, interFoam runs and the HTML report build on this.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from validation.case import CASE_NAMES, get_case
from validation.params import as_dict, build_params
from validation.result import write_json
from validation.runner import default_out_dir, run_sph

ROOT = Path(__file__).resolve().parents[1]
SCHEMES = ("wcsph", "muller")
QUICK_COARSEN = 1.5  # --quick multiplies every case's dx by this


def code_digest() -> str:
    """Hash of the sources a result depends on (the SPH core, the cases, the harness)."""
    h = hashlib.sha1()
    for folder in ("sph", "cases", "validation"):
        for path in sorted((ROOT / folder).rglob("*")):
            if path.suffix in (".py", ".csv"):
                h.update(path.relative_to(ROOT).as_posix().encode())
                h.update(path.read_bytes())
    return h.hexdigest()[:16]


def input_key(case_name: str, scheme: str, params, digest: str) -> str:
    blob = json.dumps([case_name, scheme, as_dict(params), digest], sort_keys=True)
    return hashlib.sha1(blob.encode()).hexdigest()[:16]


def _cached(out: Path, key: str):
    path = out / "result.json"
    if not path.exists():
        return None
    try:
        result = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None
    finished = result.get("status") in ("ok", "diverged", "failed")
    return result if finished and result.get("input_key") == key else None


def validate(quick: bool = False, report_dir: Path = Path("reports")) -> int:
    digest = code_digest()
    runs, failed = [], []
    for name in CASE_NAMES:
        case = get_case(name)
        defaults = case.Params()
        params = build_params(case.Params, {"dx": defaults.dx * QUICK_COARSEN} if quick else {})
        for scheme in SCHEMES:
            out = default_out_dir(name, "sph", scheme, params.dx)
            key = input_key(name, scheme, params, digest)
            result = _cached(out, key)
            state = "reused"
            if result is None:
                result = run_sph(case, scheme, params, out, show_progress=True,
                                 extra={"input_key": key})
                state = "ran"
            runs.append(result)
            print(f"{name:22s} {scheme:7s} {result['status']:9s} {state:6s} "
                  f"{result['wall_s']:7.1f} s")
            failed += [(name, scheme, g) for g in result["gates"] if not g["pass"]]
    summary = {"code": digest, "quick": quick, "runs": len(runs),
               "gates": sum(len(r["gates"]) for r in runs), "gates_failed": len(failed)}
    write_json(Path(report_dir) / "results.json", {"runs": runs, "summary": summary})
    print(f"wrote {Path(report_dir) / 'results.json'}")
    if failed:
        print("\nfailed gates:")
        print(f"  {'case':22s} {'scheme':7s} {'metric':20s} {'value':>10s} {'limit':>8s}")
        for name, scheme, g in failed:
            value = "nan" if g["value"] is None else f"{g['value']:.4g}"
            print(f"  {name:22s} {scheme:7s} {g['metric']:20s} {value:>10s} {g['limit']:8.4g}")
        return 1
    return 0
