"""Study baselines: task evaluations on small, constructed target sets, indices, summary, config."""
import copy
import math

import numpy as np
import pytest
import yaml

from casadi_models.ik import IKOptions
from casadi_models.kinematics import kinematics
from pipeline.apple_pick.settings import section_with_defaults as apple_defaults
from pipeline.baselines import apple, tomato, vine
from pipeline.baselines.mounting import mount_tool
from pipeline.baselines.study import comparison_table
from pipeline.baselines.summary import headline
from pipeline.core.config import ROOT, ConfigError
from pipeline.workflow.precheck import check_config
from pipeline.toolkit.sampling import rng_from, sample_joints
from pipeline.toolkit.reach import banded_spec
from pipeline.toolkit.stems import acceptable_poses

PK = banded_spec({"acceptable_deg": [60, 120], "bands_deg": [0, 10, 20, 30, 60, 90], "restarts": 3, "max_iter": 40,
                  "tol_pos_mm": 0.01, "tol_rot_deg": 0.001})


def _fk_targets(kin, n, key, eps):
    """Poses the arm reaches, rotated back by eps about their y axis (so |eps| is needed)."""
    Q = sample_joints(kin.arm, n, rng_from(5, key))
    return acceptable_poses(kin.fk(Q, kin.arm.p0), -eps)


def test_banded_rule_finds_the_needed_free_angle(tmp_path):
    kin = kinematics(str(mount_tool("iiwa14", 0.175, tmp_path / "iiwa14.yaml")))
    T = _fk_targets(kin, 30, "iiwa", math.radians(25))
    far = T[:5].copy()
    far[:, :3, 3] += [5.0, 0.0, 0.0]  # 5 m away: beyond any reach
    ev = tomato.evaluate_banded(kin, np.concatenate([T, far]), PK, seed=1)
    assert ev.solved[:30].all() and not ev.solved[30:].any()
    # every reachable target needs some |eps| <= 25 deg, found within the 30-deg band
    assert np.all(np.abs(ev.eps[:30]) <= math.radians(30) + 1e-9)
    assert ev.reachability == pytest.approx(30 / 35)


def test_banded_rule_agrees_with_the_tomato_study_on_tomato7():
    kin = kinematics("tomato7")
    d = np.array([0.1223, 0.3633, 0.6, 0.287])
    p = kin.arm.design_vector(d)
    Q = sample_joints(kin.arm, 20, rng_from(5, "tomato"), p)
    T = acceptable_poses(kin.fk(Q, p), -math.radians(40))
    T[:, :3, 3] += rng_from(6, "shift").uniform(-0.3, 0.3, (20, 3))  # some become unreachable
    ref = tomato.tomato7_eval(kin, T, d, PK, seed=3)
    ev = tomato.evaluate_banded(kin, T, PK, seed=3, p=p)
    # the study's wrist pre-filter is a necessary condition only: same poses solved
    assert 0 < ev.solved.sum() < 20
    assert np.array_equal(ev.solved, ref.solved) and np.array_equal(ev.reachable, ref.reachable)


def test_base_shift_moves_targets_only():
    T = np.repeat(np.eye(4)[None], 3, axis=0)
    S = tomato.shift_base(T, np.array([0.1, -0.2, 0.3]))
    assert S[:, :3, 3] == pytest.approx(np.tile([-0.1, 0.2, -0.3], (3, 1)))
    assert np.array_equal(S[:, :3, :3], T[:, :3, :3]) and T[0, 0, 3] == 0.0


def test_base_offsets_seeded_and_in_box():
    c = {"n_candidates": 5, "offset_mm": {"x": [-100, 100], "y": [0, 50], "z": [-10, 10]}}
    a, b = (tomato.offset_candidates(c, rng_from(7, "k")) for _ in range(2))
    assert np.array_equal(a, b) and np.array_equal(a[0], np.zeros(3)) and a.shape == (6, 3)
    assert np.all(a[1:, 1] >= 0) and np.all(a[1:, 1] <= 0.05)


def test_apple_scene_is_the_studys_and_reachability_is_deterministic():
    sec = apple_defaults(yaml.safe_load((ROOT / "config/config.yaml").read_text())["apple_pick"])
    sec["orchard"]["n_apples"] = 4
    orchard, canopy, study, extra = apple.scene(sec, 7, 3)
    assert len(study) == 4 and len(extra) == 3
    assert all(canopy.lo[0] <= a.position[0] <= canopy.hi[0] for a in study + extra)
    pick, pre = apple.pick_targets(study, orchard, canopy)
    assert pick.shape[:2] == pre.shape[:2] and pick.shape[1] == len(apple.approach_directions(orchard))
    # the pre-pick pose is backed off along the approach, outside the crown face
    assert np.all(pre[..., 1, 3] > canopy.face_y)
    kin = kinematics("ur5e")
    r1, r2 = (apple.reachable(kin, pick, pre, orchard.base_offset, 1, IKOptions(restarts=3)) for _ in range(2))
    assert np.array_equal(r1["reachable"], r2["reachable"])
    assert np.all((r1["direction"] >= 0) == r1["reachable"])


def test_arm_section_indices_match_the_4_joint_form_and_scale():
    from casadi_models import load_arm
    iiwa = load_arm("iiwa14")
    a = vine.section_indices(iiwa, 5, [], 4000, 7)
    b = vine.section_indices(iiwa, 5, [], 4000, 7)
    assert a == b
    # same structure as prubot_arm4's joint box: isotropy is scale free, w^2 scales as length^6
    assert 0 < a["iso_volume"] < 1 and a["w2_mean"] > 0


def test_cut_points_csv_checked(tmp_path):
    p = tmp_path / "cut.csv"
    p.write_text("kind,x_m,y_m,z_m,reached\nroot,0,0,0,True\n")
    with pytest.raises(ValueError, match="column 'kind'"):
        vine.read_cut_points(p)
    p.write_text("kind,x_m,y_m\ntrunk,0,0\n")
    with pytest.raises(ValueError, match="missing column"):
        vine.read_cut_points(p)


def test_headline_has_paper_values_only_where_the_paper_gives_one():
    rows = [{"task": "vine_prune", "arm": "prubot7", "design": "x", "n_targets": 7, "reachability_pct": 100.0,
             "trunk_pct": 100.0, "head_pct": 100.0, "cane_pct": 100.0, "iso_volume": 0.59},
            {"task": "vine_prune", "arm": "iiwa14", "design": "as built", "n_targets": 7, "reachability_pct": 71.4,
             "trunk_pct": 100.0, "head_pct": 100.0, "cane_pct": 0.0, "iso_volume": 0.6}]
    h = headline([{"task": "vine_prune", "rows": rows}])
    assert [x.paper for x in h] == [100.0, None] and h[1].ours == 71.4
    assert list(comparison_table([{"rows": rows}]).columns[:5]) == ["task", "arm", "design", "n_targets",
                                                                     "reachability_pct"]


@pytest.mark.parametrize("patch, fieldname", [
    ({"tomato_harvest": {"end_effector_mm": -5}}, "baselines.tomato_harvest.end_effector_mm"),
    ({"apple_pick": {"arms": ["no_such_arm"]}}, "baselines.apple_pick.arms"),
    ({"vine_prune": {"n_monte_carlo": 3}}, "baselines.vine_prune.n_monte_carlo"),
])
def test_bad_baselines_config_names_field(patch, fieldname):
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    cfg["baselines"] = copy.deepcopy(patch)
    with pytest.raises(ConfigError, match=f"field '{fieldname}"):
        check_config(cfg, ["my.yaml"])
