"""Shared fixtures, the `slow` marker, and build-once folders for pytest-xdist.

`bash bin/test` runs the suite on every core (pytest-xdist, `-n auto --dist loadscope`:
a module's tests stay on one worker, so its module fixtures are built once). Session
fixtures that compile code (the FMUs' generated C, the FMUs) are built once per test run,
by whichever worker gets there first, under a file lock (`shared_dir`); the others reuse
the folder. Tests marked `slow` are skipped unless `--run-slow` is given (the nightly CI
job: `CI_FULL=1 bash .ci/run`).
"""
import fcntl
import os
import shutil
from contextlib import contextmanager
from pathlib import Path
from typing import Callable

import pytest
import yaml

from casadi_models.arm_files import ARMS_DIR


def pytest_addoption(parser):
    parser.addoption("--run-slow", action="store_true", default=False,
                     help="also run the tests marked slow (the nightly CI job does)")


# Modules whose tests take longest (seconds on two workers, --durations), started first:
# bin/test hands out whole modules (--dist loadscope, --no-loadscope-reorder keeps this order),
# and a long module handed out last would run on alone at the end.
LONG_FIRST = ("test_fault_injection.py", "test_report_workflow.py", "test_dry_run.py", "test_selection.py",
              "test_sweeps.py", "test_redrawn_figures.py", "test_bad_inputs.py", "test_resume.py",
              "test_fmu_misuse.py", "test_config.py", "test_local_threads.py", "test_cluster.py")


def _long_first(item) -> int:
    name = item.nodeid.split("::")[0].rsplit("/", 1)[-1]
    return LONG_FIRST.index(name) if name in LONG_FIRST else len(LONG_FIRST)


def pytest_collection_modifyitems(config, items):
    items.sort(key=_long_first)  # stable: the modules' own order otherwise
    if config.getoption("--run-slow"):
        return
    skip = pytest.mark.skip(reason="slow: run with --run-slow (the nightly CI job: CI_FULL=1 bash .ci/run)")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


@contextmanager
def _file_lock(path: Path):
    with open(path, "a") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def shared_dir(tmp_path_factory, name: str, build: Callable[[Path], None]) -> Path:
    """A folder filled once per test run by ``build(folder)``, shared by all xdist workers.

    Without xdist: a fresh temporary folder. With it: ``<run's temp root>/<name>``, built
    by the first worker under a file lock (the others wait, then reuse it); a build that
    failed leaves no completion mark, so the next worker tries again and fails alike."""
    if "PYTEST_XDIST_WORKER" not in os.environ:
        d = tmp_path_factory.mktemp(name)
        build(d)
        return d
    root = tmp_path_factory.getbasetemp().parent  # common to the workers of this run
    d, done = root / name, root / f"{name}.done"
    with _file_lock(root / f"{name}.lock"):
        if not done.exists():
            shutil.rmtree(d, ignore_errors=True)
            d.mkdir()
            build(d)
            done.touch()
    return d


@pytest.fixture
def arm_yaml():
    """A function returning a parsed copy of a shipped arm file, to corrupt in a test."""
    def load(name: str) -> dict:
        return yaml.safe_load((ARMS_DIR / f"{name}.yaml").read_text())
    return load


@pytest.fixture
def write_yaml(tmp_path: Path):
    def write(data, name: str | None = None) -> Path:
        # an arm file's name: is its file name (casadi_models.arm.check_name)
        if name is None:
            name = f"{data['name']}.yaml" if isinstance(data, dict) and isinstance(data.get("name"), str) else "arm.yaml"
        p = tmp_path / name
        p.write_text(yaml.safe_dump(data, sort_keys=False))
        return p
    return write


@pytest.fixture(scope="session")
def fk_dir(tmp_path_factory) -> Path:
    """The FMU's CasADi-generated FK C code, generated once per session."""
    from pipeline.fmu.servo.codegen import generate_fk_c
    return shared_dir(tmp_path_factory, "fk", generate_fk_c)


FMU_ARMS = ("apple6", "prrpr")


def _build_fmus(tmp_path_factory, fk_dir, fmi_version: int) -> dict[str, Path]:
    from pipeline.fmu.build import build_fmu
    from pipeline.fmu.servo.reference import REFERENCE_CASE

    def build(d: Path) -> None:
        for a in FMU_ARMS:
            built = build_fmu(a, d / f"arm_servo_{a}.fmu", REFERENCE_CASE.servo, fk_dir=fk_dir, fmi_version=fmi_version)
            assert built == d / f"arm_servo_{a}.fmu", built
    d = shared_dir(tmp_path_factory, f"fmus{fmi_version}", build)
    return {a: d / f"arm_servo_{a}.fmu" for a in FMU_ARMS}


@pytest.fixture(scope="session")
def fmus(tmp_path_factory, fk_dir) -> dict[str, Path]:
    """FMI 2.0 FMUs of apple6 (6R, standard DH) and prrpr (prismatic joints, modified DH)."""
    return _build_fmus(tmp_path_factory, fk_dir, 2)


@pytest.fixture(scope="session")
def fmus3(tmp_path_factory, fk_dir) -> dict[str, Path]:
    """The same two arms as FMI 3.0 Co-Simulation FMUs."""
    return _build_fmus(tmp_path_factory, fk_dir, 3)
