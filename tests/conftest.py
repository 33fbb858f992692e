"""Shared fixtures."""
from pathlib import Path

import pytest
import yaml

from casadi_models.arm_files import ARMS_DIR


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


@pytest.fixture(scope="session")
def fk_dir(tmp_path_factory) -> Path:
    """The FMU's CasADi-generated FK C code, generated once per session."""
    from pipeline.fmu.servo.codegen import generate_fk_c
    d = tmp_path_factory.mktemp("fk")
    generate_fk_c(d)
    return d


def _build_fmus(tmp_path_factory, fk_dir, fmi_version: int) -> dict[str, Path]:
    from pipeline.fmu.build import build_fmu
    from pipeline.fmu.servo.reference import REFERENCE_CASE
    d = tmp_path_factory.mktemp(f"fmus{fmi_version}")
    return {a: build_fmu(a, d / f"arm_servo_{a}.fmu", REFERENCE_CASE.servo, fk_dir=fk_dir, fmi_version=fmi_version)
            for a in ("apple6", "prrpr")}


@pytest.fixture(scope="session")
def fmus(tmp_path_factory, fk_dir) -> dict[str, Path]:
    """FMI 2.0 FMUs of apple6 (6R, standard DH) and prrpr (prismatic joints, modified DH)."""
    return _build_fmus(tmp_path_factory, fk_dir, 2)


@pytest.fixture(scope="session")
def fmus3(tmp_path_factory, fk_dir) -> dict[str, Path]:
    """The same two arms as FMI 3.0 Co-Simulation FMUs."""
    return _build_fmus(tmp_path_factory, fk_dir, 3)
