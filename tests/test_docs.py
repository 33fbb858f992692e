"""The documentation stays true: docs/configuration.md is what the schemas generate, every
schema field has a description, every relative link of README.md and docs/*.md resolves,
and the README stays a landing page."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from pipeline.core import schema_docs
from pipeline.core.schema_docs import ROOT, fields, missing_descriptions, render, schema_files

DOCS = sorted((ROOT / "docs").glob("*.md"))
PAGES = [ROOT / "README.md", *DOCS]
# [text](target) outside code; images too. Bare URLs and autolinks are not relative links.
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)|<(?:img|a)\s[^>]*(?:src|href)=\"([^\"]+)\"")
FENCE = re.compile(r"^(```|~~~).*?^\1", re.S | re.M)
CODE = re.compile(r"`[^`\n]*`")
# README's CI badge and its link: GitHub resolves ../../actions/ from README.md to the
# repository's Actions pages (so the badge needs no owner/name); there is no such file.
GITHUB_ACTIONS = "../../actions/workflows/"


def test_configuration_md_is_generated_from_the_schemas():
    committed = (ROOT / "docs" / "configuration.md").read_text()
    assert committed == render(), "docs/configuration.md is stale: run python -m pipeline.core.schema_docs"


@pytest.mark.parametrize("schema", [p for _, p in schema_files()], ids=lambda p: p.name)
def test_every_schema_field_has_a_description(schema):
    assert missing_descriptions(schema) == []


def test_a_field_without_a_description_is_caught(tmp_path, monkeypatch):
    schema = tmp_path / "demo.schema.yaml"
    schema.write_text(
        "description: demo\n"
        "type: object\n"
        "$defs:\n"
        "  range: {type: array, items: {type: number}, minItems: 2, maxItems: 2}\n"
        "properties:\n"
        "  a: {type: integer, description: described}\n"
        "  b: {type: integer}\n"
        "  c: {$ref: '#/$defs/range'}\n"
        "  d:\n"
        "    type: array\n"
        "    description: a list\n"
        "    items:\n"
        "      type: object\n"
        "      properties: {e: {type: number}}\n"
        "      allOf:\n"
        "        - if: {properties: {kind: {const: box}}}\n"
        "          then: {properties: {kind: {}, f: {type: string}}}\n")
    assert [m.split(": ", 1)[1] for m in missing_descriptions(schema)] == ["b", "c", "d[].e", "d[][kind=box].f"]
    assert [f.path for f in fields(schema_docs._load(schema))] == ["a", "b", "c", "d", "d[].e", "d[][kind=box].f"]


def test_the_generator_sees_every_schema():
    names = {p.name for _, p in schema_files()}
    assert {p.name for p in (ROOT / "config" / "schema").glob("*.schema.yaml")} <= names
    assert "task.schema.yaml" in names
    # a field per schema at least, so that an empty walk cannot pass the description test
    for _, p in schema_files():
        assert list(fields(schema_docs._load(p))), p


def _links(page: Path) -> list[str]:
    text = CODE.sub("", FENCE.sub("", page.read_text()))
    return [m.group(1) or m.group(2) for m in LINK.finditer(text)]


def _anchors(page: Path) -> set[str]:
    """GitHub's heading anchors: lower case, punctuation dropped, spaces to hyphens."""
    out = set()
    for line in FENCE.sub("", page.read_text()).splitlines():
        if line.startswith("#"):
            title = line.lstrip("#").strip().lower()
            out.add(re.sub(r"[^\w\- ]", "", title).replace(" ", "-"))
    return out


def broken_links(page: Path) -> list[str]:
    """Relative links of ``page`` to a missing file or to a missing heading of a .md file."""
    bad = []
    for target in _links(page):
        if re.match(r"^[a-z]+:", target):          # https:, mailto:
            continue
        if target.startswith(GITHUB_ACTIONS):       # the CI badge: a page of GitHub, not a file
            continue
        path, _, anchor = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        if not dest.exists():
            bad.append(f"{target}: no such file")
        elif anchor and dest.suffix == ".md" and anchor not in _anchors(dest):
            bad.append(f"{target}: no heading #{anchor} in {dest.name}")
    return bad


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_every_relative_link_resolves(page):
    assert broken_links(page) == [], page.name


def test_the_link_check_catches_a_broken_link(tmp_path):
    page = tmp_path / "x.md"
    (tmp_path / "img").mkdir()
    (tmp_path / "img" / "x.png").write_bytes(b"")
    page.write_text("# Top level\n[ok](#top-level) [bad](nowhere.md) [gone](#nowhere) `[code](ignored.md)` "
                    "<img src=\"img/x.png\" width=3>\n```\n[fenced](ignored.md)\n```\n")
    assert _links(page) == ["#top-level", "nowhere.md", "#nowhere", "img/x.png"]
    assert broken_links(page) == ["nowhere.md: no such file", "#nowhere: no heading #nowhere in x.md"]


def test_readme_is_a_landing_page():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert len(lines) <= 150, f"README.md has {len(lines)} lines; move detail to docs/"
    assert DOCS, "docs/*.md missing"
    linked = {Path(t.partition("#")[0]).name for t in _links(ROOT / "README.md")}
    assert {p.name for p in DOCS} <= linked, "every docs page is linked from the README"


def _constant(name: str, *modules: str):
    """A constant of the arm-file readers, wherever the package layout keeps it."""
    import importlib

    for m in modules:
        try:
            mod = importlib.import_module(m)
        except ImportError:
            continue
        if hasattr(mod, name):
            return getattr(mod, name)
    raise AssertionError(f"{name} not found in {modules}")


def test_arm_files_md_names_every_field_the_loader_accepts():
    text = (ROOT / "docs" / "arm-files.md").read_text()
    readers = ("casadi_models.arm_files", "casadi_models.arm")
    fields = set(_constant("TOP_LEVEL", *readers)) | set(_constant("COLUMNS", *readers))
    fields |= {f"dynamics.{k}" for k in _constant("FIELDS", "casadi_models.inertia")}
    fields |= set(_constant("MOTOR_COLUMNS", "casadi_models.inertia"))
    fields |= set(_constant("VIEW_FIELDS", "casadi_models.views", *readers))
    missing = sorted(f for f in fields if f"`{f}`" not in text and f"`{f.split('.')[-1]}`" not in text)
    assert missing == [], f"docs/arm-files.md does not describe {missing}"


def test_task_files_md_names_every_generator_and_target_kind():
    text = (ROOT / "docs" / "task-files.md").read_text()
    schema = schema_docs._load(schema_docs.TASK_SCHEMA)
    defs = schema["$defs"]
    kinds = defs["generator"]["properties"]["kind"]["enum"] + defs["target"]["properties"]["kind"]["enum"]
    assert [k for k in kinds if f"| `{k}` |" not in text] == []


def _null_keys(node, path=""):
    if isinstance(node, dict):
        for k, v in node.items():
            if v is None and k not in ("default", "const"):
                yield f"{path}.{k}"
            yield from _null_keys(v, f"{path}.{k}")
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _null_keys(v, f"{path}[{i}]")


@pytest.mark.parametrize("schema", [p for _, p in schema_files()], ids=lambda p: p.name)
def test_no_description_is_cut_at_a_comma(schema):
    # In a YAML flow mapping {..., description: a, b} the comma ends the description and
    # makes " b" a key without a value: quote such descriptions.
    assert list(_null_keys(schema_docs._load(schema))) == []
