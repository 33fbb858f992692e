"""Code provenance: a rule's digest follows every project module its script imports."""
from pathlib import Path

from pipeline.core.provenance import ROOT, module_closure, source_digest

digest = source_digest.__wrapped__  # uncached, so a test can edit files between calls


def _tree(root: Path) -> Path:
    files = {
        "pipeline/__init__.py": "",
        "pipeline/study/__init__.py": "",
        "pipeline/study/core.py": "from . import helper\nimport numpy\n",
        "pipeline/study/helper.py": "X = 1\n",
        "pipeline/other.py": "Y = 2\n",
        "casadi_models/__init__.py": "",
        "casadi_models/kin.py": "Z = 3\n",
        "pipeline/scripts/run.py": "from pipeline.study import core\nfrom casadi_models.kin import Z\n",
    }
    for rel, text in files.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(text)
    return root / "pipeline/scripts/run.py"


def test_closure_follows_relative_and_absolute_imports(tmp_path):
    script = _tree(tmp_path)
    names = {str(p.relative_to(tmp_path)) for p in module_closure(script, tmp_path)}
    assert names == {"pipeline/scripts/run.py", "pipeline/__init__.py", "pipeline/study/__init__.py",
                     "pipeline/study/core.py", "pipeline/study/helper.py", "casadi_models/__init__.py",
                     "casadi_models/kin.py"}


def test_digest_changes_with_a_transitive_module_only(tmp_path):
    script = _tree(tmp_path)
    before = digest(script, tmp_path)
    (tmp_path / "pipeline/other.py").write_text("Y = 3\n")  # not imported by the script
    assert digest(script, tmp_path) == before
    (tmp_path / "pipeline/study/helper.py").write_text("X = 2\n")  # imported through core
    assert digest(script, tmp_path) != before


def test_compiled_companion_source_is_part_of_its_module(tmp_path):
    script = _tree(tmp_path)
    before = digest(script, tmp_path)
    (tmp_path / "pipeline/study/helper.cpp").write_text("int f() { return 1; }\n")
    names = {str(p.relative_to(tmp_path)) for p in module_closure(script, tmp_path)}
    assert "pipeline/study/helper.cpp" in names and digest(script, tmp_path) != before
    assert ROOT / "pipeline/toolkit/ompl_native.cpp" in module_closure(ROOT / "pipeline/scripts/vine_prune_planning.py")


def test_every_rule_script_of_the_workflow_has_a_digest():
    scripts = sorted((ROOT / "pipeline/scripts").glob("*.py"))
    assert scripts
    for s in scripts:
        assert len(source_digest(s)) == 16
        assert s.resolve() in module_closure(s)
