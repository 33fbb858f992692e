"""The GitHub workflow: linted by actionlint (.ci/actionlint), run where .ci/run is tested."""
import subprocess
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
WORKFLOW = ROOT / ".github" / "workflows" / "ci.yml"


def _actionlint(*files: Path) -> subprocess.CompletedProcess:
    r = subprocess.run(["bash", str(ROOT / ".ci" / "actionlint"), *map(str, files)], cwd=ROOT,
                       capture_output=True, text=True, timeout=900)
    if r.returncode == 3:  # the script's "no Go toolchain" exit, with its reason on stderr
        pytest.skip(r.stderr.strip())
    return r


def test_workflow_passes_actionlint():
    r = _actionlint(WORKFLOW)
    assert r.returncode == 0, r.stdout + r.stderr


def test_actionlint_fails_a_broken_workflow(tmp_path):
    """The lint can fail: a misspelt key and an undefined expression in a copy are reported."""
    broken = tmp_path / "ci.yml"
    text = WORKFLOW.read_text()
    assert "runs-on:" in text and "github.event_name" in text
    broken.write_text(text.replace("runs-on:", "runs_on:").replace("github.event_name", "github.event_nam"))
    r = _actionlint(broken)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "runs_on" in r.stdout and "event_nam" in r.stdout, r.stdout


def test_workflow_runs_ci_run_in_debian_bookworm_as_root():
    """bin/system-deps installs Debian 12's package names: the job must run on Debian 12."""
    wf = yaml.safe_load(WORKFLOW.read_text())
    (job,) = wf["jobs"].values()
    container = job["container"]
    image = container["image"] if isinstance(container, dict) else container
    assert image == "debian:bookworm"
    assert "options" not in container or "--user" not in container["options"]
    steps = job["steps"]
    assert not any(s.get("uses", "").startswith("actions/setup-python") for s in steps)
    assert any(s.get("run", "").strip() == "bash .ci/run" for s in steps)
    assert job.get("defaults", {}).get("run", {}).get("shell") == "bash"
