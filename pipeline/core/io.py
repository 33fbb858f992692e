"""JSON files between the pipeline's steps: one reader and one writer for every module."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any


def read_json(path: str | Path) -> Any:
    """Parsed content of the JSON file ``path``."""
    return json.loads(Path(path).read_text())


def write_json(data: Any, path: str | Path) -> None:
    """Write ``data`` as JSON indented by 2, with a final newline, creating the folder."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(json.dumps(data, indent=2) + "\n")
