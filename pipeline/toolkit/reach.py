"""Posture-free reachability of one design on a set of targets, through the batched IK
engine (:func:`casadi_models.ik.solve_ik`). One implementation for every study.

A target is a tool frame ``T`` (4 x 4, base frame) that may turn by a free angle ``phi``
about an axis of its own frame (:class:`casadi_models.ik.AxisFreeTarget`). The search
widens in bands ``|phi| <= b_1 < b_2 < ...``: a target is solved in the first band that
admits a solution, so the achieved ``|phi|`` is at most that band's bound (tomato_harvest's
continuous version of Peng et al. 2024, Algorithm 1). A target counts as *reached* when it
is solved with ``|phi|`` within the acceptable bound; a target no band solves gets the
deviation budget ``unsolved_deviation`` (Eq. 11: alpha = 0, i.e. 90 deg).

A band's batch holds only the targets no narrower band solved that pass the optional
``prefilter`` (a necessary condition for a solution, e.g. :func:`spherical_wrist_filter`).
``q0`` warm-starts the first start of every target (e.g. a nearby design's postures).

Escalation (:class:`Escalation`, :func:`escalate`): after that first pass, only the targets
still not reached get more starts, until a stated budget of IK starts per target: first the
postures of their nearest solved neighbours, then the previous design's postures (where the
caller has them), then seeded random postures in doubling rounds. Every random start is turned
about the arm's base axis (where the arm has one: the first revolute joint, with only
prismatic joints along that axis before it) so that the tool points at the target's azimuth:
the analytic sub-solution of the waist angle. A target beyond the design's largest reach
(:func:`largest_reach`) or rejected by the pre-filter in every band it could still improve in
is *settled* (no solution exists); a target not reached when the budget is spent is
*unsettled*, and then the reached share is a lower bound (:attr:`Reach.unsettled`).
"""
from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import Any, Callable, Generator, Mapping, Sequence

import numpy as np

from casadi_models.ik import AxisFreeTarget, IKOptions, IKResult, PackedTarget, solve_ik
from casadi_models.kinematics import Kinematics

Y_AXIS = (0.0, 1.0, 0.0)

# (targets (M, 4, 4), band [rad]) -> (M,) bool: False only where no solution exists in the band.
# A pre-filter may also have ``bands(T, bands) -> (B, M) bool``: every band in one call.
Prefilter = Callable[[np.ndarray, float], np.ndarray]


def prefilter_bands(prefilter: Prefilter, T: np.ndarray, bands: Sequence[float]) -> np.ndarray:
    """(len(bands), M) bool: ``prefilter`` of targets ``T`` in each band, in one call where the
    pre-filter has a ``bands`` method (the work that does not depend on the band done once)."""
    many = getattr(prefilter, "bands", None)
    if many is not None:
        return many(T, bands)
    return np.array([prefilter(T, b) for b in bands]).reshape(len(bands), len(T))


@dataclass(frozen=True)
class PostureFree:
    """How the free angle is searched. Angles [rad]."""

    axis: tuple[float, float, float]   # free rotation axis in the target frame
    bands: tuple[float, ...]           # widening bounds of |phi|
    acceptable: float                  # |phi| bound of a reached target
    options: IKOptions
    unsolved_deviation: float = math.pi / 2  # deviation counted for a target no band solves

    def __post_init__(self):
        if not self.bands or any(b2 <= b1 for b1, b2 in zip(self.bands, self.bands[1:])):
            raise ValueError(f"posture-free search: bands {list(self.bands)} must be strictly increasing")


@dataclass(frozen=True)
class Reach:
    """Per-target outcome for one design: achieved phi [rad] (NaN if unsolved), postures q."""

    phi: np.ndarray
    q: np.ndarray
    acceptable: float | np.ndarray
    unsolved_deviation: float = math.pi / 2
    band: np.ndarray | None = None  # index of the search band each target was solved in (-1: unsolved)
    starts: np.ndarray | None = None     # escalation: extra IK starts spent per target (None: no escalation)
    excluded: np.ndarray | None = None   # targets proven unreachable (reach bound, pre-filter)
    # collision check (pipeline.toolkit.collision_reach; None: not checked): per target the
    # clearance [m] of its best posture (NaN if not reached) and that posture q_free
    clearance: np.ndarray | None = None
    q_free: np.ndarray | None = None

    @property
    def collision_free(self) -> np.ndarray:
        """Reached with a posture whose bodies clear every obstacle by its margin (all reached
        targets when no collision check ran)."""
        if self.clearance is None:
            return self.reachable
        return self.reachable & (np.nan_to_num(self.clearance, nan=-np.inf) >= 0.0)

    @property
    def collision_free_reachability(self) -> float:
        return float(np.mean(self.collision_free))

    @property
    def unsettled(self) -> int:
        """Targets not reached although no necessary condition excludes them: while > 0 the
        reached share is a lower bound (0 without escalation data: unknown)."""
        if self.excluded is None:
            return 0
        return int(np.sum(~self.reachable & ~self.excluded))

    @property
    def solved(self) -> np.ndarray:
        return np.isfinite(self.phi)

    @property
    def eps(self) -> np.ndarray:
        """The free angle under tomato_harvest's name (Peng et al. 2024, Eq. 2: eps = 90 deg - alpha)."""
        return self.phi

    @property
    def reachable(self) -> np.ndarray:
        """Solved with |phi| within the acceptable bound."""
        return self.solved & (np.abs(np.nan_to_num(self.phi, nan=np.inf)) <= self.acceptable + 1e-9)

    @property
    def alpha_deg(self) -> np.ndarray:
        """Margin left of the deviation budget: U - |phi| [deg] (Peng et al.'s picking angle
        alpha_n = 90 - |eps_n| for U = 90 deg); 0 for unsolved targets."""
        U = math.degrees(self.unsolved_deviation)
        return np.where(self.solved, U - np.degrees(np.abs(np.nan_to_num(self.phi))), 0.0)

    @property
    def sigma_deg(self) -> float:
        """Mean deviation U - alpha_n [deg] (Peng et al. 2024, Eq. 11)."""
        return float(np.mean(math.degrees(self.unsolved_deviation) - self.alpha_deg))

    @property
    def reachability(self) -> float:
        return float(np.mean(self.reachable))


@dataclass(frozen=True)
class Escalation:
    """Extra IK starts for the targets a first pass did not reach (module docstring).

    ``max_starts``: budget of extra starts per target (0: no escalation); ``neighbours``: the
    postures of that many nearest solved targets are tried first (one start each);
    ``first_round``: random starts of the first random round, doubled each round;
    ``align_base``: turn every start about the arm's base axis towards the target."""

    max_starts: int = 32
    neighbours: int = 4
    first_round: int = 8
    align_base: bool = True

    def __post_init__(self):
        for k, lo in (("max_starts", 0), ("neighbours", 0), ("first_round", 1)):
            v = getattr(self, k)
            if isinstance(v, bool) or not isinstance(v, int) or v < lo:
                raise ValueError(f"reach escalation: {k} = {v!r}; allowed: an integer >= {lo}")


def largest_reach(arm, p: np.ndarray) -> float:
    """Upper bound of the base-to-tool distance [m] of design ``p`` over the joint ranges: the sum
    over the DH rows of sqrt(a^2 + d^2) (d with a prismatic joint's variable at the end of its
    range farther from 0) plus |tool d|; inf for a general (URDF) chain."""
    if arm.convention not in ("standard", "modified"):
        return math.inf
    lo, hi = arm.joint_limits(p)
    s = 0.0
    for i, j in enumerate(arm.joints):
        a, d = arm.resolve(j.a, p), arm.resolve(j.d, p)
        if j.type == "P":
            d = max(abs(d + lo[i]), abs(d + hi[i]))
        s += math.hypot(a, d)
    return s + abs(arm.tool_d)


def beyond_reach(kin: Kinematics, T: np.ndarray, p: np.ndarray) -> np.ndarray:
    """(N,) True where the target's position lies beyond :func:`largest_reach` (no solution)."""
    norms = _per_targets(T, "norms", lambda: np.linalg.norm(T[:, :3, 3], axis=1))
    return norms > largest_reach(kin.arm, p) * (1 + 1e-9) + 1e-12


_AXES: dict[tuple, tuple[int, np.ndarray] | None] = {}


def base_axis(kin: Kinematics, p: np.ndarray) -> tuple[int, np.ndarray] | None:
    """(joint index, unit axis) of the arm's base axis at design ``p``, or None: the first revolute
    joint, if every joint before it is prismatic along its axis and the axis line is fixed in
    the base frame (checked at seeded random postures). Turning that joint turns the whole
    chain after it rigidly about the line, so the tool's azimuth about it is the joint angle
    plus a constant: the waist's analytic sub-solution."""
    key = (id(kin), tuple(np.round(p, 12)))
    if key in _AXES:
        return _AXES[key]
    arm, out = kin.arm, None
    j = next((i for i, jt in enumerate(arm.joints) if jt.type == "R"), None)
    if j is not None and arm.convention in ("standard", "modified"):
        lo, hi = arm.joint_limits(p)
        Q = np.random.default_rng(0).uniform(lo, hi, (4, kin.n))
        F = kin.frames(Q, p)[:, j if arm.convention == "standard" else j + 1]
        z, o = F[:, :3, 2], F[:, :3, 3]
        off = o - o[:1]
        line = off - np.einsum("ni,i->n", off, z[0])[:, None] * z[0]
        prism_ok = all(abs(abs(float(np.dot(kin.frames(Q[:1], p)[0, i if arm.convention == "standard" else i + 1, :3, 2],
                                            z[0]))) - 1) < 1e-9 for i in range(j))
        if np.allclose(z, z[0], atol=1e-9) and np.allclose(line, 0, atol=1e-9) and prism_ok:
            out = (j, z[0] / np.linalg.norm(z[0]), o[0])
    if len(_AXES) > 256:
        _AXES.clear()
    _AXES[key] = out
    return out


def align_to_targets(kin: Kinematics, p: np.ndarray, q0: np.ndarray, X: np.ndarray) -> np.ndarray:
    """Starts ``q0`` (N, n) with the base-axis joint turned so that the tool's azimuth about that
    axis equals the targets' ``X`` (N, 3) [m] (:func:`base_axis`); wrapped by 2 pi into the
    joint's range where that helps, else clipped. Unchanged for an arm without a base axis."""
    ax = base_axis(kin, p)
    if ax is None or len(q0) == 0:
        return q0
    j, u, o = ax
    x = kin.tool_positions(q0, p)
    vx, vt = x - o, X - o
    vx -= np.einsum("ni,i->n", vx, u)[:, None] * u
    vt -= np.einsum("ni,i->n", vt, u)[:, None] * u
    w = np.empty_like(vx)  # vx x vt, with np.cross's products and differences
    w[:, 0] = vx[:, 1] * vt[:, 2] - vx[:, 2] * vt[:, 1]
    w[:, 1] = vx[:, 2] * vt[:, 0] - vx[:, 0] * vt[:, 2]
    w[:, 2] = vx[:, 0] * vt[:, 1] - vx[:, 1] * vt[:, 0]
    delta = np.arctan2(np.einsum("ni,ni->n", w, np.broadcast_to(u, vx.shape)), np.einsum("ni,ni->n", vx, vt))
    lo, hi = kin.arm.joint_limits(p)
    qj = q0[:, j] + delta
    qj = np.where(qj > hi[j], qj - 2 * np.pi, qj)
    qj = np.where(qj < lo[j], qj + 2 * np.pi, qj)
    out = q0.copy()
    out[:, j] = np.clip(qj, lo[j], hi[j])
    return out


@lru_cache(maxsize=4096)
def _round_seed(seed: int, rounds: int) -> int:
    """The restart seed of an escalation's ``rounds``-th request (the same for every design)."""
    return int(np.random.SeedSequence([seed, 0xE5CA1A7E, rounds]).generate_state(1, np.uint64)[0] & (2**63 - 1))


# (indices into the open candidates, starts (k, n), restarts, seed) -> (ok (k,), starts used (k,))
Attempt = Callable[[np.ndarray, np.ndarray, int, int], tuple[np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class Request:
    """One engine call an escalation step asks for: open candidates ``loc``, their first starts
    ``q0`` (k, n), ``restarts`` further seeded random starts each, restart ``seed``."""

    loc: np.ndarray
    q0: np.ndarray
    restarts: int
    seed: int


def escalation_steps(kin: Kinematics, p: np.ndarray, X: np.ndarray, esc: Escalation, seed: int,
                     solved_X: np.ndarray, solved_q: np.ndarray, q_prev: np.ndarray | None = None,
                     budget: np.ndarray | None = None) -> Generator[list[Request], list[tuple[np.ndarray, np.ndarray]], np.ndarray]:
    """The escalation of :func:`escalate` as a generator: it yields the engine calls of one step
    (a list of :class:`Request`), is sent their outcomes ((ok, starts used) per request) and
    returns the starts used per target. Driving the steps of many designs together
    (:func:`drive`) puts their requests of one step into one engine call; each request's
    outcome does not depend on the others, so every design gets what it gets alone."""
    n_open = len(X)
    used = np.zeros(n_open, int)
    open_ = np.ones(n_open, bool)
    lo, hi = kin.arm.joint_limits(p)
    budget = np.full(n_open, esc.max_starts) if budget is None else np.asarray(budget, int)
    if esc.max_starts <= 0 or n_open == 0:
        return used
    rounds = 0

    def request(idx: np.ndarray, q0: np.ndarray, restarts: int, turn: bool = True) -> Request | None:
        nonlocal rounds
        rounds += 1
        if idx.size == 0:
            return None
        s = _round_seed(seed, rounds)
        if turn and esc.align_base:
            q0 = align_to_targets(kin, p, q0, X[idx])
        return Request(idx, np.clip(q0, lo, hi), restarts, s)

    def step(reqs: list[Request | None]):
        reqs = [r for r in reqs if r is not None]
        if not reqs:
            return
        outcomes = yield reqs
        for r, (ok, starts) in zip(reqs, outcomes):
            used[r.loc] += starts
            open_[r.loc[ok]] = False

    if esc.neighbours and len(solved_X):
        near = nearest(X, solved_X, esc.neighbours)
        for k in range(near.shape[1]):
            idx = np.flatnonzero(open_ & (used < budget))
            yield from step([request(idx, solved_q[near[idx, k]], 0, turn=False)])  # a neighbour's posture points near it already
    if q_prev is not None:
        idx = np.flatnonzero(open_ & (used < budget) & np.isfinite(q_prev).all(axis=1))
        yield from step([request(idx, q_prev[idx], 0, turn=False)])
    rng = np.random.default_rng([seed, 0xE5CA1A7E])
    r = esc.first_round
    while True:
        idx = np.flatnonzero(open_ & (used < budget))
        if idx.size == 0:
            break
        # one engine call per round size: an aligned random start per target, then k - 1 seeded
        # random restarts (k: the round's size or what is left of the target's budget)
        k = np.minimum(r, budget[idx] - used[idx])
        q0 = rng.uniform(lo, hi, (idx.size, kin.n))
        yield from step([request(idx[k == kk], q0[k == kk], int(kk) - 1) for kk in np.unique(k)])
        r *= 2
    return used


def nearest(X: np.ndarray, S: np.ndarray, k: int) -> np.ndarray:
    """(len(X), min(k, len(S))) indices of the ``k`` points of ``S`` (M, 3) nearest to each row of
    ``X`` (N, 3), nearest first: ``np.argsort(np.linalg.norm(X[:, None] - S[None], axis=2),
    axis=1)[:, :k]`` exactly, without sorting whole rows. The distances are the norm's (its sum
    of squares in the same order); where the k + 1 smallest of a row are all distinct, the k
    first are the argsort's whatever its tie rule, and the other rows (ties) are argsorted."""
    d = [X[:, None, i] - S[None, :, i] for i in range(3)]
    d = np.sqrt((d[0] * d[0] + d[1] * d[1]) + d[2] * d[2])
    if d.shape[1] <= k:
        return np.argsort(d, axis=1)[:, :k]
    part = np.argpartition(d, k, axis=1)[:, :k + 1]
    v = np.take_along_axis(d, part, axis=1)
    o = np.argsort(v, axis=1, kind="stable")
    part, v = np.take_along_axis(part, o, axis=1), np.take_along_axis(v, o, axis=1)
    near = part[:, :k]
    tie = ~np.all(v[:, 1:] > v[:, :-1], axis=1)
    if tie.any():
        near[tie] = np.argsort(d[tie], axis=1)[:, :k]
    return near


def drive(steps: Mapping[Any, Generator], execute: Callable[[Mapping[Any, list[Request]]], Mapping[Any, list]]) -> dict:
    """Run escalation generators (:func:`escalation_steps`) together: each round, the requests of
    every one go to ``execute`` ({key: requests} -> {key: outcomes}) at once. Returns
    {key: starts used per target}."""
    out, pending = {}, {}
    for key, g in steps.items():
        try:
            pending[key] = next(g)
        except StopIteration as stop:
            out[key] = stop.value
    while pending:
        results, nxt = execute(pending), {}
        for key in pending:
            try:
                nxt[key] = steps[key].send(results[key])
            except StopIteration as stop:
                out[key] = stop.value
        pending = nxt
    return out


def escalate(kin: Kinematics, p: np.ndarray, X: np.ndarray, attempt: Attempt, esc: Escalation, seed: int,
             solved_X: np.ndarray, solved_q: np.ndarray, q_prev: np.ndarray | None = None,
             budget: np.ndarray | None = None) -> np.ndarray:
    """Extra starts for ``len(X)`` open targets at positions ``X`` [m] until each is solved or has
    used ``esc.max_starts`` starts; returns the starts used per target. ``attempt`` solves a
    subset from given starts (and records what it solves); ``solved_X``/``solved_q``: positions
    and postures of the targets already solved (the neighbours); ``q_prev`` (len(X), n): the
    previous design's postures of these targets (NaN where it has none); ``budget`` (len(X),)
    per-target budgets (default ``esc.max_starts`` each)."""
    g = escalation_steps(kin, p, X, esc, seed, solved_X, solved_q, q_prev, budget)
    return drive({0: g}, lambda pend: {0: [attempt(r.loc, r.q0, r.restarts, r.seed) for r in pend[0]]})[0]


def solve_parts(kin: Kinematics, target_of: Callable[[np.ndarray], Any], parts: Sequence[tuple[np.ndarray, np.ndarray]],
                q0: Sequence[np.ndarray | None], seeds: Sequence[int], options: IKOptions) -> list[IKResult]:
    """One engine call for several designs' batches: ``parts`` (design vector, target rows),
    ``q0`` each part's first starts (None: mid-range), ``seeds`` each part's restart seed;
    ``target_of(rows)`` the target object of the concatenated rows. Each part's outcome equals
    its own call ``solve_ik(kin, target_of(rows), p, q0, seed)`` (restart streams keyed by the
    row's place in its part): the result, split per part."""
    if len(parts) == 1:
        (p, rows), = parts
        return [solve_ik(kin, target_of(rows), p=p, q0=q0[0], seed=seeds[0], options=options)]
    sizes = [len(rows) for _, rows in parts]
    rows = np.concatenate([r for _, r in parts])
    P = np.concatenate([np.broadcast_to(p, (len(r), len(p))) for p, r in parts])
    Q0 = []
    for (p, r), q in zip(parts, q0):
        if q is None:
            lo, hi = kin.arm.joint_limits(p)
            q = np.broadcast_to((lo + hi) / 2, (len(r), kin.n))
        Q0.append(q)
    res = solve_ik(kin, target_of(rows), p=P, q0=np.concatenate(Q0), seed=np.repeat(np.asarray(seeds, np.int64), sizes),
                   options=options, keys=np.concatenate([np.arange(k) for k in sizes]))
    cut = np.cumsum([0, *sizes])
    return [IKResult(res.success[a:b], res.q[a:b], res.pos_err_mm[a:b], res.rot_err_rad[a:b], res.iterations[a:b],
                     res.starts[a:b], res.free[a:b], res.free_names, res.kind) for a, b in zip(cut[:-1], cut[1:])]


def executor(kin: Kinematics, target_of: Callable[[np.ndarray], Any], design: Mapping[Any, np.ndarray],
             cand: Mapping[Any, np.ndarray], options: IKOptions,
             record: Callable[[Any, np.ndarray, IKResult], None]) -> Callable:
    """The ``execute`` of :func:`drive` for escalation requests on target rows ``cand[key]`` of
    design ``design[key]``: one engine call per distinct ``restarts`` over all keys;
    ``record(key, rows, result)`` keeps what a request solved."""
    def execute(pending: Mapping[Any, list[Request]]) -> dict:
        out = {key: [None] * len(reqs) for key, reqs in pending.items()}
        by_restarts: dict[int, list] = {}
        for key, reqs in pending.items():
            for i, r in enumerate(reqs):
                by_restarts.setdefault(r.restarts, []).append((key, i, r))
        for restarts, group in by_restarts.items():
            parts = [(design[key], cand[key][r.loc]) for key, _, r in group]
            results = solve_parts(kin, target_of, parts, [r.q0 for _, _, r in group], [r.seed for _, _, r in group],
                                  replace(options, restarts=restarts))
            for (key, i, r), (_, rows), res in zip(group, parts, results):
                record(key, rows, res)
                out[key][i] = (res.success, res.starts)
        return out
    return execute


def banded_spec(c: Mapping[str, Any], threads: int = 0) -> PostureFree:
    """The search of a config block in tomato_harvest's units: ``acceptable_deg`` [lo, hi] about
    90 deg, ``bands_deg``, ``restarts``, ``max_iter``, ``tol_pos_mm``, ``tol_rot_deg``; free axis y."""
    hi = float(c["acceptable_deg"][1])
    opts = IKOptions(tol_pos_m=c["tol_pos_mm"] * 1e-3, tol_rot_rad=math.radians(c["tol_rot_deg"]),
                     max_iter=int(c["max_iter"]), restarts=int(c["restarts"]), threads=threads)
    return PostureFree(Y_AXIS, tuple(math.radians(float(b)) for b in c["bands_deg"]),
                       math.radians(hi) - math.pi / 2, opts)


@dataclass(frozen=True)
class DesignRun:
    """One design of a batched evaluation (:func:`posture_free_many`): design vector ``p`` (SI,
    None: the arm file's), and per target (N,): ``prefilter``, first starts ``q0``, early-exit
    ``hint``, the previous design's postures ``q_prev`` and ``gave_up`` (:func:`posture_free`)."""

    p: np.ndarray | None = None
    prefilter: Prefilter | None = None
    q0: np.ndarray | None = None
    hint: np.ndarray | None = None
    q_prev: np.ndarray | None = None
    gave_up: np.ndarray | None = None


def posture_free(kin: Kinematics, T: np.ndarray, p: Sequence[float] | None, spec: PostureFree, seed: int,
                 prefilter: Prefilter | None = None, q0: np.ndarray | None = None,
                 hint: np.ndarray | None = None, escalation: Escalation | None = None,
                 q_prev: np.ndarray | None = None, gave_up: np.ndarray | None = None) -> Reach:
    """Banded posture-free IK of targets ``T`` (N, 4, 4) [m] for design vector ``p`` (SI).

    One batched engine call per band on the targets still unsolved (and passing the
    prefilter). ``q0`` (N, n): first start per target (clipped into the joint limits).

    ``hint`` (N,) (the warm start's early exit): the band index in which a nearby design first
    solved each target (-1: never). In bands before its hint (all bands for -1) a target gets
    one start only (``q0``), no random restarts: it gives up early where the nearby design
    needed a wider band or failed. Without ``hint`` every band uses ``spec.options.restarts``.

    ``escalation``: then the targets not reached get more starts (:func:`escalate`) in the
    widest band within the acceptable bound (then the narrower ones from the solution found);
    ``q_prev`` (N, n) the previous design's postures for it; ``gave_up`` (N,) the targets a nearby
    design spent its whole budget on in vain (the warm start's early exit): these get the
    neighbour and previous-design starts only. The first pass is the same with or without it.
    """
    run = DesignRun(None if p is None else kin.arm.design_vector(p), prefilter, q0, hint, q_prev, gave_up)
    return posture_free_many(kin, T, [run], spec, seed, escalation)[0]


def posture_free_many(kin: Kinematics, T: np.ndarray, runs: Sequence[DesignRun], spec: PostureFree, seed: int,
                      escalation: Escalation | None = None) -> list[Reach]:
    """:func:`posture_free` of several designs on the same targets, each band's batch of every
    design in one engine call (each row within its own design's limits), and the escalation
    steps of all designs together (:func:`drive`): each design's :class:`Reach` equals its own
    :func:`posture_free` call, bit for bit; only the number of engine calls changes."""
    D, N, n = len(runs), len(T), kin.n
    P = np.array([kin.arm.p0 if r.p is None else kin.arm.design_vector(r.p) for r in runs])
    P = P.reshape(D, len(kin.arm.design_variables))
    phi, Q, band_of = np.full((D, N), np.nan), np.full((D, N, n), np.nan), np.full((D, N), -1)
    Q0 = np.empty((D, N, n))
    for d, r in enumerate(runs):
        lo, hi = kin.arm.joint_limits(P[d])
        Q0[d] = (lo + hi) / 2 if r.q0 is None else np.clip(np.where(np.isfinite(r.q0), r.q0, (lo + hi) / 2), lo, hi)
    hinted = np.array([r.hint is not None for r in runs])
    hint = np.array([np.zeros(N, int) if r.hint is None else r.hint for r in runs]).reshape(D, N)
    open_ = np.ones((D, N), bool)
    packs = _packed(T, spec)
    feasible = np.ones((D, len(spec.bands), N), bool)
    for d, r in enumerate(runs):
        if r.prefilter is not None:
            feasible[d] = prefilter_bands(r.prefilter, T, spec.bands)
    for j, band in enumerate(spec.bands):
        try_ = open_ & feasible[:, j]
        cheap = hinted[:, None] & ((hint < 0) | (hint > j))  # one start only (no restarts)
        for mask, opts in ((try_ & ~cheap, spec.options), (try_ & cheap, replace(spec.options, restarts=0))):
            dd, tt = np.nonzero(mask)
            if dd.size == 0:
                continue
            res = solve_rows(kin, packs[j].rows, P, dd, tt, Q0[dd, tt], seed, opts)
            ok = res.success
            dd, tt = dd[ok], tt[ok]
            phi[dd, tt], Q[dd, tt], band_of[dd, tt] = res.free[ok, 0], res.q[ok], j
            open_[dd, tt] = False
    if escalation is None:
        return [Reach(phi[d], Q[d], spec.acceptable, spec.unsolved_deviation, band_of[d]) for d in range(D)]
    return _escalate_banded(kin, T, P, spec, seed, runs, phi, Q, band_of, escalation, packs)


def solve_rows(kin: Kinematics, target_of: Callable[[np.ndarray], Any], P: np.ndarray, d: np.ndarray,
               rows: np.ndarray, q0: np.ndarray, seed: int, options: IKOptions) -> IKResult:
    """One engine call for target rows ``rows`` of designs ``P[d]`` (``d`` non-decreasing: each
    design's rows together) from first starts ``q0`` (len(rows), n): each design's rows get what
    its own call ``solve_ik(kin, target_of(its rows), P[d], its q0, seed)`` gives (restart
    streams keyed by the row's place among its design's rows), as :func:`solve_parts` with one
    part per design."""
    if d[0] == d[-1]:
        return solve_ik(kin, target_of(rows), p=P[d[0]], q0=q0, seed=seed, options=options)
    first = np.flatnonzero(np.concatenate([[True], d[1:] != d[:-1]]))
    keys = np.arange(len(d)) - np.repeat(first, np.diff(np.append(first, len(d))))
    return solve_ik(kin, target_of(rows), p=P[d], q0=q0, seed=seed, options=options, keys=keys)


def budgets(esc: Escalation, gave_up: np.ndarray | None, n: int) -> np.ndarray:
    """Per-target start budgets: ``esc.max_starts``, or the neighbour and previous-design starts
    only (``neighbours + 1``) where ``gave_up``."""
    b = np.full(n, esc.max_starts)
    if gave_up is not None:
        b[np.asarray(gave_up, bool)] = min(esc.max_starts, esc.neighbours + 1)
    return b


def _escalate_banded(kin: Kinematics, T: np.ndarray, P: np.ndarray, spec: PostureFree, seed: int,
                     runs: Sequence[DesignRun], phi: np.ndarray, Q: np.ndarray, band_of: np.ndarray,
                     esc: Escalation, packs: Sequence[PackedTarget]) -> list[Reach]:
    """The escalation after :func:`posture_free_many`'s first pass (its ``phi``, ``Q``, ``band_of``
    (D, N[, n]) of designs ``P`` (D, n_p), updated in place); ``packs``: the targets packed per
    band (:func:`_packed`)."""
    within = [j for j, b in enumerate(spec.bands) if b <= spec.acceptable + 1e-9] or [0]
    top = within[-1]
    D, N = phi.shape
    gained, starts, excluded = np.zeros((D, N), bool), np.zeros((D, N), int), np.zeros((D, N), bool)
    cand, steps = {}, {}
    for d, run in enumerate(runs):
        ex = excluded[d]
        ex[:] = beyond_reach(kin, T, P[d])
        ok = Reach(phi[d], Q[d], spec.acceptable).reachable
        if run.prefilter is not None:  # only the targets not reached can be excluded
            miss = np.flatnonzero(~ok & ~ex)
            if miss.size:
                ex[miss] = ~prefilter_bands(run.prefilter, T[miss], [spec.bands[j] for j in within]).any(axis=0)
        c = np.flatnonzero(~ok & ~ex)
        if c.size:
            cand[d] = c
            steps[d] = escalation_steps(kin, P[d], T[c, :3, 3], esc, seed, T[ok, :3, 3], Q[d][ok],
                                        None if run.q_prev is None else run.q_prev[c],
                                        budgets(esc, run.gave_up, N)[c])

    def record(d: int, ids: np.ndarray, res: IKResult) -> None:
        g = ids[res.success]
        phi[d, g], Q[d, g], band_of[d, g], gained[d, g] = res.free[res.success, 0], res.q[res.success], top, True

    # the widest band within the acceptable bound decides reached or not
    for d, used in drive(steps, executor(kin, packs[top].rows, dict(enumerate(P)), cand, spec.options, record)).items():
        starts[d, cand[d]] = used
    # the narrower bands, from each new solution's posture (no restarts): its first band, as above
    for j in within[:-1]:
        dd, tt = np.nonzero(gained & (band_of > j))
        if dd.size == 0:
            continue
        res = solve_rows(kin, packs[j].rows, P, dd, tt, Q[dd, tt], seed, replace(spec.options, restarts=0))
        ok = res.success
        phi[dd[ok], tt[ok]], Q[dd[ok], tt[ok]], band_of[dd[ok], tt[ok]] = res.free[ok, 0], res.q[ok], j
        starts[dd, tt] += res.starts
    return [Reach(phi[d], Q[d], spec.acceptable, spec.unsolved_deviation, band_of[d], starts[d], excluded[d])
            for d in range(D)]


_PACKS: dict[int, tuple[weakref.ref, tuple, list[PackedTarget]]] = {}


def _packed(T: np.ndarray, spec: PostureFree) -> list[PackedTarget]:
    """The targets packed once per band (checked and converted once, not per design)."""
    key = (spec.axis, spec.bands)
    hit = _PACKS.get(id(T))
    if hit is None or hit[0]() is not T or hit[1] != key:
        packs = [PackedTarget.of(AxisFreeTarget(T, spec.axis, -b, b)) for b in spec.bands]
        for k in [k for k, v in _PACKS.items() if v[0]() is None]:
            del _PACKS[k]
        _PACKS[id(T)] = (weakref.ref(T), key, packs)
    return _PACKS[id(T)][2]


def spherical_wrist_filter(shoulder_z: float, upper: float, fore: float, tool: float, elbow_limit: float,
                           step: float = math.radians(1.0), exact: bool = False) -> Prefilter:
    """Necessary condition for an IK solution of an arm with a spherical shoulder at height
    ``shoulder_z`` [m] on the base z axis, links ``upper`` and ``fore`` [m] about an elbow of
    range ``|theta| <= elbow_limit`` [rad] and a spherical wrist ``tool`` [m] behind the tool
    point (tomato7: d1, d3, d5, d7, joint 4), the free rotation about the target's y axis.

    The wrist centre is W = O - tool z_tool, and |W - S|^2 = upper^2 + fore^2 + 2 upper fore
    cos(theta). ``z_tool(phi)`` is sampled every ``step``; the margin tool * step / 2 bounds what
    |W - S| can do between samples, so no target with a solution is rejected.

    ``exact``: the same condition over the continuous angle, in closed form (|W - S|^2 is
    |O|^2 + tool^2 - 2 tool R cos(phi - psi), so its range over the band is known): a tighter
    necessary condition, O(1) per target (the warm evaluation uses it; the cold one keeps the
    sampled test that tomato_harvest's published numbers were computed with).
    """
    rmax = upper + fore
    rmin = math.sqrt(max(upper * upper + fore * fore + 2 * upper * fore * math.cos(min(elbow_limit, math.pi)), 0.0))

    def feasible(T: np.ndarray, band: float) -> np.ndarray:
        n = max(1, int(math.ceil(2 * band / step)))
        eps = np.linspace(-band, band, n + 1)
        margin = tool * (2 * band / n if band > 0 else 0.0) / 2
        X, Z, O = T[:, :3, 0], T[:, :3, 2], T[:, :3, 3] - [0.0, 0.0, shoulder_z]
        # |O - tool a|^2 with the unit tool Z a = sin(eps) X + cos(eps) Z (Eq. 3), X _|_ Z
        ox, oz = np.einsum("ni,ni->n", O, X), np.einsum("ni,ni->n", O, Z)
        proj = np.sin(eps)[None, :] * ox[:, None] + np.cos(eps)[None, :] * oz[:, None]
        r2 = np.einsum("ni,ni->n", O, O)[:, None] - 2 * tool * proj + tool * tool
        lo2, hi2 = max(rmin - margin, 0.0) ** 2, (rmax + margin) ** 2
        return np.any((r2 >= lo2) & (r2 <= hi2), axis=1) if rmin - margin > 0 else np.any(r2 <= hi2, axis=1)

    w2lo, w2hi = rmin * rmin - 1e-9, rmax * rmax + 1e-9  # the closed form's bounds of |W - S|^2

    def polar_test(ox: np.ndarray, oz: np.ndarray, c: np.ndarray, b: np.ndarray) -> np.ndarray:
        # proj(phi) = O . (sin(phi) X + cos(phi) Z) = R cos(phi - psi), with O = P - shoulder_z e_z
        R, psi = np.hypot(ox, oz), np.arctan2(ox, oz)
        e1, e2 = R * np.cos(-b - psi), R * np.cos(b - psi)
        pmax = np.where(np.abs(psi) <= b, R, np.maximum(e1, e2))
        pmin = np.where(np.abs(np.mod(psi, 2 * math.pi) - math.pi) <= b, -R, np.minimum(e1, e2))  # psi + pi in the band
        r2lo, r2hi = c - 2 * tool * pmax, c - 2 * tool * pmin
        return (r2hi >= w2lo) & (r2lo <= w2hi)

    def feasible_exact_bands(T: np.ndarray, bands: Sequence[float]) -> np.ndarray:
        # The test is polar_test's (the closed form in R, psi). The same extremes without trigonometry
        # per target (R cos(b -+ psi) = oz cos b +- ox sin b; |psi| <= b iff oz >= R cos b, for
        # b <= pi) differ from polar_test's by rounding only (both within 1e-14 (c + 2 tool R) of
        # the exact value); decided where they clear a bound by more than 1e-9 of that scale, and
        # by polar_test itself elsewhere: its outcome, bit for bit.
        PX, PZ, PP, Pz, Xz, Zz = _exact_parts(T)
        ox, oz = PX - shoulder_z * Xz, PZ - shoulder_z * Zz
        c = PP - 2 * shoulder_z * Pz + shoulder_z * shoulder_z + tool * tool
        R = np.hypot(ox, oz)
        b = np.asarray(bands, float)[:, None]
        cb, sb = np.cos(np.minimum(b, math.pi)), np.sin(np.minimum(b, math.pi))
        mid, side, Rc = oz * cb, np.abs(ox) * sb, R * cb
        pmax = np.where(oz >= Rc, R, mid + side)
        pmin = np.where(-oz >= Rc, -R, mid - side)
        r2lo, r2hi = c - 2 * tool * pmax, c - 2 * tool * pmin
        margin = 1e-9 * (np.abs(c) + 2 * abs(tool) * R)
        close = (np.abs(r2hi - w2lo) <= margin) | (np.abs(r2lo - w2hi) <= margin)
        out = (r2hi >= w2lo) & (r2lo <= w2hi)
        if close.any():
            j, i = np.nonzero(close)
            out[j, i] = polar_test(ox[i], oz[i], c[i], b[j, 0])
        return out

    def feasible_exact(T: np.ndarray, band: float) -> np.ndarray:
        return feasible_exact_bands(T, [band])[0]

    feasible_exact.bands = feasible_exact_bands
    return feasible_exact if exact else feasible


_PARTS: dict[tuple[int, str], tuple[weakref.ref, Any]] = {}


def _per_targets(T: np.ndarray, name: str, make: Callable[[], Any]) -> Any:
    """``make()``, a design-independent quantity ``name`` of target array ``T``, computed once
    per array (the arrays a design loop passes again and again)."""
    hit = _PARTS.get((id(T), name))
    if hit is not None and hit[0]() is T:
        return hit[1]
    value = make()
    for k in [k for k, v in _PARTS.items() if v[0]() is None]:
        del _PARTS[k]
    try:
        _PARTS[(id(T), name)] = (weakref.ref(T), value)
    except TypeError:  # an array that cannot be weakly referenced: not cached
        pass
    return value


def _exact_parts(T: np.ndarray) -> tuple:
    """The design-independent dot products of the closed-form wrist pre-filter."""
    def make() -> tuple:
        X, Z, P = T[:, :3, 0], T[:, :3, 2], T[:, :3, 3]
        return (np.einsum("ni,ni->n", P, X), np.einsum("ni,ni->n", P, Z), np.einsum("ni,ni->n", P, P),
                P[:, 2].copy(), X[:, 2].copy(), Z[:, 2].copy())
    return _per_targets(T, "exact_parts", make)


def elbow_limit(kin: Kinematics, p: np.ndarray, joint: int) -> float:
    """Largest |limit| [rad] of joint ``joint`` (1-based) for design ``p``."""
    lo, hi = kin.arm.joint_limits(p)
    return float(max(abs(lo[joint - 1]), abs(hi[joint - 1])))
