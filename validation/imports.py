"""The project's import graph, read from its sources: every import of a module, at the
top or inside a function, of another module of the project. The reuse key of a run
hashes the harness modules its run goes through (:mod:`validation.reuse`), and a test
checks that the graph of ``sph`` and ``validation`` has no circle."""

from __future__ import annotations

import ast
from pathlib import Path


def module_name(path: Path, root: Path) -> str:
    """The dotted name of the module at ``path`` under ``root``."""
    parts = path.relative_to(root).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules(root: Path, packages) -> dict:
    """{module name: path} of every module of ``packages`` under ``root``."""
    return {module_name(p, root): p for pkg in packages for p in (root / pkg).rglob("*.py")}


_PARSED: dict = {}


def _nodes(path: Path) -> list:
    """The import statements of ``path``, parsed once per version of the file."""
    stat = path.stat()
    key = (str(path), stat.st_mtime_ns, stat.st_size)
    if key not in _PARSED:
        _PARSED[key] = [n for n in ast.walk(ast.parse(path.read_text()))
                        if isinstance(n, ast.Import | ast.ImportFrom)]
    return _PARSED[key]


def imported(path: Path, name: str, known) -> set:
    """The modules of ``known`` that ``path`` (module ``name``) imports anywhere in its
    body: a lazy import is a dependency, and closes a circle, all the same."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = set()
    for node in _nodes(path):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            targets = [base] + [f"{base}.{a.name}" for a in node.names]
        out |= {t for t in targets if t in known and t != name}
    return out


def graph(root: Path, packages, mods: dict | None = None) -> dict:
    """{module: set of the project modules it imports} over ``packages`` (whose
    :func:`modules` map ``mods`` a caller may already hold)."""
    mods = modules(root, packages) if mods is None else mods
    return {name: imported(path, name, mods) for name, path in mods.items()}


def closure(graph_: dict, starts) -> set:
    """The modules of ``graph_`` that ``starts`` reach through their imports, themselves
    included."""
    seen, todo = set(), [s for s in starts if s in graph_]
    while todo:
        name = todo.pop()
        if name not in seen:
            seen.add(name)
            todo += [m for m in graph_[name] if m not in seen]
    return seen


def circles(graph_: dict) -> list:
    """The strongly connected components of more than one module (Tarjan 1972)."""
    index, low, stack, on, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph_[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(graph_):
        if v not in index:
            visit(v)
    return found
