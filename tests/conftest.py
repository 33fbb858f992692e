"""Shared fixtures."""
from pathlib import Path

import pytest
import yaml

from casadi_models.arm import ARMS_DIR


@pytest.fixture
def arm_yaml():
    """A function returning a parsed copy of a shipped arm file, to corrupt in a test."""
    def load(name: str) -> dict:
        return yaml.safe_load((ARMS_DIR / f"{name}.yaml").read_text())
    return load


@pytest.fixture
def write_yaml(tmp_path: Path):
    def write(data, name: str = "arm.yaml") -> Path:
        p = tmp_path / name
        p.write_text(yaml.safe_dump(data, sort_keys=False))
        return p
    return write
