"""The one YAML loader of the project: strict, and every error names the file and line.

Used for config files, schemas, arm files, task files and any other YAML the pipeline
reads (``pipeline.core.yamlio`` re-exports it for the pipeline's own modules). Compared with
``yaml.safe_load`` it refuses

- a duplicate key in any mapping (PyYAML silently keeps the last value),
- an empty file, or one holding only comments (``safe_load`` returns None),
- a top level that is not a mapping, when a mapping is expected (the default),

and turns PyYAML's parse errors into one line ``<file>:<line>:<column>: <problem>``.
It lives in ``casadi_models`` (floor 1) because arm files are read here; the pipeline
imports it from there, never the other way round.
"""
from __future__ import annotations

import copy

from pathlib import Path
from typing import Any

import yaml

__all__ = ["YamlFileError", "load_yaml", "parse_yaml"]


class YamlFileError(ValueError):
    """A YAML file that cannot be used; the message is ``<file>:<line>: <problem>``."""

    def __init__(self, path: str | Path, line: int | None, problem: str, column: int | None = None):
        self.path, self.line, self.column, self.problem = str(path), line, column, problem
        where = str(path) + (f":{line}" if line else "") + (f":{column}" if line and column else "")
        super().__init__(f"{where}: {problem}")


class _DuplicateKey(yaml.MarkedYAMLError):
    pass


class _Strict:
    """A SafeLoader that refuses a key given twice in one mapping (merge keys ``<<`` may override)."""

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen: dict[Any, int] = {}
            for key_node, _ in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":
                    continue
                key = self.construct_object(key_node, deep=True)
                try:
                    first = seen.get(key)
                except TypeError:  # unhashable key: let SafeLoader report it
                    continue
                if first is not None:
                    raise _DuplicateKey(
                        None, None,
                        f"duplicate key {key!r} (first given on line {first}); each key may appear once",
                        key_node.start_mark)
                seen[key] = key_node.start_mark.line + 1
        return super().construct_mapping(node, deep)


class _StrictLoader(_Strict, yaml.SafeLoader):
    """The pure-Python strict loader: its error messages are the ones reported."""


# libyaml's parser where PyYAML has it (six times faster: the Snakefile's pre-check reads ~80
# YAML documents on every start); the same constructor, so the same data. A document it
# refuses is parsed again by the pure-Python loader, whose messages are the ones reported.
_FastLoader = type("_FastLoader", (_Strict, yaml.CSafeLoader), {}) if getattr(yaml, "__with_libyaml__", False) \
    else _StrictLoader


def parse_yaml(text: str, source: str | Path = "<string>", mapping: bool = True) -> Any:
    """Parse YAML ``text`` strictly; ``source`` names it in errors.

    With ``mapping`` (the default) the top level must be a non-empty mapping.
    Raises :class:`YamlFileError` naming ``source`` and the line.
    """
    key = (text, mapping)
    if key in _PARSED:  # the pre-check reads the same arm, task and schema files many times
        return copy.deepcopy(_PARSED[key])
    try:
        try:
            data = yaml.load(text, Loader=_FastLoader)  # noqa: S506 (a SafeLoader subclass)
        except yaml.YAMLError:
            data = yaml.load(text, Loader=_StrictLoader)  # noqa: S506 (the messages of record)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or str(exc)
        if exc.context and not isinstance(exc, _DuplicateKey):
            started = (f" (started on line {exc.context_mark.line + 1})"
                       if exc.context_mark and mark and exc.context_mark.line != mark.line else "")
            problem = f"{exc.context}{started}: {problem}"
        kind = "" if isinstance(exc, _DuplicateKey) else "not valid YAML: "
        raise YamlFileError(source, mark.line + 1 if mark else None, kind + problem,
                            mark.column + 1 if mark else None) from None
    except yaml.YAMLError as exc:
        raise YamlFileError(source, None, f"not valid YAML: {exc}") from None
    if data is None:
        raise YamlFileError(source, None, "empty file (no YAML content); expected a mapping of fields"
                            if mapping else "empty file (no YAML content)")
    if mapping and not isinstance(data, dict):
        kind = "a list" if isinstance(data, list) else f"a {type(data).__name__} ({data!r:.40})"
        raise YamlFileError(source, 1, f"the top level is {kind}; expected a mapping of fields (key: value)")
    if len(_PARSED) >= _PARSED_MAX:
        _PARSED.pop(next(iter(_PARSED)))
    _PARSED[key] = copy.deepcopy(data)
    return data


# Parsed documents by their text (content-keyed: an edited file is parsed again); callers get
# copies, so a caller mutating its data cannot change another's.
_PARSED: dict[tuple[str, bool], Any] = {}
_PARSED_MAX = 256


def load_yaml(path: str | Path, mapping: bool = True) -> Any:
    """Read and parse a YAML file strictly (see :func:`parse_yaml`).

    Raises :class:`YamlFileError` naming the file (and line) when it is missing,
    unreadable, malformed, empty, not a mapping (with ``mapping``), or repeats a key.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise YamlFileError(path, None, "no such file") from None
    except IsADirectoryError:
        raise YamlFileError(path, None, "is a directory, not a YAML file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise YamlFileError(path, None, f"cannot be read: {exc}") from None
    return parse_yaml(text, path, mapping)
