"""The arm_dynamics FMU (fmus/arm_dynamics): static gravity by hand, energy in free motion,
computed-torque tracking against the CasADi inverse dynamics, saturation and speed flags,
FMI 2.0 = FMI 3.0, refused parameters, and the torque check on a small manifest."""
import json
from pathlib import Path

import numpy as np
import pytest
from fmpy.validation import validate_fmu

from casadi_models import load_arm
from casadi_models.dynamics import build_dynamics
from pipeline.fmu.dynamics.check import DynamicsFMU, check_torques, torque_table
from pipeline.fmu.dynamics.model import DynamicsSettings, build_dynamics_fmu, dynamics_parameters
from pipeline.fmu.dynamics.verify import quintic

ROOT = Path(__file__).resolve().parents[1]
PLANAR = str(ROOT / "tests/fixtures/arms/planar2.yaml")
SETTINGS = DynamicsSettings("computed_torque", omega=20.0, zeta=1.0, h_max=1e-3)


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    d = tmp_path_factory.mktemp("dyn_fmus")
    return {
        "planar2": build_dynamics_fmu(PLANAR, d / "planar2.fmu", SETTINGS),
        "planar2_fmi3": build_dynamics_fmu(PLANAR, d / "fmi3" / "planar2.fmu", SETTINGS, fmi_version=3),
        "apple6": build_dynamics_fmu("apple6", d / "apple6.fmu", SETTINGS),
    }


@pytest.fixture(scope="module")
def planar(fmus):
    with DynamicsFMU(fmus["planar2"]) as f:
        yield f


def _hold(f, arm, q, params, T=0.05, step=0.01):
    t = np.arange(0.0, T + 0.5 * step, step)
    Q = np.repeat(np.asarray(q, float)[None, :], t.size, axis=0)
    return f.simulate(t, Q, np.zeros_like(Q), np.zeros_like(Q), params, step)


def test_fmus_validate_and_their_sources_compile_as_shipped(fmus, tmp_path):
    import subprocess
    import zipfile

    for path in fmus.values():
        assert validate_fmu(str(path)) == []
    with zipfile.ZipFile(fmus["planar2"]) as z:
        z.extractall(tmp_path)
    src = sorted(str(f) for f in (tmp_path / "sources").glob("*.c"))
    assert any(f.endswith("arm_dynamics_gen.c") for f in src)
    res = subprocess.run(["gcc", "-std=c99", "-shared", "-fPIC", "-o", str(tmp_path / "x.so"), *src, "-lm"],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr


@pytest.mark.parametrize("l2", [None, 0.55])
def test_static_two_link_matches_hand_gravity(planar, l2):
    """Holding a posture at rest, the FMU's torque is the gravity torque written out by hand.

    Vertical plane, gravity g along -y0; rods m1 = 2 kg, m2 = 1.5 kg with centres of mass
    0.25 m and 0.2 m behind their distal frames (so c1 = 0.25 m, c2 = l2 - 0.2 m from their
    joints), payload mp = 0.5 kg at the tool point, l1 = 0.5 m, l2 = 0.4 m (or the design
    value 0.55 m, set as an FMU parameter without a rebuild):
      g2 = g (m2 c2 + mp l2) cos(q1 + q2)
      g1 = g (m1 c1 + (m2 + mp) l1) cos q1 + g2
    """
    arm = load_arm(PLANAR)
    g, m1, m2, mp, l1 = 9.81, 2.0, 1.5, 0.5, 0.5
    L2 = 0.4 if l2 is None else l2
    c1, c2 = 0.25, L2 - 0.2
    for q in ([0.3, -0.7], [0.0, 0.0], [1.2, 0.9], [-2.0, 2.5]):
        q = np.array(q)
        g2 = g * (m2 * c2 + mp * L2) * np.cos(q[0] + q[1])
        g1 = g * (m1 * c1 + (m2 + mp) * l1) * np.cos(q[0]) + g2
        params = dynamics_parameters(arm, SETTINGS, None if l2 is None else [l2], q0=q)
        sim = _hold(planar, arm, q, params)
        assert sim.ok, sim.message
        hand = np.array([g1, g2])
        assert np.abs(sim.signals["tau"] - hand).max() <= 1e-9 * np.abs(hand).max() + 1e-12
        assert np.abs(sim.signals["q"] - q).max() < 1e-12  # held exactly: no motion
        assert not sim.flags["tau_sat"].any()
        # motor side: torque through the gear (50:1)
        assert np.allclose(sim.signals["motor_torque"][-1], hand / 50.0, rtol=1e-12)


def test_passive_free_motion_conserves_energy(planar):
    """No control, no friction: kinetic + potential energy (energy_fn) constant to 1e-6 of the largest
    kinetic energy over 3 s of a double pendulum's free fall (RK4 at 1 ms: about 1e-9 measured)."""
    arm = load_arm(PLANAR)
    dyn = build_dynamics(arm, coriolis=False)
    q0 = np.array([0.2, 0.5])
    params = dynamics_parameters(arm, SETTINGS.with_controller("passive"), q0=q0, friction=False)
    sim = _hold(planar, arm, q0, params, T=3.0)
    assert sim.ok, sim.message
    E = dyn.energy(sim.signals["q"], sim.signals["qd"])
    total = E.sum(axis=1)
    assert E[:, 0].max() > 5.0  # it really fell (tens of joules of kinetic energy)
    assert np.abs(sim.signals["tau"]).max() == 0.0
    assert np.abs(total - total[0]).max() <= 1e-6 * E[:, 0].max()
    # with the arm file's friction the same fall loses energy
    sim_f = _hold(planar, arm, q0, dynamics_parameters(arm, SETTINGS.with_controller("passive"), q0=q0), T=3.0)
    total_f = dyn.energy(sim_f.signals["q"], sim_f.signals["qd"]).sum(axis=1)
    assert total_f[-1] < total[0] - 1.0


def test_computed_torque_tracks_quintic_with_inverse_dynamics_torques(fmus):
    """Started on a quintic, computed torque keeps the arm on it and applies the CasADi inverse
    dynamics (id_fn: rotor inertia included) along the reference.

    Communication step h = 1 ms. The FMU holds the reference of t_k over a step (q, qd, qdd:
    second order), whose acceleration lags the quintic's by jerk x s, on average jerk h / 2; the
    error dynamics e'' + 2 omega e' + omega^2 e then settle at |e| <= max|jerk| h / (2 omega^2),
    and an output at t_k+1 (qdd_ref of t_k) differs from id_fn by O(M x jerk x h)."""
    arm = load_arm("apple6")
    dyn = build_dynamics(arm, coriolis=False)
    q0, q1 = np.array([0.1, 0.3, -0.4, 0.2, 0.5, 0.1]), np.array([0.9, -0.2, 0.2, -0.1, 0.9, 1.0])
    t, q, qd, qdd = quintic(q0, q1, 1.5, 1e-3)
    with DynamicsFMU(fmus["apple6"]) as f:
        sim = f.simulate(t, q, qd, qdd, dynamics_parameters(arm, SETTINGS, q0=q0), 1e-3)
    assert sim.ok, sim.message
    tau_id = dyn.inverse_dynamics(q, qd, qdd)
    jerk = 60.0 * np.abs(q1 - q0).max() / 1.5 ** 3  # largest jerk of the quintic (at its ends)
    assert np.abs(sim.signals["q"] - q).max() <= jerk * 1e-3 / (2 * SETTINGS.omega ** 2)
    assert np.abs(sim.signals["tau"] - tau_id).max() <= 2e-3 * np.abs(tau_id).max()
    # the plant equation holds exactly at the FMU's own states
    own = dyn.inverse_dynamics(sim.signals["q"], sim.signals["qd"], sim.signals["qdd"])
    assert np.abs(own - sim.signals["tau"]).max() < 1e-9
    assert not sim.flags["tau_sat"].any() and (sim.signals["sat_time"] == -1.0).all()


def test_pd_gravity_settles_on_a_posture(planar):
    """PD + gravity from a 0.2 rad offset: without friction it settles on the held posture (gravity
    exactly compensated); with the fixture's Coulomb friction F_c (not compensated) it stops within
    the band |e_i| <= F_c,i / kp_i, kp_i = M_ii(q_start) omega^2."""
    arm = load_arm(PLANAR)
    q_ref, q0 = np.array([0.4, -0.3]), np.array([0.6, -0.1])
    settings = SETTINGS.with_controller("pd_gravity")
    sim = _hold(planar, arm, q_ref, dynamics_parameters(arm, settings, q0=q0, friction=False), T=1.5)
    assert sim.ok, sim.message
    assert np.abs(sim.signals["q"][-1] - q_ref).max() < 1e-6
    assert np.abs(sim.signals["q"][0] - q_ref).max() > 0.1
    sim = _hold(planar, arm, q_ref, dynamics_parameters(arm, settings, q0=q0), T=1.5)
    kp = np.diag(build_dynamics(arm, coriolis=False).mass_matrix(q0)) * settings.omega ** 2
    band = np.array([m.coulomb for m in arm.dynamics.motors]) / kp
    assert (np.abs(sim.signals["q"][-1] - q_ref) <= band + 1e-6).all()


def test_saturation_flag_and_first_time(planar):
    """A peak torque below the gravity load: the flag rises, the torque is clamped at the peak and the
    first saturation time is the start; the other joint is unaffected. With the file's peaks: no flag."""
    arm = load_arm(PLANAR)
    q = np.array([0.3, -0.7])
    params = dynamics_parameters(arm, SETTINGS, q0=q)
    ok = _hold(planar, arm, q, params)
    assert not ok.flags["tau_sat"].any() and ok.signals["load"].max() < 1.0
    g2 = ok.signals["tau"][0, 1]
    params["tau_peak2"] = 0.5 * g2
    sim = _hold(planar, arm, q, params, T=0.3)
    assert sim.ok, sim.message
    assert sim.flags["tau_sat"][1:, 1].all() and not sim.flags["tau_sat"][:, 0].any()
    assert np.allclose(np.abs(sim.signals["tau"][:, 1]), 0.5 * g2)
    assert sim.signals["sat_time"][-1, 1] == 0.0 and sim.signals["sat_time"][-1, 0] == -1.0
    assert sim.signals["load"][:, 1].max() > 1.0
    assert sim.signals["q"][-1, 1] < q[1] - 0.01  # the weak joint sags
    # a saturation that starts mid-motion: a fast quintic of joint 1 against a peak of 25 N m
    t, Q, QD, QDD = quintic(np.array([0.0, 0.0]), np.array([1.5, 0.0]), 0.5, 0.01)
    params = dynamics_parameters(arm, SETTINGS, q0=Q[0])
    params["tau_peak1"] = 25.0
    sim = planar.simulate(t, Q, QD, QDD, params, 0.01)
    first = sim.signals["sat_time"][-1, 0]
    assert 0.0 < first < 0.25
    k = int(np.argmax(sim.flags["tau_sat"][:, 0]))
    assert sim.t[k - 1] <= first <= sim.t[k]  # within the step whose flag is the first (ends included)


def test_speed_limit_flag(planar):
    arm = load_arm(PLANAR)
    t, Q, QD, QDD = quintic(np.array([0.0, 0.0]), np.array([1.0, -1.0]), 1.0, 0.01)
    params = dynamics_parameters(arm, SETTINGS, q0=Q[0])
    assert not planar.simulate(t, Q, QD, QDD, params, 0.01).flags["speed_limit"].any()
    params["max_speed2"] = 1.0  # the quintic peaks at 1.875 rad/s
    sim = planar.simulate(t, Q, QD, QDD, params, 0.01)
    F = sim.flags["speed_limit"]
    assert F[:, 1].any() and not F[:, 0].any()
    assert np.abs(sim.signals["qd"][F[:, 1], 1]).max() > 1.0
    assert np.allclose(sim.signals["motor_speed"][:, 1], 50.0 * sim.signals["qd"][:, 1])


def test_fmi2_and_fmi3_give_identical_outputs(fmus):
    arm = load_arm(PLANAR)
    t, Q, QD, QDD = quintic(np.array([0.1, 0.2]), np.array([1.3, -0.8]), 0.6, 0.01)
    params = dynamics_parameters(arm, SETTINGS, q0=Q[0])
    params["tau_peak1"] = 30.0  # with a saturation episode
    with DynamicsFMU(fmus["planar2"]) as f2, DynamicsFMU(fmus["planar2_fmi3"]) as f3:
        a, b = f2.simulate(t, Q, QD, QDD, params, 0.01), f3.simulate(t, Q, QD, QDD, params, 0.01)
    assert a.ok and b.ok and a.flags["tau_sat"].any()
    for k in a.signals:
        assert np.array_equal(a.signals[k], b.signals[k]), k
    assert np.array_equal(a.pose, b.pose)
    for k in a.flags:
        assert np.array_equal(a.flags[k], b.flags[k]), k


@pytest.mark.parametrize("name, value, message", [
    ("controller", 5, "controller = 5; allowed 0 (passive), 1 (computed torque), 2 (PD + gravity)"),
    ("omega1", -1.0, "omega1 = -1 rad/s; must be > 0"),
    ("gear_ratio2", 0.0, "gear_ratio2 = 0; must be > 0"),
    ("rotor_inertia1", -1e-6, "rotor_inertia1 = -1e-06 kg m2; must be >= 0"),
    ("tau_peak2", float("nan"), "tau_peak2 = nan; must be > 0"),
    ("h_max", 0.0, "h_max = 0 s; must be >= 1e-09 s"),
])
def test_bad_parameter_is_refused_with_its_name(planar, name, value, message):
    arm = load_arm(PLANAR)
    params = dynamics_parameters(arm, SETTINGS, q0=[0.1, 0.2])
    params[name] = value
    sim = _hold(planar, arm, [0.1, 0.2], params)
    assert not sim.ok and message in sim.message, sim.message
    assert _hold(planar, arm, [0.1, 0.2], dynamics_parameters(arm, SETTINGS, q0=[0.1, 0.2])).ok  # reset works


def test_nan_input_is_refused_with_its_time(planar):
    arm = load_arm(PLANAR)
    t, Q, QD, QDD = quintic(np.array([0.0, 0.0]), np.array([0.5, 0.5]), 0.5, 0.01)
    QD[20, 1] = np.nan
    sim = planar.simulate(t, Q, QD, QDD, dynamics_parameters(arm, SETTINGS, q0=Q[0]), 0.01)
    assert not sim.ok and "input qd2_ref = nan is not finite at t = 0.2 s" in sim.message, sim.message


def test_torque_check_of_a_manifest_flags_the_fast_trajectory(fmus, tmp_path):
    """check_torques: a slow quintic passes, a fast one demands more than joint 1's 40 N m peak."""
    arm = load_arm(PLANAR)
    trajs = []
    for name, T in (("slow", 2.0), ("fast", 0.3)):
        t, q, qd, qdd = quintic(np.array([0.0, 0.0]), np.array([1.5, -0.5]), T, 0.01)
        cols = {"t": t} | {f"{v}{i + 1}": A[:, i] for v, A in (("q", q), ("qd", qd), ("qdd", qdd))
                           for i in range(arm.n)}
        header = list(cols)
        rows = np.column_stack([cols[c] for c in header])
        np.savetxt(tmp_path / f"{name}.csv", rows, delimiter=",", header=",".join(header), comments="")
        trajs.append({"name": name, "file": f"{name}.csv"})
    manifest = tmp_path / "manifest.json"
    manifest.write_text(json.dumps({"study": "fixture", "arm": PLANAR, "design": {}, "trajectories": trajs}))
    rec, sims = check_torques(manifest, {PLANAR: str(fmus["planar2"])}, SETTINGS, 0.01)
    slow, fast = rec["trajectories"]
    assert slow["passed"] and slow["max_peak_ratio"] < 1.0 and slow["first_saturation_s"] == [None, None]
    assert not fast["passed"] and fast["peak_ratio"][0] > 1.0 and fast["first_saturation_s"][0] is not None
    assert "joint(s) [1" in fast["reason"]
    assert slow["plant_difference_ratio"] < 1e-9
    table = torque_table([rec])
    assert list(table["joint"]) == [1, 2, 1, 2]
    assert table.loc[(table.trajectory == "fast") & (table.joint == 1), "joint_passed"].item() is False
    # joint 2 of the failed trajectory is within its limits, and says that its trajectory failed
    fast2 = table[(table.trajectory == "fast") & (table.joint == 2)].iloc[0]
    assert not fast2["trajectory_passed"] and "joint(s) [1" in fast2["trajectory_reason"]


def test_pd_gravity_matches_an_independent_scipy_integration(planar):
    """The FMU's controller, saturation, Cholesky and RK4 against scipy's DOP853 on the same equations
    (numpy controller, CasADi M, h, g), with the same input hold, through a saturation episode."""
    from scipy.integrate import solve_ivp

    arm = load_arm(PLANAR)
    dyn = build_dynamics(arm, coriolis=False)
    settings = SETTINGS.with_controller("pd_gravity")
    step = 0.01
    t, q, qd, qdd = quintic(np.array([0.2, -0.4]), np.array([1.2, 0.3]), 0.4, step)
    params = dynamics_parameters(arm, settings, q0=q[0], friction=False)
    params["tau_peak1"] = 30.0
    sim = planar.simulate(t, q, qd, qdd, params, step)
    assert sim.ok and sim.flags["tau_sat"][:, 0].any()
    J = np.diag(dyn.mass_matrix(q[0]))
    kp, kd = settings.omega ** 2, 2 * settings.zeta * settings.omega
    peak = np.array([30.0, arm.dynamics.motors[1].peak_torque])
    x, ref = np.concatenate([q[0], np.zeros(2)]), [q[0]]
    p, zero = arm.p0, np.zeros(2)
    for k in range(t.size - 1):
        def f(s, x, k=k):
            r, rd = q[k] + qd[k] * s + 0.5 * qdd[k] * s ** 2, qd[k] + qdd[k] * s
            g = np.asarray(dyn.gravity_fn(x[:2], p)).ravel()
            tau = np.clip(J * (kp * (r - x[:2]) + kd * (rd - x[2:])) + g, -peak, peak)
            M, h = np.asarray(dyn.mass_fn(x[:2], p)), np.asarray(dyn.rnea_fn(x[:2], x[2:], zero, p)).ravel()
            return np.concatenate([x[2:], np.linalg.solve(M, tau - h)])
        x = solve_ivp(f, (0.0, step), x, method="DOP853", rtol=1e-9, atol=1e-11).y[:, -1]
        ref.append(x[:2])
    assert np.abs(sim.signals["q"] - np.array(ref)).max() < 1e-7


def test_arm_without_motors_is_refused_before_any_job():
    from pipeline.core.config import ConfigError
    from pipeline.fmu.workflow import check_dynamics_arms

    check_dynamics_arms(["apple6", PLANAR], [{"arm": "tomato7"}], "config.yaml")
    bare = str(ROOT / "tests/fixtures/arms/prrrp_telescope_last.yaml")  # kinematics only
    with pytest.raises(ConfigError, match=r"my\.yaml\): field 'fmu_check\.dynamics\.arms\[1\]': arm .* has no motors"):
        check_dynamics_arms(["apple6", bare], [], "my.yaml")
