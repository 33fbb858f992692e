"""The rule parameters in Snakemake's HTML report, printed as settings instead of Python reprs.

Snakemake's report shows each result's rule parameters in its info panel as
``name=value, ...`` with each value's Python repr (``section={'workspace': {'n_samples': ...``).
:func:`readable_params` rewrites them in a built report: each mapping flattened to
``key.sub = value`` settings, lists as comma-separated values, cut after ``MAX_CHARS``.
bin/run applies it right after ``snakemake --report``:

    python -m pipeline.reporting.html_params results/<run>/report/report.html
"""
from __future__ import annotations

import ast
import json
import re
import sys
from pathlib import Path
from typing import Any

MAX_CHARS = 700
_PARAMS = re.compile(r'"params": ("(?:[^"\\]|\\.)*")')


def _flat(prefix: str, v: Any, out: list[str]) -> None:
    if isinstance(v, dict):
        if not v:
            out.append(f"{prefix} = none")
        for k, x in v.items():
            _flat(f"{prefix}.{k}" if prefix else str(k), x, out)
    elif isinstance(v, (list, tuple)):
        if all(not isinstance(x, (dict, list, tuple)) for x in v):
            out.append(f"{prefix} = {', '.join(_scalar(x) for x in v) or 'none'}")
        else:
            for i, x in enumerate(v):
                _flat(f"{prefix}[{i + 1}]", x, out)
    else:
        out.append(f"{prefix} = {_scalar(v)}")


def _scalar(x: Any) -> str:
    if x is None:
        return "none"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        return f"{x:.6g}"
    return str(x)


def split_params(text: str) -> list[tuple[str, str]] | None:
    """``name=value, name=value`` split at the top level (outside brackets and quotes);
    None when the text is not of that form."""
    parts, depth, quote, start = [], 0, "", 0
    i = 0
    while i < len(text):
        ch = text[i]
        if quote:
            if ch == "\\":
                i += 1
            elif ch == quote:
                quote = ""
        elif ch in "'\"":
            quote = ch
        elif ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        elif ch == "," and depth == 0 and re.match(r", [A-Za-z_]\w*=", text[i:]):
            parts.append(text[start:i])
            start = i + 2
        i += 1
    parts.append(text[start:])
    out = []
    for part in parts:
        m = re.match(r"([A-Za-z_]\w*)=(.*)\Z", part, re.S)
        if not m:
            return None
        out.append((m.group(1), m.group(2)))
    return out


def _literal(node: ast.AST) -> Any:
    # a Python literal, with names (inf, nan, a hex digest) and calls kept as their text
    if isinstance(node, ast.Constant):
        return node.value
    if isinstance(node, ast.Dict):
        return {_literal(k) if k is not None else "**": _literal(v) for k, v in zip(node.keys, node.values)}
    if isinstance(node, (ast.List, ast.Tuple, ast.Set)):
        return [_literal(x) for x in node.elts]
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        v = _literal(node.operand)
        return -v if isinstance(v, (int, float)) else f"-{v}"
    return ast.unparse(node)


def readable(text: str, limit: int = MAX_CHARS) -> str:
    """``name=value, ...`` (Snakemake's params string) as flattened settings; values that are
    not Python literals are kept as they are."""
    items = split_params(text) if text.strip() else []
    if items is None:
        return text
    parts: list[str] = []
    for name, raw in items:
        try:
            value = _literal(ast.parse(raw.strip(), mode="eval").body)
        except (SyntaxError, ValueError, TypeError, MemoryError, RecursionError):
            value = raw
        _flat(name, value, parts)
    out = "; ".join(parts)
    if len(out) > limit:
        cut = out[:limit].rsplit("; ", 1)[0]
        out = f"{cut}; … ({len(parts) - cut.count('; ') - 1} more settings: config/config.yaml)"
    return out


def readable_params(html: str) -> tuple[str, int]:
    """The report with every result's params rewritten; and how many were rewritten."""
    n = 0

    def sub(m: re.Match) -> str:
        nonlocal n
        old = json.loads(m.group(1))
        # Snakemake escapes the double quotes of the params text (\\"); kept that way
        new = readable(old.replace('\\"', '"')).replace('"', '\\"')
        n += new != old
        return '"params": ' + json.dumps(new, ensure_ascii=False)

    return _PARAMS.sub(sub, html), n


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m pipeline.reporting.html_params REPORT_HTML", file=sys.stderr)
        return 2
    p = Path(args[0])
    text, n = readable_params(p.read_text())
    p.write_text(text)
    print(f"[html_params] {n} results' rule parameters printed as settings")
    return 0


if __name__ == "__main__":
    sys.exit(main())
