"""A study never imports another study (docs/usage.md, layout): shared code lives in pipeline/toolkit."""
from __future__ import annotations

import ast
from pathlib import Path

from pipeline.config import ROOT

PIPELINE = ROOT / "pipeline"


def studies(root: Path = PIPELINE) -> set[str]:
    """Study packages: folders of pipeline/ with a study.py."""
    return {p.parent.name for p in root.glob("*/study.py")}


def cross_study_imports(root: Path = PIPELINE) -> list[str]:
    """'file: imports pipeline.<other study>' for every import of a study from another study."""
    names, bad = studies(root), []
    for study in sorted(names):
        for f in sorted((root / study).rglob("*.py")):
            for node in ast.walk(ast.parse(f.read_text(), str(f))):
                mods = ([a.name for a in node.names] if isinstance(node, ast.Import)
                        else [node.module or ""] if isinstance(node, ast.ImportFrom) and node.level == 0 else [])
                for m in mods:
                    parts = m.split(".")
                    if len(parts) >= 2 and parts[0] == "pipeline" and parts[1] in names and parts[1] != study:
                        bad.append(f"{f.relative_to(root.parent)}: imports {m}")
    return bad


def test_no_study_imports_another_study():
    assert {"tomato_harvest", "baselines", "vine_prune", "apple", "codesign"} <= studies()
    assert cross_study_imports() == []


def test_the_check_catches_a_cross_study_import(tmp_path):
    for s in ("alpha", "beta"):
        (tmp_path / s).mkdir()
        (tmp_path / s / "study.py").write_text("import numpy\n")
    (tmp_path / "beta" / "helper.py").write_text("from pipeline.alpha.study import x\nfrom pipeline.toolkit import reach\n")
    assert cross_study_imports(tmp_path) == [f"{tmp_path.name}/beta/helper.py: imports pipeline.alpha.study"]
