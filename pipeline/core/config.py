"""Workflow configuration: validation with errors that name the file and field.

The Snakefile calls :func:`pipeline.workflow.precheck.check_config` before any job is
scheduled; this module holds what it is built from. The schema is
``config/schema/config.schema.yaml`` (top-level fields) plus one file per section,
``config/schema/<section>.schema.yaml``: a step adds its section by adding its schema
file, nothing else. Unknown top-level sections are errors. Defaults are filled, and
what a plain JSON schema cannot check is checked too: an integer field refuses 8.0; a
range-valued field (``x-range`` in its schema) must be ordered and within its bounds;
NaN and infinity are refused; every arm file named in the config loads. Config files are
read with the strict loader (:mod:`pipeline.core.yamlio`): a repeated key is an error.
"""
from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any, Iterable

import jsonschema
from jsonschema import Draft202012Validator, validators
from referencing import Registry, Resource
from referencing.jsonschema import DRAFT202012

from pipeline.core.yamlio import YamlFileError, load_yaml

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = ROOT / "config" / "schema" / "config.schema.yaml"


class ConfigError(ValueError):
    """Invalid workflow configuration; the message names the file(s) and the field."""


# Integers are integers: jsonschema counts 8.0 as an integer, but a job given 8.0 where it
# expects a count fails inside numpy or range() long after validation.
_TYPES = Draft202012Validator.TYPE_CHECKER.redefine(
    "integer", lambda _checker, x: isinstance(x, int) and not isinstance(x, bool))

# Range-valued fields ([lo, hi]) carry the annotation ``x-range`` in their schema:
#   x-range: {}                    lo <= hi
#   x-range: {exclusiveMinimum: 0} lo <= hi and both > 0 (also minimum, maximum, exclusiveMaximum)
#   x-range: {strict: true}        lo < hi
#   x-range: false                 two numbers that are not a range (a point, a design)
# tests/test_config.py checks that every two-number array field of every schema has one.
_BOUND_TESTS = {"minimum": (">=", lambda v, b: v >= b), "exclusiveMinimum": (">", lambda v, b: v > b),
                "maximum": ("<=", lambda v, b: v <= b), "exclusiveMaximum": ("<", lambda v, b: v < b)}


def _x_range(validator, spec, instance, schema):
    if spec is False or not isinstance(instance, list) or len(instance) != 2 \
            or not all(validator.is_type(v, "number") for v in instance):
        return  # the shape is the type/items keywords' job
    lo, hi = instance
    if lo > hi or (spec.get("strict") and lo == hi):
        yield jsonschema.ValidationError(
            f"{instance} is not an ordered range [lo, hi]: lower bound {lo} {'>' if lo > hi else '='} upper bound {hi}")
    for key, (word, ok) in _BOUND_TESTS.items():
        if key in spec:
            for name, v in (("lower", lo), ("upper", hi)):
                if not ok(v, spec[key]):
                    yield jsonschema.ValidationError(
                        f"{instance}: {name} bound {v} must be {word} {spec[key]}")


def range_description(spec: dict | bool) -> str:
    """What an ``x-range`` annotation allows, in words (for error messages)."""
    if spec is False:
        return ""
    words = ["lo < hi" if spec.get("strict") else "lo <= hi"]
    words += [f"both {word} {spec[k]}" for k, (word, _) in _BOUND_TESTS.items() if k in spec]
    return "[lo, hi] with " + ", ".join(words)


def _with_defaults(cls):
    # Fill "default" values while validating (the jsonschema FAQ recipe).
    validate_properties = cls.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for name, sub in properties.items():
                sub = _resolve(validator, sub)
                if "default" in sub and name not in instance:
                    instance[name] = copy.deepcopy(sub["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return validators.extend(cls, {"properties": set_defaults, "x-range": _x_range}, type_checker=_TYPES)


def _resolve(validator, sub: dict) -> dict:
    if "$ref" in sub:
        return validator._resolver.lookup(sub["$ref"]).contents
    return sub


def _registry(schema_path: Path) -> Registry:
    # Section schemas are referenced by file name, relative to the main schema.
    # Their "$schema" key is dropped: jsonschema would otherwise validate a referenced
    # resource with the plain class of that dialect and skip our default filling.
    resources = []
    for f in schema_path.parent.glob("*.schema.yaml"):
        contents = load_yaml(f)
        contents.pop("$schema", None)
        resources.append((f.name, Resource.from_contents(contents, default_specification=DRAFT202012)))
    return Registry().with_resources(resources)


def _field(error: jsonschema.ValidationError) -> str:
    # list items as [i], as the cross-field checks write them: codesign.cases[0].optimiser.pc
    path = ""
    for p in error.absolute_path:
        path += f"[{p}]" if isinstance(p, int) else (f".{p}" if path else str(p))
    if error.validator == "required":
        missing = error.message.split("'")[1] if "'" in error.message else "?"
        path = f"{path}.{missing}" if path else missing
    if error.validator == "additionalProperties" and "'" in error.message:
        extra = error.message.split("'")[1]
        path = f"{path}.{extra}" if path else extra
    return path or "<top level>"


def _allowed(error: jsonschema.ValidationError) -> str:
    s = error.schema if isinstance(error.schema, dict) else {}
    parts = []
    for key, word in (("minimum", ">="), ("exclusiveMinimum", ">"), ("maximum", "<="),
                      ("exclusiveMaximum", "<")):
        if key in s:
            parts.append(f"{word} {s[key]}")
    if "enum" in s:
        parts.append(f"one of {s['enum']}")
    if "type" in s:
        parts.append(f"type {s['type']}")
    if error.validator == "pattern":
        parts.append(f"matching {s['pattern']}" + (f": {' '.join(str(s['description']).split())}"
                                                   if "description" in s else ""))
    if error.validator == "type" and s.get("type") == "integer" and isinstance(error.instance, float):
        parts.append(f"write {error.instance:.0f}, not {error.instance!r}" if error.instance.is_integer()
                     else "a whole number")
    if error.validator == "x-range":
        parts.append(range_description(s["x-range"]))
    if error.validator == "additionalProperties" and "properties" in s:
        parts.append(f"known fields {sorted(s['properties'])}")
    return f" (allowed: {', '.join(parts)})" if parts else ""


def section_schemas(schema_path: Path = SCHEMA) -> dict[str, Path]:
    """Section name -> schema file, for every ``<section>.schema.yaml`` beside the main one."""
    return {f.name[: -len(".schema.yaml")]: f for f in sorted(schema_path.parent.glob("*.schema.yaml"))
            if f != schema_path}


def full_schema(schema_path: Path = SCHEMA) -> dict:
    """The main schema with one ``$ref`` property per section file; unknown sections refused."""
    schema = load_yaml(schema_path)
    props = schema.setdefault("properties", {})
    for name, f in section_schemas(schema_path).items():
        props[name] = {"$ref": f.name}
    schema["additionalProperties"] = False
    return schema


def number_pair_fields(schema_path: Path = SCHEMA) -> Iterable[tuple[str, dict, dict]]:
    """(section.field, field schema, resolved schema) of every two-number array field.

    Each of them must say whether it is a range (``x-range``, see above); the test suite
    walks this list so that a new range field cannot slip in unannotated.
    """
    for name, f in section_schemas(schema_path).items():
        schema = load_yaml(f)
        yield from _pairs(schema, schema, name)


def _pairs(node: Any, root: dict, path: str) -> Iterable[tuple[str, dict, dict]]:
    if not isinstance(node, dict):
        return
    resolved = dict(node)
    if isinstance(node.get("$ref"), str) and node["$ref"].startswith("#/"):
        target = root
        for part in node["$ref"][2:].split("/"):
            target = target[part]
        resolved = {**target, **{k: v for k, v in node.items() if k != "$ref"}}
    items = resolved.get("items")
    if resolved.get("type") == "array" and resolved.get("minItems") == resolved.get("maxItems") == 2 \
            and isinstance(items, dict) and items.get("type") in ("number", "integer"):
        yield path, node, resolved
    for key in ("properties", "patternProperties"):
        for child, sub in (resolved.get(key) or {}).items():
            yield from _pairs(sub, root, f"{path}.{child}")
    if isinstance(resolved.get("additionalProperties"), dict):
        yield from _pairs(resolved["additionalProperties"], root, f"{path}.*")
    if isinstance(items, dict):
        yield from _pairs(items, root, f"{path}[]")


def _arm_fields(node: Any, path: str = "", key_name: str = "arm",
                list_key: str | None = "arms") -> Iterable[tuple[str, str]]:
    """(field, name) for every ``arm: <name>`` or ``arms: [<names>]`` entry (or another
    ``key_name``), at any depth, inside lists too."""
    if isinstance(node, list):
        for i, v in enumerate(node):
            yield from _arm_fields(v, f"{path}[{i}]", key_name, list_key)
        return
    if not isinstance(node, dict):
        return
    for key, value in node.items():
        where = f"{path}.{key}" if path else key
        if key == key_name and isinstance(value, str):
            yield where, value
        elif list_key and key == list_key and isinstance(value, list):
            yield from ((where, v) for v in value if isinstance(v, str))
        elif isinstance(value, (dict, list)):
            yield from _arm_fields(value, where, key_name, list_key)


def _non_finite(node: Any, path: str = "") -> str | None:
    """Dotted path of the first NaN or infinite number (JSON schema bounds let NaN through)."""
    if isinstance(node, float) and not math.isfinite(node):
        return path or "<top level>"
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for key, value in items:
        found = _non_finite(value, f"{path}.{key}" if path and isinstance(key, str) else
                            f"{path}[{key}]" if path else str(key))
        if found:
            return found
    return None


def read_config_file(path: str | Path) -> dict:
    """One config file, read strictly: a missing, malformed or empty file, a top level that
    is not a mapping and a repeated key are :class:`ConfigError` naming the file and line."""
    try:
        return load_yaml(path)
    except YamlFileError as exc:
        raise ConfigError(f"config file {exc}") from None


def check_config_files(files: Iterable[str | Path]) -> None:
    """Read every config file strictly (Snakemake's own loader keeps the last of two equal keys)."""
    for f in files:
        read_config_file(f)


def _merge(base: dict, new: dict) -> None:
    # Same rule as Snakemake's --configfile: nested mappings merge, other values replace.
    for k, v in new.items():
        if isinstance(v, dict) and isinstance(base.get(k), dict):
            _merge(base[k], v)
        else:
            base[k] = v
