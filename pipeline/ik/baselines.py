"""IK baselines with the engine's interface: Peng et al.'s PSO, per-pose IPOPT, and a peer.

Each solver takes ``(kin, T, p, q0, seed, ...)`` for full-pose targets ``T`` (N, 4, 4) [m]
and returns a :class:`casadi_models.ik.IKResult`. Success is always judged from the true
errors of the returned posture (:func:`casadi_models.ik.pose_errors`), never from a
solver's own flag.

* :func:`solve_pso`: Peng et al. 2024, Section 2.2.2: 60 particles, inertia
  lambda = 0.5, c1 = c2 = 2 (Eq. 7-8), fitness Eq. 10 from the RPY angles of Eq. 9,
  threshold 1e-5, at most 200 iterations, joint limits of Eq. 4.
* :func:`solve_ipopt`: one ``casadi.nlpsol('ipopt')`` solve per pose, minimising the
  same residual as the engine within the joint limits, from the seed posture.
* :func:`solve_rtb`: roboticstoolbox-python's C++ ``ETS.ik_LM`` (if installed).
"""
from __future__ import annotations

import os
import time
from dataclasses import dataclass, replace
from pathlib import Path

import casadi as ca
import numpy as np

from casadi_models.ik import MIN_TARGETS_PER_THREAD, IKOptions, IKResult, pose_errors, pose_params, residual, threads_for
from casadi_models.kinematics import Kinematics
from pipeline.toolkit.sampling import rng_from


@dataclass(frozen=True)
class PSOOptions:
    """Peng et al. 2024, Section 2.2.2."""

    particles: int = 60
    inertia: float = 0.5       # lambda of Eq. 7
    c1: float = 2.0
    c2: float = 2.0
    threshold: float = 1e-5    # fitness of Eq. 10 [m + rad] at which the swarm stops
    max_iter: int = 200
    stop_at_threshold: bool = True


def rpy(R: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw (alpha, beta, gamma) of rotations ``R`` (..., 3, 3) [rad] (Peng et al. 2024, Eq. 9)."""
    beta = np.arctan2(-R[..., 2, 0], np.hypot(R[..., 0, 0], R[..., 1, 0]))
    alpha = np.arctan2(R[..., 1, 0], R[..., 0, 0])
    gamma = np.arctan2(R[..., 2, 1], R[..., 2, 2])
    return np.stack([alpha, beta, gamma], axis=-1)


def pso_fitness(F: np.ndarray, b1: np.ndarray, a1: np.ndarray) -> np.ndarray:
    """Eq. 10: |b1 - b0|_2 + |a1 - a0|_2 for tool poses ``F`` (k, 4, 4); positions in metres."""
    return np.linalg.norm(F[:, :3, 3] - b1, axis=1) + np.linalg.norm(rpy(F[:, :3, :3]) - a1, axis=1)


def pso_single(kin: Kinematics, T: np.ndarray, p: np.ndarray, rng: np.random.Generator,
               opts: PSOOptions, center: np.ndarray | None = None,
               spread: float = 0.0) -> tuple[np.ndarray, float, int]:
    """One PSO solve of a pose ``T`` (4, 4): best posture, its fitness and the iterations run.

    The swarm starts uniformly within the joint limits, or, with ``center`` (n,) [rad], uniformly
    within +-``spread`` [rad] of it (clipped to the limits): a solve started near a known posture.
    """
    lo, hi = kin.arm.joint_limits(p)
    m, n = opts.particles, kin.n
    b1, a1 = T[:3, 3], rpy(T[:3, :3])
    if center is None:
        x = lo + (hi - lo) * rng.random((m, n))
    else:
        x = np.clip(center + spread * (2 * rng.random((m, n)) - 1), lo, hi)
    u = np.zeros((m, n))
    pbest, pfit = x.copy(), pso_fitness(kin.fk(x, p), b1, a1)
    g = int(np.argmin(pfit))
    it = 0
    for it in range(1, opts.max_iter + 1):
        if opts.stop_at_threshold and pfit[g] < opts.threshold:
            it -= 1
            break
        r1, r2 = rng.random((m, n)), rng.random((m, n))
        u = opts.inertia * u + opts.c1 * r1 * (pbest - x) + opts.c2 * r2 * (pbest[g] - x)  # Eq. 7
        x = np.clip(x + u, lo, hi)  # Eq. 8 within the limits of Eq. 4
        fit = pso_fitness(kin.fk(x, p), b1, a1)
        better = fit < pfit
        pbest[better], pfit[better] = x[better], fit[better]
        g = int(np.argmin(pfit))
    return pbest[g].copy(), float(pfit[g]), it


def _result(kin: Kinematics, T: np.ndarray, p, Q: np.ndarray, iters: np.ndarray, tol: IKOptions) -> IKResult:
    pos, rot = pose_errors(kin, Q, T, p)
    N = len(Q)
    return IKResult(success=(pos <= tol.tol_pos_m) & (rot <= tol.tol_rot_rad), q=Q, pos_err_mm=pos * 1e3,
                    rot_err_rad=rot, iterations=np.asarray(iters, dtype=int), starts=np.ones(N, dtype=int),
                    free=np.zeros((N, 0)))


def solve_pso(kin: Kinematics, T: np.ndarray, p=None, q0=None, seed: int = 0,
              options: PSOOptions | None = None, tol: IKOptions | None = None) -> tuple[IKResult, np.ndarray]:
    """Seed 000's PSO on every pose; returns the result and the final fitness values (N,).

    ``q0`` is unused: the swarm starts uniformly within the joint limits (as in the paper).
    """
    opts, tol = options or PSOOptions(), tol or IKOptions()
    pv = kin.arm.p0 if p is None else kin.arm.design_vector(p)
    Q, fits, its = [], [], []
    for k, Tk in enumerate(np.asarray(T, dtype=float)):
        q, f, it = pso_single(kin, Tk, pv, rng_from(seed, "pso", k), opts)
        Q.append(q), fits.append(f), its.append(it)
    return _result(kin, T, pv, np.array(Q), np.array(its), tol), np.array(fits)


class IpoptSolver:
    """Per-pose IPOPT (``casadi.nlpsol``) on the engine's residual, built once per arm."""

    def __init__(self, kin: Kinematics, max_iter: int = 500, tol: float = 1e-14):
        z, p, c, e, _ = residual(kin, "pose")
        nlp = {"x": z, "p": ca.vertcat(p, c), "f": 0.5 * ca.sumsqr(e)}
        self.kin = kin
        self.solver = ca.nlpsol("ik_ipopt", "ipopt", nlp, {
            "print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes",
            "ipopt.max_iter": max_iter, "ipopt.tol": tol})

    def solve(self, T: np.ndarray, p=None, q0=None, tol: IKOptions | None = None) -> IKResult:
        """Solve each pose from ``q0`` (default mid-range)."""
        kin, tol = self.kin, tol or IKOptions()
        pv = kin.arm.p0 if p is None else kin.arm.design_vector(p)
        lo, hi = kin.arm.joint_limits(pv)
        Q0 = np.broadcast_to((lo + hi) / 2 if q0 is None else np.asarray(q0, float), (len(T), kin.n))
        Q, its = np.empty((len(T), kin.n)), np.empty(len(T), dtype=int)
        for k, c in enumerate(pose_params(T)):
            sol = self.solver(x0=Q0[k], p=np.concatenate([pv, c]), lbx=lo, ubx=hi)
            Q[k] = np.asarray(sol["x"]).ravel()
            its[k] = self.solver.stats()["iter_count"]
        return _result(kin, T, pv, Q, its, tol)


def solve_ipopt(kin: Kinematics, T: np.ndarray, p=None, q0=None, seed: int = 0,
                tol: IKOptions | None = None) -> IKResult:
    """Per-pose IPOPT; ``seed`` is unused (IPOPT is deterministic)."""
    return IpoptSolver(kin).solve(np.asarray(T, dtype=float), p, q0, tol)


def rtb_available() -> bool:
    """True if roboticstoolbox-python with its C++ extension imports."""
    try:
        import roboticstoolbox  # noqa: F401
    except Exception:  # any import failure means: no peer
        return False
    return True


def rtb_robot(kin: Kinematics, p=None):
    """A roboticstoolbox DHRobot of the arm at design ``p`` (tool offset along the last z)."""
    import roboticstoolbox as rtb
    from spatialmath import SE3

    arm = kin.arm
    pv = arm.p0 if p is None else arm.design_vector(p)
    lo, hi = arm.joint_limits(pv)
    mdh = arm.convention == "modified"
    links = []
    for i, j in enumerate(arm.joints):
        a, alpha, d, th = (arm.resolve(v, pv) for v in (j.a, j.alpha, j.d, j.theta))
        qlim = [lo[i], hi[i]]
        if j.type == "R":
            cls = rtb.RevoluteMDH if mdh else rtb.RevoluteDH
            links.append(cls(d=d, a=a, alpha=alpha, offset=th, qlim=qlim))
        else:
            cls = rtb.PrismaticMDH if mdh else rtb.PrismaticDH
            links.append(cls(theta=th, a=a, alpha=alpha, offset=d, qlim=qlim))
    return rtb.DHRobot(links, name=arm.name, tool=SE3.Tz(arm.tool_d))


def solve_rtb(kin: Kinematics, T: np.ndarray, p=None, q0=None, seed: int = 0, tol: IKOptions | None = None,
              ilimit: int = 30, slimit: int = 100, rtb_tol: float = 1e-12) -> tuple[IKResult, float]:
    """roboticstoolbox ``ETS.ik_LM`` per pose (``robot.ets()`` cached); returns the result and seconds.

    Its own success flag is ignored; success comes from our FK residual. Its random
    restarts use the toolbox's own generator, which ``seed`` does not control.
    """
    tol = tol or IKOptions()
    pv = kin.arm.p0 if p is None else kin.arm.design_vector(p)
    lo, hi = kin.arm.joint_limits(pv)
    ets = rtb_robot(kin, pv).ets()
    q0v = (lo + hi) / 2 if q0 is None else np.asarray(q0, float)
    T = np.asarray(T, dtype=float)
    Q, its = np.empty((len(T), kin.n)), np.empty(len(T), dtype=int)
    t0 = time.perf_counter()
    for k, Tk in enumerate(T):
        sol = ets.ik_LM(Tk, q0=q0v, ilimit=ilimit, slimit=slimit, tol=rtb_tol, joint_limits=True)
        Q[k], its[k] = sol.q, sol.iterations
    dt = time.perf_counter() - t0
    return _result(kin, T, pv, Q, its, tol), dt


# ----------------------------------------------------------------------------- benchmark

# Peng et al. 2024, Table 3: max iterations -> (duration per solve [s], mean fitness).
PAPER_TABLE3 = {50: (0.0177451, 0.011814449), 100: (0.035522, 0.002152122), 200: (0.0712329, 8.88414e-6),
                500: (0.1711181, 8.88413e-6), 1000: (0.3473645, 8.88413e-6), 5000: (1.7279665, 8.884129e-6)}


def reachable_targets(kin: Kinematics, n: int, seed: int, p=None) -> tuple[np.ndarray, np.ndarray]:
    """``n`` reachable full poses: FK of joint vectors drawn uniformly within the limits."""
    from pipeline.toolkit.sampling import sample_joints

    Q = sample_joints(kin.arm, n, rng_from(seed, "ik_targets", kin.arm.name), p)
    return kin.fk(Q, p), Q


def _row(arm: str, method: str, threads: int, res: IKResult, seconds: np.ndarray, n_timed: int) -> dict:
    """One benchmark row; ``seconds`` are per-solve times (or per-batch for the engine)."""
    per_solve = float(np.median(seconds)) / n_timed
    return {"arm": arm, "method": method, "threads": threads, "n_targets": int(res.success.size),
            "solves_per_s": 1.0 / per_solve, "median_us": per_solve * 1e6,
            "success_rate": res.success_rate,
            "max_pos_err_mm_success": float(res.pos_err_mm[res.success].max()) if res.success.any() else None,
            "max_rot_err_rad_success": float(res.rot_err_rad[res.success].max()) if res.success.any() else None,
            "median_iterations": float(np.median(res.iterations))}


def time_engine(kin: Kinematics, T: np.ndarray, seed: int, opts: IKOptions, repeats: int) -> tuple[IKResult, np.ndarray]:
    """Batch-solve ``T`` ``repeats`` times (after one warm-up that compiles); returns result, seconds per batch."""
    from casadi_models.ik import solve_ik

    solve_ik(kin, T[:2], seed=seed, options=opts)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = solve_ik(kin, T, seed=seed, options=opts)
        times.append(time.perf_counter() - t0)
    pos, rot = pose_errors(kin, res.q, T)  # re-check with the independent FK
    res.success = res.success & (pos <= opts.tol_pos_m) & (rot <= opts.tol_rot_rad)
    return res, np.array(times)


def _timed_each(fn, T: np.ndarray) -> tuple[list, np.ndarray]:
    out, times = [], []
    for k in range(len(T)):
        t0 = time.perf_counter()
        out.append(fn(k))
        times.append(time.perf_counter() - t0)
    return out, np.array(times)


@dataclass(frozen=True)
class Sizing:
    """How many targets a baseline solves: enough for the intervals it has to give (config ``ik.sizing``).

    A baseline is run on a seeded ``pilot`` of the targets first; from the pilot's spread the
    number needed for a ``ratio_rel_halfwidth`` (relative half-width of the distribution-free
    interval of its median solve time, which the speed ratio divides by) and a
    ``success_halfwidth`` (Wilson interval of its success rate) at ``confidence`` is computed,
    and the baseline runs on that many of the same seeded targets (at most its cap, e.g.
    ``ik.pso_targets``), re-estimating from all its solves until the number is reached. The final intervals come from all solves and are reported beside the values.
    """

    confidence: float = 0.95
    ratio_rel_halfwidth: float = 0.05
    success_halfwidth: float = 0.02
    pilot: int = 50

    @property
    def z(self) -> float:
        from statistics import NormalDist

        return NormalDist().inv_cdf(0.5 + self.confidence / 2)


def wilson_interval(k: int, n: int, z: float) -> tuple[float, float]:
    """Wilson score interval of a success rate k / n (n > 0)."""
    p, d = k / n, 1 + z * z / n
    c, h = (p + z * z / (2 * n)) / d, z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return float(max(0.0, c - h)), float(min(1.0, c + h))


def median_interval(x: np.ndarray, z: float) -> tuple[float, float]:
    """Distribution-free interval of the median (order statistics at n/2 -+ z sqrt(n)/2)."""
    x, n = np.sort(np.asarray(x, dtype=float)), len(x)
    j = int(np.clip(np.floor(n / 2 - z * np.sqrt(n) / 2), 0, n - 1))
    k = int(np.clip(np.ceil(n / 2 + z * np.sqrt(n) / 2), 0, n - 1))
    return float(x[j]), float(x[k])


def needed_for_success(k: int, n0: int, sz: Sizing) -> int:
    """Targets needed for the success rate's Wilson half-width, at the rate k / n0 seen so far
    (a function of seeded outcomes only, so the same on every machine and load)."""
    p = k / n0

    def wide(n: int) -> bool:                                         # the Wilson half-width at that rate
        lo_s, hi_s = wilson_interval(round(p * n), n, sz.z)
        return (hi_s - lo_s) / 2 > sz.success_halfwidth

    lo, hi = n0, n0
    while wide(hi) and hi < 10**7:
        lo, hi = hi, 2 * hi
    while hi - lo > 1:                                                # smallest n narrow enough
        mid = (lo + hi) // 2
        lo, hi = (mid, hi) if wide(mid) else (lo, mid)
    return max(n0, hi if wide(lo) else lo)


def needed_for_time(seconds: np.ndarray, sz: Sizing) -> int:
    """Solves needed for the median solve time's relative half-width, from the times so far
    (half-width ~ 1/sqrt(n)); a measured quantity, so it varies with the machine's load."""
    lo, hi = median_interval(seconds, sz.z)
    rel = (hi - lo) / 2 / float(np.median(seconds))
    return max(len(seconds), int(np.ceil(len(seconds) * (rel / sz.ratio_rel_halfwidth) ** 2)))


def sized_run(solve, success, cap: int, sz: Sizing) -> tuple[list, np.ndarray, dict]:
    """Solve targets 0, 1, ... (``solve(k)``, timed each) as many as :class:`Sizing` needs, at most ``cap``.

    Two samples of the same seeded target sequence, so that a load change moves only timings:
    the *counted* targets (success rate, errors, iterations) are as many as the success rate's
    interval needs, re-estimated from the outcomes each time the number is reached: a function of
    seeded outcomes alone, identical on every machine; the *timed* solves are at least those and as
    many more as the median time's interval needs (measured, so their number varies with load;
    the extra solves give times only). ``success(outputs)`` gives the success flags of solved
    outputs. Returns the counted outputs, the seconds of every timed solve and the sizing record.
    """
    pilot = min(cap, sz.pilot)
    out, secs = _timed_each(solve, np.arange(pilot))

    def extend(upto: int):
        nonlocal out, secs
        start = len(out)
        more, more_secs = _timed_each(lambda k: solve(start + k), np.arange(upto - start))
        out, secs = out + more, np.concatenate([secs, more_secs])

    need = needed_for_success(int(np.sum(success(out))), len(out), sz)
    while len(out) < min(cap, need):          # re-estimated from all counted outcomes so far
        extend(min(cap, need))
        need = max(need, needed_for_success(int(np.sum(success(out))), len(out), sz))
    n = len(out)
    counted = out[:n]
    need_t = needed_for_time(secs, sz)
    while len(out) < min(cap, need_t):        # timing only: re-estimated from all times so far
        extend(min(cap, need_t))
        need_t = max(need_t, needed_for_time(secs, sz))
    k = int(np.sum(success(counted)))
    t_lo, t_hi = median_interval(secs, sz.z)
    s_lo, s_hi = wilson_interval(k, n, sz.z)
    return counted, secs, {"pilot": pilot, "needed": int(need), "cap": int(cap), "n": int(n), "confidence": sz.confidence,
                           "n_timed": int(len(secs)), "needed_timed": int(need_t),
                           "median_s_interval": [t_lo, t_hi], "median_s_rel_halfwidth": (t_hi - t_lo) / 2 / float(np.median(secs)),
                           "success_interval": [s_lo, s_hi], "success_halfwidth": (s_hi - s_lo) / 2,
                           "target_ratio_rel_halfwidth": sz.ratio_rel_halfwidth, "target_success_halfwidth": sz.success_halfwidth}


def engine_rows(kin: Kinematics, n_targets: int, seed: int, opts: IKOptions, repeats: int, log=print,
                threads_list: tuple[int, ...] = (0, 1)) -> list[dict]:
    """The engine's rows of one arm on the benchmark's reachable targets, one per entry of
    ``threads_list``: 0 = all cores (the job's threads), 1 = one thread."""
    arm = kin.arm.name
    T, _ = reachable_targets(kin, n_targets, seed)
    rows = []
    for threads in threads_list:
        o = replace(opts, threads=threads)
        res, secs = time_engine(kin, T, seed, o, repeats)
        used = threads_for(threads, len(T))
        rows.append({**_row(arm, "engine (C LM)", used, res, secs, len(T)),
                     "solves_per_s_range": [len(T) / float(secs.max()), len(T) / float(secs.min())]})
        log(f"{arm}: engine threads={used}: {rows[-1]['solves_per_s']:.0f} solves/s, "
            f"success {rows[-1]['success_rate']:.4f}")
    return rows


def benchmark_arm(kin: Kinematics, n_targets: int, seed: int, opts: IKOptions, *, pso_targets: int,
                  ipopt_targets: int, rtb_targets: int, repeats: int, log=print,
                  sizing: Sizing | None = None, engine: list[dict] | None = None) -> list[dict]:
    """Every method on the same reachable targets of one arm; one row per method. The per-pose
    baselines run on the first targets, as many as ``sizing`` needs (the ``*_targets`` are caps).
    ``engine``: the arm's all-cores engine row(s), timed before (rule ik_engine, which holds every
    core the run gives it; this job, single-threaded, holds one); the one-thread row is then timed
    here, beside the baselines under the same conditions. None: every engine row timed here."""
    arm = kin.arm.name
    T, _ = reachable_targets(kin, n_targets, seed)
    if engine is None:
        rows = engine_rows(kin, n_targets, seed, opts, repeats, log)
    else:
        rows = [dict(r) for r in engine] + engine_rows(kin, n_targets, seed, opts, repeats, log, threads_list=(1,))
    sz = sizing or Sizing()
    ok = lambda Q, its, Tk: _result(kin, Tk, kin.arm.p0, Q, its, opts).success  # noqa: E731
    pso = PSOOptions()
    Tp = T[:pso_targets]
    out, secs, size = sized_run(lambda k: pso_single(kin, Tp[k], kin.arm.p0, rng_from(seed, "pso", k), pso),
                                lambda o: ok(np.array([x[0] for x in o]), [x[2] for x in o], Tp[:len(o)]), len(Tp), sz)
    res = _result(kin, Tp[:len(out)], kin.arm.p0, np.array([o[0] for o in out]), np.array([o[2] for o in out]), opts)
    rows.append({**_row(arm, "PSO", 1, res, secs, 1), "sizing": size})
    log(f"{arm}: PSO on {len(out)} counted targets, {size['n_timed']} timed (pilot {size['pilot']}): "
        f"{rows[-1]['median_us']:.0f} us per solve")
    ip = IpoptSolver(kin)
    Ti = T[:ipopt_targets]
    out, secs, size = sized_run(lambda k: ip.solve(Ti[k:k + 1], tol=opts),
                                lambda o: np.concatenate([x.success for x in o]), len(Ti), sz)
    res = _result(kin, Ti[:len(out)], kin.arm.p0, np.concatenate([o.q for o in out]),
                  np.concatenate([o.iterations for o in out]), opts)
    rows.append({**_row(arm, "IPOPT (casadi.nlpsol)", 1, res, secs, 1), "sizing": size})
    log(f"{arm}: IPOPT on {len(out)} counted targets, {size['n_timed']} timed (pilot {size['pilot']}): "
        f"{rows[-1]['median_us']:.0f} us per solve")
    if rtb_targets and rtb_available():
        Tr = T[:rtb_targets]
        ets = rtb_robot(kin).ets()
        lo, hi = kin.arm.joint_limits()
        out, secs, size = sized_run(lambda k: ets.ik_LM(Tr[k], q0=(lo + hi) / 2, ilimit=30, slimit=100, tol=1e-12,
                                                        joint_limits=True),
                                    lambda o: ok(np.array([x.q for x in o]), [x.iterations for x in o], Tr[:len(o)]),
                                    len(Tr), sz)
        res = _result(kin, Tr[:len(out)], kin.arm.p0, np.array([s.q for s in out]),
                      np.array([s.iterations for s in out]), opts)
        rows.append({**_row(arm, "roboticstoolbox ik_LM (C++)", 1, res, secs, 1), "sizing": size})
        log(f"{arm}: rtb ik_LM on {len(out)} targets: {rows[-1]['median_us']:.0f} us per solve")
    by = {r["method"]: r for r in rows}
    for r in rows:
        for key, base in (("pso", by["PSO"]), ("ipopt", by["IPOPT (casadi.nlpsol)"])):
            r[f"ratio_vs_{key}"] = r["solves_per_s"] / base["solves_per_s"]
            r[f"ratio_vs_{key}_interval"] = ratio_interval(r, base)
    return rows


def ratio_interval(r: dict, base: dict) -> list[float] | None:
    """Interval of the speed ratio r / base: the baseline's median-time interval (its sizing) and,
    for a batched engine row, the spread (min, max) of its timed repeats; None without a sizing."""
    size = base.get("sizing")
    if size is None:
        return None
    t_lo, t_hi = size["median_s_interval"]
    lo, hi = r.get("solves_per_s_range", [r["solves_per_s"]] * 2)
    if r is base:
        return [1.0, 1.0]
    mine = r.get("sizing")
    if mine is not None:                      # a per-pose method: its own median-time interval
        m_lo, m_hi = mine["median_s_interval"]
        lo, hi = 1.0 / m_hi, 1.0 / m_lo
    return [lo * t_lo, hi * t_hi]


def _cores() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def table3(kin: Kinematics, n_poses: int, iterations: list[int], seed: int, log=print) -> list[dict]:
    """Seed 000's Table 3: PSO time per solve and mean fitness against the iteration cap.

    Every iteration is run (no early stop at the threshold): the paper's durations grow
    in proportion to the cap, which only happens if the swarm runs to the cap.
    """
    T, _ = reachable_targets(kin, n_poses, seed + 1)
    # Poses outer, caps inner: a change of machine load during the loop slows every cap alike,
    # so the ratios of their times (the headline compares those) stay put. Each pose has
    # its own random stream, started afresh for every cap, so the order changes no result.
    # The CPU time of this process (process_time) is timed beside the wall time: other processes
    # on the machine stretch the wall time of a solve much more than its CPU time.
    fits_by, secs_by, cpu_by = ({m: [] for m in iterations} for _ in range(3))
    for k, Tk in enumerate(T):
        for m in iterations:
            opts = PSOOptions(max_iter=int(m), stop_at_threshold=False)
            t0, c0 = time.perf_counter(), time.process_time()
            _, f, _ = pso_single(kin, Tk, kin.arm.p0, rng_from(seed, "table3", k), opts)
            secs_by[m].append(time.perf_counter() - t0)
            cpu_by[m].append(time.process_time() - c0)
            fits_by[m].append(f)
    rows = []
    for m in iterations:
        fits, secs = fits_by[m], secs_by[m]
        paper = PAPER_TABLE3.get(int(m), (None, None))
        rows.append({"max_iterations": int(m), "duration_s": float(np.mean(secs)), "fitness_mean": float(np.mean(fits)),
                     "fitness_min": float(np.min(fits)), "paper_duration_s": paper[0], "paper_fitness": paper[1],
                     "cpu_s": float(np.mean(cpu_by[m])), "cpu_s_per_pose": [float(c) for c in cpu_by[m]]})
        log(f"Table 3: {m} iterations: {rows[-1]['duration_s']:.4f} s per solve, mean fitness {rows[-1]['fitness_mean']:.3g}")
    return rows


def table3_path(kin: Kinematics, n_paths: int, iterations: list[int], steps: int, spread: float, seed: int,
                start: str = "previous_solution", log=print) -> list[dict]:
    """Seed 000's Table 3 read as PSO along a path (Section 2.4: the desired posture "dynamically
    and incrementally approaches the target posture"), with the paper's swarm (60 particles,
    lambda = 0.5, c1 = c2 = 2) and every iteration run.

    Each of ``n_paths`` seeded paths goes in ``steps`` equal joint increments from a start
    posture q_s to a target posture q_t; the target pose of step k is FK(q_s + k (q_t - q_s) / steps),
    and its solve starts uniformly within +-``spread`` [rad] of the previous step's solution
    (``start = "previous_solution"``) or of the previous step's exact posture on the path
    (``"previous_exact"``: no error carried along); q_s for the first. The mean fitness is over
    all solves on the paths; ``fitness_final_mean`` over the paths' last targets.
    """
    if start not in ("previous_solution", "previous_exact"):
        raise ValueError(f"table3_path: start {start!r}; allowed previous_solution, previous_exact")
    _, Qs = reachable_targets(kin, n_paths, seed + 2)
    _, Qt = reachable_targets(kin, n_paths, seed + 3)
    p = kin.arm.p0
    rows = []
    for m in iterations:
        opts = PSOOptions(max_iter=int(m), stop_at_threshold=False)
        fits, final, secs = [], [], []
        for k in range(n_paths):
            rng = rng_from(seed, "table3_path", k)
            q = Qs[k]
            for s in range(1, steps + 1):
                T = kin.fk(Qs[k] + s / steps * (Qt[k] - Qs[k]), p)
                c = q if start == "previous_solution" else Qs[k] + (s - 1) / steps * (Qt[k] - Qs[k])
                t0 = time.perf_counter()
                q, f, _ = pso_single(kin, T, p, rng, opts, center=c, spread=spread)
                secs.append(time.perf_counter() - t0)
                fits.append(f)
            final.append(f)
        fits = np.array(fits)
        paper = PAPER_TABLE3.get(int(m), (None, None))
        rows.append({"max_iterations": int(m), "duration_s": float(np.mean(secs)), "fitness_mean": float(fits.mean()),
                     "fitness_median": float(np.median(fits)), "fitness_final_mean": float(np.mean(final)),
                     "below_threshold_share": float(np.mean(fits < PSOOptions().threshold)),
                     "start": start, "n_paths": n_paths, "steps": steps, "spread_deg": float(np.degrees(spread)),
                     "max_step_deg": float(np.degrees(np.abs(Qt - Qs).max() / steps)),
                     "paper_duration_s": paper[0], "paper_fitness": paper[1]})
        log(f"Table 3 along a path: {m} iterations: mean fitness {rows[-1]['fitness_mean']:.3g}, "
            f"{100 * rows[-1]['below_threshold_share']:.0f} % of solves below 1e-5")
    return rows


def load_average() -> list[float]:
    """1, 5 and 15 minute load averages (as `uptime` prints them)."""
    return [round(x, 2) for x in os.getloadavg()]


def _engine_options(cfg: dict) -> IKOptions:
    return IKOptions(tol_pos_m=cfg["tol_pos_m"], tol_rot_rad=cfg["tol_rot_rad"], max_iter=cfg["max_iter"],
                     restarts=cfg["restarts"])


def run_engine(arms: list[str], cfg: dict, seed: int, log=print) -> dict:
    """The engine on every core of the job (rule ik_engine, which holds them all): per arm, its
    all-cores row (:func:`engine_rows`), with the machine's load and cores."""
    from casadi_models.kinematics import kinematics

    load_before = load_average()
    rows = {arm: engine_rows(kinematics(arm), cfg["n_targets"], seed, _engine_options(cfg), cfg["repeats"], log,
                             threads_list=(0,))
            for arm in arms}
    return {"arms": list(arms), "rows": rows, "load_before": load_before, "cores": _cores()}


def run_benchmark(arms: list[str], cfg: dict, seed: int, log=print, engine: dict | None = None) -> dict:
    """The whole IK benchmark: per-arm method rows, the Table 3 reproduction, machine load.
    ``engine``: :func:`run_engine`'s result for the same arms and settings (rule ik_engine), whose
    all-cores rows are taken as they were timed there; None: every engine row is timed here."""
    from casadi_models.kinematics import kinematics

    if engine is not None and list(engine["arms"]) != list(arms):
        raise ValueError(f"IK benchmark: the engine timing is of arms {engine['arms']}, this run of {list(arms)}")
    opts = _engine_options(cfg)
    load_before = engine["load_before"] if engine is not None else load_average()
    sz = Sizing(**cfg.get("sizing", {}))
    rows = []
    for arm in arms:
        rows += benchmark_arm(kinematics(arm), cfg["n_targets"], seed, opts, pso_targets=cfg["pso_targets"],
                              ipopt_targets=cfg["ipopt_targets"], rtb_targets=cfg["rtb_targets"],
                              repeats=cfg["repeats"], log=log, sizing=sz,
                              engine=None if engine is None else engine["rows"][arm])
    t3 = table3(kinematics("tomato7"), cfg["table3_poses"], cfg["table3_iterations"], seed, log=log)
    pc = cfg.get("table3_path")
    t3p = [r for start in (pc["starts"] if pc else [])
           for r in table3_path(kinematics("tomato7"), cfg["table3_poses"], pc["iterations"], pc["steps"],
                                np.radians(pc["spread_deg"]), seed, start, log=log)]
    return {"arms": list(arms), "rows": rows, "table3": t3, "table3_path": t3p, "load_before": load_before,
            "load_after": load_average(), "cores": engine["cores"] if engine is not None else _cores(),
            "options": opts.__dict__}


def plot_table3(rows: list[dict], path: str | Path, path_rows: list[dict] | None = None) -> None:
    """Figure of Peng et al.'s Table 3: PSO duration and mean fitness against the iteration cap
    (``path_rows``: the reading along a path, :func:`table3_path`)."""
    from pipeline.core.plotting import STUDY_COLOURS, plt, save

    it = [r["max_iterations"] for r in rows]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(6.7, 4.4), layout="constrained")
    a1.loglog(it, [r["duration_s"] for r in rows], "o-", color=STUDY_COLOURS["ik"], label="ours")
    a2.loglog(it, [r["fitness_mean"] for r in rows], "o-", color=STUDY_COLOURS["ik"], label="ours (mean)")
    a2.loglog(it, [r["fitness_min"] for r in rows], "^--", color=STUDY_COLOURS["ik"], alpha=0.6, label="ours (best pose)")
    paper = [(r["max_iterations"], r["paper_duration_s"], r["paper_fitness"]) for r in rows if r["paper_duration_s"]]
    if paper:
        a1.loglog([p[0] for p in paper], [p[1] for p in paper], "s--", color="k", label="Peng et al. 2024, Table 3")
        a2.loglog([p[0] for p in paper], [p[2] for p in paper], "s--", color="k", label="Peng et al. 2024, Table 3")
    if path_rows:
        for start, colour in (("previous_solution", "tab:orange"), ("previous_exact", "tab:green")):
            rs = [r for r in path_rows if r.get("start", "previous_solution") == start]
            if rs:
                a2.loglog([r["max_iterations"] for r in rs], [r["fitness_mean"] for r in rs], "d-", color=colour,
                          label=f"ours along a path, near the {start.replace('_', ' ')} (mean)")
    a2.axhline(PSOOptions().threshold, color="grey", lw=0.8, ls=":", label="threshold 1e-5")
    a1.set(xlabel="maximum PSO iterations [-]", ylabel="time per IK solve [s]", title="PSO duration (tomato7)")
    a2.set(xlabel="maximum PSO iterations [-]", ylabel="fitness, Eq. 10 [m + rad]", title="PSO fitness (tomato7)")
    for ax in (a1, a2):
        ax.set_xticks(it, [str(m) for m in it])
        ax.minorticks_off()
    handles, labels = a2.get_legend_handles_labels()
    h1, l1 = a1.get_legend_handles_labels()
    extra = [(h, lab) for h, lab in zip(h1, l1) if lab not in labels]
    fig.legend(handles + [h for h, _ in extra], labels + [lab for _, lab in extra], fontsize=7, ncol=2,
               loc="outside lower center")  # one legend below both: the series are the same
    save(fig, path)


METHOD = """
The same seeded reachable full-pose targets (FK of random joint vectors within the limits) are
solved for each arm by our batched IK engine (CasADi-generated residual and Jacobian, a C
Levenberg-Marquardt driver with joint limits clamped at every step, OpenMP over the batch, seeded
restarts for failures only), by the particle swarm of Peng et al. 2024 (60 particles, Eq. 7-10),
by per-pose IPOPT and by roboticstoolbox's ik_LM. Success is judged for every method from the
true position and rotation error of the returned joints. Table 3 of Peng et al. (PSO time and
fitness against the iteration cap) is re-run on seeded poses. The engine's rate on every core is
timed in a job that holds them all; its one-thread rate and the single-threaded baselines are
timed in a job that holds one core, beside whatever job the run puts on the others.
"""

ASSUMPTIONS = (
    "PSO fitness (Peng et al. 2024, Eq. 10): position difference in metres plus the difference of the "
    "Eq. 9 RPY angles in radians, both as 2-norms; the paper gives no units.",
    "PSO: particles start uniformly within the Eq. 4 limits with zero velocity, r1 and r2 are drawn per "
    "particle and joint, positions leaving the limits are clipped to them; the paper does not say.",
    "PSO baseline stops when the best fitness drops below 1e-5; the Table 3 reproduction runs every "
    "iteration, because the paper's durations grow in proportion to the iteration cap.",
    "Table 3 poses: the paper's five poses are not given; we use FK of seeded random joint vectors.",
    "Table 3 is also read as PSO along a path (Section 2.4: the desired posture 'dynamically and incrementally "
    "approaches the target posture'): seeded start-to-target joint paths in equal steps, each solve's swarm drawn "
    "within +-spread of the previous solution (config ik.table3_path; the spread is ours, not the paper's); the "
    "paper's swarm parameters are unchanged. The random-start reading stays the first Table 3 row set.",
    "Success for every method: true position error <= tol_pos_m and rotation angle of R_t^T R <= tol_rot_rad, "
    "recomputed with our FK from the returned joints (solver flags ignored).",
    "IPOPT and roboticstoolbox start from the joint mid-range; the engine too, with seeded restarts on failure.",
)


def _find(rows: list[dict], arm: str, method: str) -> dict | None:
    for r in rows:
        if r["arm"] == arm and r["method"].startswith(method):
            return r
    return None


def cap_time_ratio(t3: dict[int, dict], cap: int) -> tuple[int, float, float] | None:
    """(base cap, our time ratio cap / base, the paper's) for the smallest cap below ``cap``
    with a published duration, or None.

    Ours is the median over the poses of the ratio of the CPU times of the two solves of one
    pose, which table3 runs one right after the other: a change of the machine's load between
    poses cancels, and the CPU time is stretched far less than the wall time by other processes.
    """
    base = min((m for m in t3 if m < cap and t3[m].get("paper_duration_s")), default=None)
    if cap not in t3 or base is None or not t3[cap].get("paper_duration_s"):
        return None
    hi, lo = t3[cap].get("cpu_s_per_pose"), t3[base].get("cpu_s_per_pose")
    if hi and lo and min(lo) > 0:
        ours = float(np.median(np.asarray(hi) / np.asarray(lo)))
    elif t3[base]["duration_s"] > 0:  # a result written before the CPU times were recorded
        ours = t3[cap]["duration_s"] / t3[base]["duration_s"]
    else:
        return None
    return base, ours, t3[cap]["paper_duration_s"] / t3[base]["paper_duration_s"]


def ratio_note(e: dict, base: dict | None, key: str) -> str:
    """The speed ratio's interval and the baseline's sample size, for a headline note."""
    ci, size = e.get(f"{key}_interval"), (base or {}).get("sizing")
    if not ci or not size:
        return ""
    return (f"{100 * size['confidence']:.0f} % interval [{ci[0]:.4g}, {ci[1]:.4g}] (baseline's median solve time "
            f"+-{100 * size['median_s_rel_halfwidth']:.1f} % on {size.get('n_timed', size['n'])} timed solves of the seeded "
            f"targets: pilot {size['pilot']}, needed {size.get('needed_timed', size['needed'])} for "
            f"+-{100 * size['target_ratio_rel_halfwidth']:g} %, cap {size['cap']}; "
            "engine: range of its timed repeats)")


def success_note(base: dict) -> str:
    """The Wilson interval of a baseline's success rate, for a headline note."""
    size = base.get("sizing")
    if not size:
        return ""
    lo, hi = size["success_interval"]
    return (f"{100 * size['confidence']:.0f} % Wilson interval [{lo:.4f}, {hi:.4f}] on {size['n']} targets "
            f"(+-{100 * size['success_halfwidth']:.1f} pp; target +-{100 * size['target_success_halfwidth']:g} pp)")


def headlines(result: dict) -> list:
    """Headline rows of results/ik/summary.json."""
    from pipeline.core.summary import Headline

    rows, t3 = result["rows"], {r["max_iterations"]: r for r in result["table3"]}
    out = []
    if 200 in t3:
        r = t3[200]
        below = "below" if r["fitness_min"] < PSOOptions().threshold else "above"
        out += [
            Headline("PSO time per IK solve, 200 iterations (tomato7, Table 3)", "s", r["paper_duration_s"],
                     r["duration_s"], f"{r['duration_s'] / r['paper_duration_s']:.2f} x the paper's time: our "
                     "NumPy swarm (FK of all 60 particles in one CasADi call) on this machine; the paper states "
                     "neither hardware nor implementation. No tolerance: an absolute time measures the machine "
                     "and its load; the ratio row below is compared instead"),
            Headline("PSO mean fitness after 200 iterations (Table 3)", "m + rad", r["paper_fitness"],
                     r["fitness_mean"], f"best of our poses {r['fitness_min']:.3g}, {below} the 1e-5 threshold: "
                     "the swarm as specified collapses early on random reachable poses; the paper's poses and "
                     "fitness units are not given, and its near-identical 8.884e-6 for five poses is unexplained"),
        ]
    ratio = cap_time_ratio(t3, 200)
    if ratio is not None:
        base, ours, paper = ratio
        out.append(Headline(f"PSO time per IK solve ratio, 200 / {base} iterations (tomato7, Table 3)", "-", paper,
                            ours, "the paper's durations grow in proportion to the iteration cap; ours: median over "
                            "the poses of the CPU-time ratio of two solves of the same pose run one after the other "
                            "(every iteration run, no early stop)"))
    for r in result.get("table3_path", []):
        m = r["max_iterations"]
        out.append(Headline(f"PSO mean fitness after {m} iterations, reading: along a path, started near the "
                            f"{r['start'].replace('_', ' ')} (Table 3)", "m + rad",
                            r["paper_fitness"], r["fitness_mean"],
                            f"{r['n_paths']} seeded paths x {r['steps']} steps (largest joint step "
                            f"{r['max_step_deg']:.1f} deg), swarm within +-{r['spread_deg']:g} deg of the previous "
                            f"solution; {100 * r['below_threshold_share']:.0f} % of solves below 1e-5, median "
                            f"{r['fitness_median']:.3g}, last targets {r['fitness_final_mean']:.3g}"
                            + (f"; random start (the default reading): {t3[m]['fitness_mean']:.3g}" if m in t3 else "")))
    for arm in result.get("arms", ["tomato7", "apple6"]):
        engines = [r for r in rows if r["arm"] == arm and r["method"].startswith("engine")]
        if not engines:
            continue
        e, e1 = engines[0], engines[-1]  # all cores first, then one thread (benchmark_arm)
        pso, rtb = _find(rows, arm, "PSO"), _find(rows, arm, "roboticstoolbox")
        out += [
            Headline(f"engine success rate, reachable full poses ({arm}, errors <= 1e-5 m and 1e-5 rad)", "-",
                     None, e["success_rate"], ""),
            Headline(f"engine full-pose solves per second ({arm}, all cores: {e['threads']} "
                     f"thread{'s' if e['threads'] != 1 else ''})", "1/s", None, e["solves_per_s"],
                     f"threads as the engine picks them for {e['n_targets']} targets (one per "
                     f"{MIN_TARGETS_PER_THREAD} target starts, at most the cores); load average before the run "
                     f"{result['load_before']}"),
            Headline(f"engine full-pose solves per second ({arm}, 1 thread)", "1/s", None, e1["solves_per_s"], ""),
            Headline(f"PSO success rate ({arm}, same tolerance)", "-", None, pso["success_rate"],
                     success_note(pso)),
            Headline(f"engine speed-up over Peng et al.'s PSO ({arm})", "-", None, e["ratio_vs_pso"],
                     ratio_note(e, pso, "ratio_vs_pso")),
            Headline(f"engine speed-up over per-pose IPOPT ({arm})", "-", None, e["ratio_vs_ipopt"],
                     ratio_note(e, _find(rows, arm, "IPOPT"), "ratio_vs_ipopt")),
        ]
        if rtb is not None:
            out.append(Headline(f"engine speed-up over roboticstoolbox ik_LM ({arm})", "-", None,
                                e["solves_per_s"] / rtb["solves_per_s"], "peer is single-threaded, per-pose calls"))
    from pipeline.core.summary import with_tolerances

    from pipeline.core.summary import with_primary

    return with_primary(with_tolerances(out, IK_TOLERANCES, strict=False), IK_PRIMARY, strict=False)


# Tolerances, stated before looking at our values (pipeline.core.summary.with_tolerances).
IK_TOLERANCES = {
    # Timings decide no verdict on their own: the absolute time carries no tolerance, the ratio
    # of two caps timed in the same job does.
    "PSO time per IK solve ratio": ("50%", "durations proportional to the cap; a fixed set-up per solve lowers "
                                    "the ratio, and on a shared 2-core machine the CPU-time ratio of two solves "
                                    "moved between 2.2 and 3.8 under changing load"),
    "PSO mean fitness after": (1e-5, "the paper's own convergence threshold (Section 2.4)"),
}


# Primary rows, most important first (pipeline.core.summary.with_primary).
IK_PRIMARY_RULE = ("Primary: Table 3's PSO fitness and time ratio at 200 iterations (the paper's numbers) and the "
                   "engine's success rate and speed-up over the paper's PSO. Not primary: the along-a-path reading of "
                   "Table 3, absolute times (they measure the machine) and the other peers' speed-ups.")
IK_PRIMARY = ("PSO mean fitness after 200 iterations (Table 3)$", "PSO time per IK solve ratio",
              "engine success rate", "engine speed-up over Peng")


def csv_row(r: dict) -> dict:
    """A benchmark row flattened for the CSV: intervals as lo/hi columns, the sizing as its numbers."""
    out = {k: v for k, v in r.items() if not isinstance(v, (dict, list))}
    for k, v in r.items():
        if isinstance(v, list) and len(v) == 2:
            out[f"{k}_lo"], out[f"{k}_hi"] = v
    size = r.get("sizing") or {}
    for k in ("pilot", "needed", "cap", "n_timed", "needed_timed", "median_s_rel_halfwidth", "success_halfwidth"):
        if k in size:
            out[f"sizing_{k}"] = size[k]
    if "success_interval" in size:
        out["success_rate_lo"], out["success_rate_hi"] = size["success_interval"]
    return out


def write_benchmark(result: dict, csv_path, json_path, table3_path, summary_path, *, config_name: str,
                    seed: int, runtime_s: float, table3_path_csv=None) -> None:
    """benchmark.csv / .json, table3.csv, table3_path.csv (Table 3 along a path) and the ik summary.json."""
    import json

    import pandas as pd

    from pipeline.core.summary import write_summary

    pd.DataFrame([csv_row(r) for r in result["rows"]]).to_csv(csv_path, index=False)
    pd.DataFrame([{k: v for k, v in r.items() if k != "cpu_s_per_pose"} for r in result["table3"]]).to_csv(
        table3_path, index=False)
    if table3_path_csv is not None:
        pd.DataFrame(result.get("table3_path", [])).to_csv(table3_path_csv, index=False)
    Path(json_path).write_text(json.dumps(result, indent=2, default=float) + "\n")
    write_summary(summary_path, study="ik", config_name=config_name, seed=seed, runtime_s=runtime_s,
                  headline=headlines(result), details={k: result.get(k) for k in ("rows", "table3", "table3_path", "load_before",
                                                                               "load_after", "cores", "options")},
                  assumptions=ASSUMPTIONS, method=METHOD, primary_rule=IK_PRIMARY_RULE)
