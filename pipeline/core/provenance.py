"""Code provenance of rule scripts: a digest of every project module a script uses.

Snakemake reruns a job when its script file changes, but the logic lives in the
``pipeline`` and ``casadi_models`` packages that the short adapter scripts import. The
Snakefile gives every script rule a ``source_digest`` param computed here, so that a
change to any project module the script imports (directly or through other project
modules) reruns the job, and a change elsewhere does not. A module's compiled companion
(``<module>.c``, ``.cpp`` or ``.h`` beside ``<module>.py``, e.g. ``toolkit/ompl_native.cpp``)
counts as part of the module.
"""
from __future__ import annotations

import ast
import hashlib
import os
from functools import lru_cache
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("pipeline", "casadi_models")
COMPANIONS = (".c", ".cpp", ".h")


@lru_cache(maxsize=8192)
def _module_file(name: str, root: Path) -> Path | None:
    """The source file of a project module name, or None if it is not a project module."""
    if name.split(".")[0] not in PACKAGES:
        return None
    base = root.joinpath(*name.split("."))
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _imports(path: Path, root: Path) -> set[str]:
    """Project modules imported by one file (absolute and relative imports).

    Parsed once per file content: the closures of the ~50 rule scripts share most of
    their modules, and the Snakefile computes all of them on every Snakemake start (every
    job on a cluster, every dry run): the parsed list is kept in the build cache
    (``<build cache>/imports/<digest of path and content>``), so a start parses only the files
    changed since (190 files: 1.5 s of a 5 s start before)."""
    text = path.read_bytes()
    digest = hashlib.sha256(str(path.relative_to(root)).encode() + b"\0" + text).hexdigest()[:32]
    cached = _imports_dir() / digest
    try:
        return set(cached.read_text().split())
    except OSError:
        pass
    names = _imports_of(path, root, text)
    try:  # written atomically: concurrent jobs may fill the same entry
        cached.parent.mkdir(parents=True, exist_ok=True)
        tmp = cached.with_name(f".{digest}.{os.getpid()}")
        tmp.write_text("\n".join(sorted(names)) + "\n")
        os.replace(tmp, cached)
    except OSError:
        pass  # a read-only cache: parsed again next time
    return set(names)


def _imports_dir() -> Path:
    from casadi_models.codegen import default_cache_dir

    return default_cache_dir() / "imports"


@lru_cache(maxsize=4096)
def _imports_of(path: Path, root: Path, text: bytes) -> frozenset[str]:
    tree = ast.parse(text, filename=str(path))
    # The package a relative import starts from: the file's folder, for modules and __init__ alike.
    package = list(path.relative_to(root).parts[:-1])
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = package[: len(package) - node.level + 1]
                mod = ".".join(anchor + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            names.add(mod)
            names.update(f"{mod}.{a.name}" for a in node.names)  # "from pkg import module"
    return frozenset(n for n in names if n.split(".")[0] in PACKAGES)


def module_closure(script: str | Path, root: Path = ROOT) -> list[Path]:
    """Every project source file ``script`` depends on, itself included, sorted."""
    script = Path(script).resolve()
    seen: set[Path] = set()
    todo = [script]
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen.add(f)
        for name in _imports(f, root) if f.is_relative_to(root) else set():
            parts = name.split(".")
            # Importing pkg.sub.mod also runs pkg/__init__.py and pkg/sub/__init__.py.
            for k in range(1, len(parts) + 1):
                dep = _module_file(".".join(parts[:k]), root)
                if dep is not None and dep not in seen:
                    todo.append(dep)
    companions = {f.with_suffix(s) for f in seen for s in COMPANIONS if f.suffix == ".py"}
    return sorted(seen | {f for f in companions if f.is_file()})


@lru_cache(maxsize=None)
def source_digest(script: str | Path, root: Path = ROOT) -> str:
    """SHA-256 (first 16 hex digits) over the paths and contents of ``module_closure``."""
    h = hashlib.sha256()
    for f in module_closure(script, root):
        h.update(str(f.relative_to(root) if f.is_relative_to(root) else f).encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]
