"""The compiled-pass cache: each generated pass is written once to a cache folder, keyed
by its source, and compiled by Numba with ``cache=True``, so a second process loads it
from disk."""

from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
from pathlib import Path

from sph.loops.model import Pass
from sph.loops.onesided import generate_source


def cache_dir() -> Path:
    """Where generated passes live: ``$SPH_CACHE_DIR`` or ``~/.cache/sph-suite``."""
    root = os.environ.get("SPH_CACHE_DIR") or os.path.join(
        os.path.expanduser("~"), ".cache", "sph-suite"
    )
    path = Path(root) / "passes"
    path.mkdir(parents=True, exist_ok=True)
    return path


_LOADED: dict[str, object] = {}


def _names(p: Pass, src: str) -> tuple:
    """(digest, module name) of the generated source ``src`` of pass ``p``."""
    digest = hashlib.sha1(src.encode()).hexdigest()[:16]
    return digest, f"sph_pass_{p.name}_{digest}"


def uncached_lines(p: Pass, dim: int, mode: str, periodic=None) -> int:
    """The generated lines of the loop of ``p`` in ``mode`` when Numba has not compiled
    it into the cache yet (its index file is absent), else 0: what a first run compiles."""
    src = generate_source(p, dim, mode, periodic)
    _, modname = _names(p, src)
    if any((cache_dir() / "__pycache__").glob(f"{modname}.*.nbi")):
        return 0
    return src.count("\n")


def compile_pass(p: Pass, dim: int, mode: str = "scan", periodic=None):
    """The compiled ``run`` function of pass ``p`` in ``dim`` dimensions (memoised);
    ``periodic`` as for :func:`generate_source`."""
    src = generate_source(p, dim, mode, periodic)
    digest, modname = _names(p, src)
    if digest in _LOADED:
        return _LOADED[digest]
    run = load_source(modname, src).run
    _LOADED[digest] = run
    return run


def load_source(modname: str, src: str):
    """The module ``modname`` made from the source ``src``, written to the cache folder
    (atomically, only when it differs) and imported from there, so that Numba's
    ``cache=True`` keeps its compiled functions beside it for a later process."""
    path = cache_dir() / f"{modname}.py"
    if not path.exists() or path.read_text() != src:
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(src)
        os.replace(tmp, path)
    spec = importlib.util.spec_from_file_location(modname, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[modname] = module
    spec.loader.exec_module(module)
    return module
