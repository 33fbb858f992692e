"""What every Snakemake start reuses: YAML through libyaml's parser with the strict loader's
checks and messages, and the rule scripts' import lists kept by content in the build cache."""
import pytest
import yaml

from casadi_models import yamlio
from pipeline.core import provenance


def test_the_fast_loader_is_libyamls_where_pyyaml_has_it():
    if not yaml.__with_libyaml__:
        pytest.skip("PyYAML without libyaml: the pure-Python loader is used")
    assert issubclass(yamlio._FastLoader, yaml.CSafeLoader)


@pytest.mark.parametrize("text", [
    "a: 1\nb: [1, 2.5, .nan, ~, true, 2026-12-22]\nc: {d: 'x', e: \"\\u03c3\"}\n",
    "base: &b {x: 1, y: 2}\nmerged:\n  <<: *b\n  y: 3\n",
    "s: |\n  two\n  lines\n",
])
def test_fast_and_strict_loaders_give_the_same_data(text):
    fast = yaml.load(text, Loader=yamlio._FastLoader)
    strict = yaml.load(text, Loader=yamlio._StrictLoader)
    assert repr(fast) == repr(strict)


def test_a_refused_document_reports_the_strict_loaders_message():
    with pytest.raises(yamlio.YamlFileError, match=r"f\.yaml:3:.*duplicate key 'a' \(first given on line 1\)"):
        yamlio.parse_yaml("a: 1\nb: 2\na: 3\n", "f.yaml")
    with pytest.raises(yamlio.YamlFileError) as bad:
        yamlio.parse_yaml("a: [1, 2\nb: 3\n", "g.yaml")
    with pytest.raises(yaml.YAMLError) as strict:
        yaml.load("a: [1, 2\nb: 3\n", Loader=yamlio._StrictLoader)
    assert strict.value.problem in str(bad.value)


def test_import_lists_are_cached_by_content(tmp_path, monkeypatch):
    root = tmp_path / "repo"
    (root / "pipeline").mkdir(parents=True)
    (root / "pipeline" / "__init__.py").write_text("")
    (root / "pipeline" / "a.py").write_text("from pipeline import b\n")
    (root / "pipeline" / "b.py").write_text("import os\n")
    monkeypatch.setenv("AGRI_ARM_BUILD_CACHE", str(tmp_path / "cache"))
    script = root / "pipeline" / "a.py"
    assert provenance._imports(script, root) == {"pipeline", "pipeline.b"}
    entries = list((tmp_path / "cache" / "imports").iterdir())
    assert len(entries) == 1 and entries[0].read_text().split() == ["pipeline", "pipeline.b"]
    provenance._imports_of.cache_clear()
    assert provenance._imports(script, root) == {"pipeline", "pipeline.b"}
    assert provenance._imports_of.cache_info().misses == 0  # read from the cache, not parsed
    script.write_text("import pipeline.b\nfrom . import c\n")  # edited: parsed again
    assert provenance._imports(script, root) == {"pipeline", "pipeline.b", "pipeline.c"}
    assert len(list((tmp_path / "cache" / "imports").iterdir())) == 2
