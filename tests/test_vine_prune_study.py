"""vine_prune study steps on tiny sizes: determinism and the paper's qualitative results."""
import numpy as np

from pipeline.vine_prune.evaluation import evaluation_study
from pipeline.vine_prune.settings import section_with_defaults
from pipeline.vine_prune.study import indices_study, optimisation_study

TINY = {"indices": {"nodes_per_interval": 6, "n_monte_carlo": 2000, "fit_grid": 3, "n_ratios": 25},
        "optimisation": {"n_feasible": 5000, "pop_size": 24, "n_gen": 10},
        "evaluation": {"n_workspace": 2000, "n_vines": 2, "ik_restarts": 5, "attempts": 3}}


def test_indices_and_optimisation_deterministic():
    s = section_with_defaults(TINY)
    r1, t1 = indices_study(s, 7)
    r2, t2 = indices_study(s, 7)
    np.testing.assert_array_equal(t1["iso_volume"], t2["iso_volume"])
    assert r1["at_design"]["monte_carlo"] == r2["at_design"]["monte_carlo"]
    o1, d1 = optimisation_study(s, 7, r1, t1)
    o2, d2 = optimisation_study(s, 7, r2, t2)
    np.testing.assert_array_equal(d1["front_X"], d2["front_X"])
    # point 1 favours a long forearm, point 2 a long upper arm (paper Fig. 7; sampled front)
    p1, p2 = o1["extremes_sampled"]["point1"], o1["extremes_sampled"]["point2"]
    assert p1[1] > p1[0] and p2[0] > p2[1]


def test_evaluation_deterministic():
    s = section_with_defaults(TINY)
    r1, d1 = evaluation_study(s, 7)
    r2, d2 = evaluation_study(s, 7)
    np.testing.assert_array_equal(d1["success"], d2["success"])
    np.testing.assert_array_equal(d1["workspace"], d2["workspace"])
    assert r1["reach_from_shoulder_m"] <= 0.7 + 0.7 + 0.44 + 1e-9
    assert r1["elbow_wall_clearance_m"] == np.float64(r1["elbow_wall_clearance_m"])
