"""Workflow configuration: defaults, and errors that name the file and the field."""
import copy
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from pipeline.config import ROOT, ConfigError, check_config, load_config


def test_smoke_overrides_full_and_defaults_fill():
    cfg = load_config(ROOT / "config/config.yaml", ROOT / "config/smoke.yaml")
    assert cfg["run_name"] == "smoke"
    assert cfg["fk_check"]["tolerance_m"] == 1e-9  # default from the schema


@pytest.mark.parametrize("patch, fieldname, allowed", [
    ({"seed": -3}, "seed", ">= 0"),
    ({"fk_check": {"n_random": 0}}, "fk_check.n_random", ">= 1"),
    ({"fk_check": {"tolerance_m": "small"}}, "fk_check.tolerance_m", "number"),
    ({"typo_section": {}}, "typo_section", "known fields"),
    ({"arms": ["tomato7", "unknown_arm"]}, "arms", "no such arm file"),
])
def test_bad_config_names_field(patch, fieldname, allowed):
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    cfg.update(copy.deepcopy(patch))
    with pytest.raises(ConfigError) as info:
        check_config(cfg, ["my.yaml"])
    msg = str(info.value)
    assert "my.yaml" in msg and f"field '{fieldname}'" in msg and allowed in msg


def test_snakemake_refuses_bad_config_before_any_job(tmp_path: Path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("fk_check: {n_random: -5}\n")
    out = subprocess.run(
        [str(Path(sys.executable).parent / "snakemake"), "-n", "--cores", "1", "--configfile", str(bad)],
        cwd=ROOT, capture_output=True, text=True,
    )
    assert out.returncode != 0
    text = out.stdout + out.stderr
    assert "field 'fk_check.n_random'" in text and str(bad) in text


def test_missing_sections_get_their_schema_defaults():
    cfg = {"run_name": "t", "seed": 1, "arms": ["apple6"]}
    check_config(cfg)
    assert cfg["fk_check"] == {"n_random": 200, "tolerance_m": 1e-9}


def test_nan_is_refused_even_where_a_minimum_would_let_it_through():
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    cfg["fk_check"] = {"tolerance_m": float("nan")}
    with pytest.raises(ConfigError, match=r"field 'fk_check.tolerance_m': must be a finite number"):
        check_config(cfg, ["my.yaml"])


def test_arm_named_in_any_section_is_loaded_before_any_job():
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    cfg.setdefault("apple_pick", {})["arm"] = "apple7"
    with pytest.raises(ConfigError, match=r"field 'apple_pick.arm': arm 'apple7' is invalid"):
        check_config(cfg, ["my.yaml"])
