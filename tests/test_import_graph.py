"""The floors of the code and the import graph between them.

Every import is read from the source (also imports inside functions), resolved to a
project module, and checked against the floors:

    casadi_models                      floor 1: the symbolic layer; imports no pipeline module
    pipeline.core                      floor 1b: config schema, YAML, JSON io, logs, summary, plotting
    pipeline.toolkit                   floor 2: what two studies need (tasks, reach, motions, ...)
    pipeline.<study>, arms, ik, fmu    floor 3: one package per study or step; none imports another
    pipeline.reporting                 floor 4: reads summaries and figures (core only)
    pipeline.workflow                  floor 5: the pre-check the Snakefile and bin/run call
    pipeline.scripts                   rule adapters: may import anything; nothing imports them

No module sits at pipeline/'s top level but __init__.py, and the module graph has no circle.
"""
from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

from pipeline.core.config import ROOT

PIPELINE = ROOT / "pipeline"
STUDIES = {"apple_pick", "tomato_harvest", "tomato_prune", "vine_prune", "codesign", "baselines"}
STEPS = {"arms", "ik", "fmu"}  # floor 3 beside the studies
ALLOWED = {  # floor -> floors it may import (besides itself)
    "casadi_models": set(),
    "pipeline.core": {"casadi_models"},
    "pipeline.toolkit": {"casadi_models", "pipeline.core"},
    **{f"pipeline.{s}": {"casadi_models", "pipeline.core", "pipeline.toolkit"} for s in STUDIES | STEPS},
    "pipeline.reporting": {"pipeline.core"},
    "pipeline.workflow": {"casadi_models", "pipeline.core", "pipeline.toolkit",
                          *(f"pipeline.{s}" for s in STUDIES | STEPS)},
}


def _module_name(f: Path, root: Path) -> str:
    parts = list(f.relative_to(root).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules(root: Path = ROOT) -> dict[str, Path]:
    """Dotted name -> file of every module of casadi_models and pipeline (scripts aside)."""
    out = {}
    for top in ("casadi_models", "pipeline"):
        for f in (root / top).rglob("*.py"):
            if "scripts" not in f.relative_to(root).parts:
                out[_module_name(f, root)] = f
    return out


def imports(name: str, f: Path, known: dict[str, Path]) -> set[str]:
    """Project modules that module ``name`` (file ``f``) imports, anywhere in its body."""
    package = name if f.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(f.read_text(), str(f))):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[:len(parts) - node.level + 1] + ([node.module] if node.module else []))
            found |= {f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names}
    resolved = set()
    for m in found:
        while m and m not in known:
            m = m.rpartition(".")[0]
        if m and m != name:
            resolved.add(m)
    return resolved


def floor(module: str) -> str:
    parts = module.split(".")
    return parts[0] if parts[0] == "casadi_models" else ".".join(parts[:2])


def graph(root: Path = ROOT) -> dict[str, set[str]]:
    known = modules(root)
    return {n: imports(n, f, known) for n, f in known.items()}


def floor_violations(g: dict[str, set[str]]) -> list[str]:
    bad = []
    for a, targets in sorted(g.items()):
        fa = floor(a)
        for b in sorted(targets):
            fb = floor(b)
            if fb != fa and fb not in ALLOWED.get(fa, set()):
                bad.append(f"{a} imports {b} ({fa} may import only {sorted(ALLOWED.get(fa, set()))})")
    return bad


def cycles(g: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v); on.add(v)
        for w in g.get(v, ()):
            if w not in index:
                visit(w); low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop(); on.discard(w); comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(g):
        if v not in index:
            visit(v)
    return out


def test_every_floor_is_known_and_nothing_loose_at_the_top():
    g = graph()
    assert {floor(m) for m in g} - {"pipeline"} <= set(ALLOWED)
    loose = sorted(p.name for p in PIPELINE.glob("*.py") if p.name != "__init__.py")
    assert loose == []


def test_imports_respect_the_floors():
    assert floor_violations(graph()) == []


def test_no_import_circle():
    assert cycles(graph()) == []


def test_nothing_imports_the_adapters():
    known = modules()
    assert not [n for n, f in known.items() if any(m.startswith("pipeline.scripts") for m in imports(n, f, known))]


def test_the_checks_catch_a_cross_study_import_and_a_circle(tmp_path):
    for pkg in ("casadi_models", "pipeline", "pipeline/toolkit", "pipeline/tomato_harvest", "pipeline/vine_prune"):
        (tmp_path / pkg).mkdir(parents=True, exist_ok=True)
        (tmp_path / pkg / "__init__.py").write_text("")
    (tmp_path / "pipeline/vine_prune/helper.py").write_text(
        "from pipeline.tomato_harvest.study import x\nfrom pipeline.toolkit import reach\n")
    (tmp_path / "pipeline/tomato_harvest/study.py").write_text("def f():\n    from . import other\n")
    (tmp_path / "pipeline/tomato_harvest/other.py").write_text("from .study import f\n")
    g = graph(tmp_path)
    assert floor_violations(g) == [
        "pipeline.vine_prune.helper imports pipeline.tomato_harvest.study (pipeline.vine_prune may import only "
        "['casadi_models', 'pipeline.core', 'pipeline.toolkit'])"]
    assert cycles(g) == [["pipeline.tomato_harvest.other", "pipeline.tomato_harvest.study"]]
