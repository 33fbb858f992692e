"""Seed 000's Table 3 read as PSO along a path (issue 13): swarm started near a posture, same-seed runs."""
import numpy as np
import pytest

from casadi_models.kinematics import kinematics
from pipeline.ik.baselines import PSOOptions, pso_single, table3_path


def test_swarm_started_near_a_posture_stays_in_its_box_before_moving():
    kin = kinematics("tomato7")
    q0 = np.zeros(kin.n)
    T = kin.fk(q0)
    q, f, it = pso_single(kin, T, kin.arm.p0, np.random.default_rng(0), PSOOptions(max_iter=0), center=q0,
                          spread=np.radians(2))
    assert it == 0 and np.all(np.abs(q - q0) <= np.radians(2) + 1e-12)
    # started near the answer, the paper's swarm does far better than from the whole joint box
    _, f_box, _ = pso_single(kin, T, kin.arm.p0, np.random.default_rng(0), PSOOptions(max_iter=0))
    assert f < f_box


def test_table3_path_same_seed_same_rows():
    kin = kinematics("tomato7")
    a = table3_path(kin, 1, [5], 2, np.radians(3), 7, "previous_exact", log=lambda *_: None)
    b = table3_path(kin, 1, [5], 2, np.radians(3), 7, "previous_exact", log=lambda *_: None)
    assert a[0]["fitness_mean"] == b[0]["fitness_mean"] and a[0]["start"] == "previous_exact"
    assert a[0]["fitness_mean"] >= 0 and 0 <= a[0]["below_threshold_share"] <= 1
    with pytest.raises(ValueError, match="start"):
        table3_path(kin, 1, [5], 2, 0.1, 7, "random")
