"""Workflow configuration: defaults, and errors that name the file and the field."""
import copy
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from pipeline.core.config import ROOT, ConfigError, number_pair_fields
from pipeline.workflow.precheck import check_config, load_config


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


# --- issue 10: bad input refused up front --------------------------------------------

def _full():
    return yaml.safe_load((ROOT / "config/config.yaml").read_text())


@pytest.mark.parametrize("section, path, value, fieldname, allowed", [
    ("apple_pick", ["orchard", "n_apples"], 8.0, "apple_pick.orchard.n_apples", "write 8, not 8.0"),
    (None, ["seed"], 7.5, "seed", "a whole number"),
    ("apple_pick", ["orchard", "fruit_height_m"], [2.6, 0.6], "apple_pick.orchard.fruit_height_m", "lo <= hi"),
    ("apple_pick", ["orchard", "tree_height_m"], [-3, -2.5], "apple_pick.orchard.tree_height_m", "both > 0"),
    ("tomato_prune", ["task_space", "opening_deg"], [60, 60], "tomato_prune.task_space.opening_deg", "lo < hi"),
    ("tomato_harvest", ["task_space", "stem_angle_deg"], [30, 200], "tomato_harvest.task_space.stem_angle_deg",
     "both <= 180"),
    ("vine_prune", ["optimisation", "design_bounds_m"], [0.0, 1.3], "vine_prune.optimisation.design_bounds_m",
     "both > 0"),
])
def test_floats_for_integers_and_bad_ranges_are_refused(section, path, value, fieldname, allowed):
    cfg = _full()
    node = cfg.setdefault(section, {}) if section else cfg
    for key in path[:-1]:
        node = node.setdefault(key, {})
    node[path[-1]] = value
    with pytest.raises(ConfigError) as info:
        check_config(cfg, ["my.yaml"])
    msg = str(info.value)
    assert "my.yaml" in msg and f"field '{fieldname}'" in msg and allowed in msg, msg


def test_points_are_not_ranges():
    cfg = _full()
    cfg.setdefault("vine_prune", {}).setdefault("optimisation", {})["paper_point2_m"] = [0.8289, 0.5547]
    check_config(cfg)  # (l2, l3) with l2 > l3 is a point, not a reversed range


def test_every_two_number_field_says_whether_it_is_a_range():
    """The generic mechanism: a new [lo, hi] field cannot slip in without order and sign."""
    fields = list(number_pair_fields())
    assert len(fields) >= 25
    missing = [f for f, own, _ in fields if "x-range" not in own]
    assert not missing, f"add x-range (see pipeline/core/config.py) to: {missing}"
    for f, own, resolved in fields:
        if own["x-range"] is not False and "default" in resolved:
            lo, hi = resolved["default"]
            assert lo <= hi, f


@pytest.mark.parametrize("text, problem", [
    ("seed: 1\nseed: 2\n", ":2:1: duplicate key 'seed' (first given on line 1)"),
    ("apple_pick:\n  orchard: {n_apples: 8, n_apples: 500}\n", ":2:26: duplicate key 'n_apples'"),
    ("run_name: x\narms: [apple6\n", ":3:1: not valid YAML"),
    ("", "empty file"),
    ("# nothing but a comment\n", "empty file"),
    ("- run_name: x\n- seed: 1\n", ":1: the top level is a list"),
])
def test_bad_config_file_names_file_and_line(tmp_path, text, problem):
    f = tmp_path / "user.yaml"
    f.write_text(text)
    with pytest.raises(ConfigError) as info:
        load_config(ROOT / "config/config.yaml", f)
    assert f"{f}:" in str(info.value) and problem in str(info.value), str(info.value)


def test_missing_config_file_is_a_clear_message():
    r = subprocess.run([sys.executable, "-m", "pipeline.workflow.precheck", "run-name", "config/config.yaml", "nope.yaml"],
                       cwd=ROOT, capture_output=True, text=True)
    assert r.returncode != 0 and "Traceback" not in r.stderr
    assert "nope.yaml: no such file" in r.stderr


def test_snakemake_refuses_duplicate_key_and_unproduced_manifest(tmp_path: Path):
    snakemake = str(Path(sys.executable).parent / "snakemake")
    dup = tmp_path / "dup.yaml"
    dup.write_text("run_name: t\nfk_check:\n  n_random: 8\n  n_random: 500\n")
    typo = tmp_path / "typo.yaml"
    typo.write_text("run_name: t\nfmu_check:\n  manifests: [apple_pick/trajectoris/manifest.json]\n")
    for f, expect in ((dup, f"{dup}:4:3: duplicate key 'n_random'"),
                      (typo, "field 'fmu_check.manifests[0]': 'apple_pick/trajectoris/manifest.json': no rule "
                             "produces results/t/apple_pick/trajectoris/manifest.json")):
        out = subprocess.run([snakemake, "-n", "--cores", "1", "--configfile", str(f)],
                             cwd=ROOT, capture_output=True, text=True)
        assert out.returncode != 0 and expect in out.stdout + out.stderr, out.stderr[-2000:]


def test_manifest_that_exists_or_is_produced_is_fine_others_are_named(tmp_path):
    from pipeline.fmu.workflow import manifest_problems

    class Rule:  # what manifest_problems asks of a Snakemake rule
        def __init__(self, out):
            self.output = [out]

        def is_producer(self, path):
            return path == self.output[0]

    res = str(tmp_path / "results/r")
    (tmp_path / "results/r/user_study").mkdir(parents=True)
    (tmp_path / "results/r/user_study/manifest.json").write_text("{}")  # a user's own, made by hand
    rules = [Rule(f"{res}/apple_pick/trajectories/manifest.json")]
    ok = ["apple_pick/trajectories/manifest.json", "user_study/manifest.json"]
    assert manifest_problems(ok, res, rules) == []
    bad = manifest_problems(ok + ["vine/typo/manifest.json", "apple_pick/other/manifest.json"], res, rules)
    assert [i for i, _ in bad] == [2, 3]
    assert "no rule produces" in bad[0][1] and "['apple_pick/trajectories/manifest.json']" in bad[0][1]
    assert "a second manifest of study 'apple_pick'" in bad[1][1]
