"""The one strict YAML loader (pipeline.core.yamlio): what safe_load lets through, refused."""
from pathlib import Path

import pytest

from pipeline.core.yamlio import YamlFileError, load_yaml, parse_yaml


def test_nested_duplicate_is_refused_with_both_lines():
    with pytest.raises(YamlFileError) as info:
        parse_yaml("a:\n  b: 1\n  c: 2\n  b: 3\n", "t.yaml")
    e = info.value
    assert (e.path, e.line) == ("t.yaml", 4) and "first given on line 2" in str(e)


def test_same_key_in_different_mappings_and_merge_keys_are_fine():
    data = parse_yaml("base: &b {x: 1, y: 2}\nother:\n  <<: *b\n  x: 5\nlist: [{x: 1}, {x: 2}]\n")
    assert data["other"] == {"x": 5, "y": 2} and data["list"] == [{"x": 1}, {"x": 2}]


def test_non_mapping_allowed_when_asked():
    assert parse_yaml("- 1\n- 2\n", mapping=False) == [1, 2]
    with pytest.raises(YamlFileError, match="top level is a list"):
        parse_yaml("- 1\n")
    with pytest.raises(YamlFileError, match=r"top level is a str"):
        parse_yaml("just words\n")


def test_missing_and_directory(tmp_path):
    with pytest.raises(YamlFileError, match=r"nope.yaml: no such file"):
        load_yaml(tmp_path / "nope.yaml")
    with pytest.raises(YamlFileError, match="is a directory"):
        load_yaml(tmp_path)


def test_tab_indentation_names_the_line(tmp_path):
    f = tmp_path / "tabs.yaml"
    f.write_text("a:\n\tb: 1\n")
    with pytest.raises(YamlFileError) as info:
        load_yaml(f)
    assert info.value.line == 2 and "not valid YAML" in str(info.value)


def test_task_files_use_the_strict_loader(tmp_path):
    from pipeline.toolkit.tasks import TaskFileError, load_task

    text = (Path(__file__).resolve().parents[1] / "config/tasks/sweet_pepper.yaml").read_text()
    key = next(line.split(":")[0] for line in text.splitlines() if line and line[0].isalpha() and ":" in line)
    f = tmp_path / "task.yaml"
    f.write_text(text + f"{key}: again\n")
    with pytest.raises(TaskFileError, match=rf"duplicate key '{key}'"):
        load_task(f)
