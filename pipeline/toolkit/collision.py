"""Collision geometry of an arm in a scene: link capsules, obstacle primitives, clearances.

The arm's bodies are capsules around the segments between successive distinct frame origins
of the CasADi FK (``kin.frames``: base, joints 1..n, tool), each with its own radius; the
last one (the frame of joint n to the tool frame) is the end effector. Obstacles are
primitives in the scene (world or task) frame, each with a clearance margin [m]:

* capsules (segment a-b, radius r): stems, wires, posts, canes; a task file's cylinders are
  modelled as capsules (conservative: the rounded ends reach r beyond the cylinder's ends),
* spheres (centre c, radius r),
* half-spaces (free side n . x >= c): ground, walls,
* boxes (centre c, rotation R, half extents h): oriented boxes.

Clearance of a body to an obstacle = surface distance - margin (negative: closer than the
margin); a posture is *free* when every clearance is >= 0 (touching is allowed). Self
clearance is checked between non-adjacent bodies (:func:`robot_model`). Everything is
vectorised over a batch of N postures (numpy), and the same model is one CasADi Function
(:func:`clearance_function`): the expression graph the native planners call through a C
function pointer (:mod:`pipeline.toolkit.ompl_native`) and the batched generated C of the
design loop (:class:`BatchClearance`).

Segment-box distance: the squared distance of the point p(t) on the segment to the box is
convex and piecewise quadratic in t, its pieces bounded by the t where a coordinate crosses
a face plane; its minimum lies at t = 0, 1, such a crossing, or the stationary point of the
quadratic of one set of active faces (26 sets), so the smallest of the distances at these
34 candidates is exact. Inside a box the signed distance (minus the depth) is evaluated at
the same candidates: the sign is exact, the reported depth a lower bound.
"""
from __future__ import annotations

import ctypes
import dataclasses
import hashlib
import itertools
from dataclasses import dataclass, field
from typing import Iterable, Mapping, Sequence

import numpy as np

from casadi_models.kinematics import Kinematics

EPS = 1e-12
# active face sets of the segment-box distance: per axis -1 (lower face), 0 (inactive), +1
_ACTIVE = np.array([s for s in itertools.product((-1, 0, 1), repeat=3) if any(s)], float)  # (26, 3)
KINDS = ("capsule", "sphere", "half_space", "box")


def _arr(x, shape) -> np.ndarray:
    a = np.asarray(x, float)
    return a.reshape(shape) if a.size else np.zeros(shape if -1 not in shape else [0 if s == -1 else s for s in shape])


@dataclass(frozen=True)
class Scene:
    """Static obstacles [m, scene frame] (module docstring); ``*_m`` clearance margins [m]."""

    cap_a: np.ndarray      # (K, 3) capsule segment starts
    cap_b: np.ndarray      # (K, 3) capsule segment ends
    cap_r: np.ndarray      # (K,) radii
    cap_names: tuple[str, ...]
    sph_c: np.ndarray      # (S, 3) sphere centres
    sph_r: np.ndarray      # (S,)
    sph_names: tuple[str, ...]
    plane_n: np.ndarray    # (P, 3) outward unit normals of the free side
    plane_c: np.ndarray    # (P,) free side: n . x >= c
    plane_names: tuple[str, ...]
    box_c: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))     # (B, 3) centres
    box_R: np.ndarray = field(default_factory=lambda: np.zeros((0, 3, 3)))  # (B, 3, 3) box axes (columns)
    box_h: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))     # (B, 3) half extents
    box_names: tuple[str, ...] = ()
    cap_m: np.ndarray | None = None
    sph_m: np.ndarray | None = None
    plane_m: np.ndarray | None = None
    box_m: np.ndarray | None = None

    def __post_init__(self):
        for k, n in (("cap_m", len(self.cap_r)), ("sph_m", len(self.sph_r)), ("plane_m", len(self.plane_c)),
                     ("box_m", len(self.box_h))):
            v = getattr(self, k)
            object.__setattr__(self, k, np.zeros(n) if v is None else np.asarray(v, float).reshape(n))

    @property
    def names(self) -> tuple[str, ...]:
        """Obstacle names in the order capsules, spheres, half-spaces, boxes."""
        return self.cap_names + self.sph_names + self.plane_names + self.box_names

    @property
    def margins(self) -> np.ndarray:
        return np.concatenate([self.cap_m, self.sph_m, self.plane_m, self.box_m])

    def __len__(self) -> int:
        return len(self.names)

    def without_margins(self) -> "Scene":
        """The same obstacles with zero margins (true surface distances)."""
        z = np.zeros
        return Scene(self.cap_a, self.cap_b, self.cap_r, self.cap_names, self.sph_c, self.sph_r, self.sph_names,
                     self.plane_n, self.plane_c, self.plane_names, self.box_c, self.box_R, self.box_h,
                     self.box_names, z(len(self.cap_r)), z(len(self.sph_r)), z(len(self.plane_c)), z(len(self.box_h)))


def empty_scene() -> Scene:
    return scene_from([])


def scene_from(obstacles: Iterable[Mapping]) -> Scene:
    """A :class:`Scene` from obstacle mappings (SI, scene frame), each with ``name``, ``kind``
    (:data:`KINDS`), ``margin`` [m] (default 0) and its geometry: capsule ``a``, ``b``,
    ``radius``; sphere ``centre``, ``radius``; half_space ``normal``, ``offset`` (free side
    normal . x >= offset, the normal made unit); box ``centre``, ``half_extents`` and
    optional ``rotation`` (3 x 3, columns the box axes in the scene frame)."""
    cap, sph, pl, box = [], [], [], []
    for o in obstacles:
        k, m = o["kind"], float(o.get("margin", 0.0))
        if k == "capsule":
            cap.append((np.asarray(o["a"], float), np.asarray(o["b"], float), float(o["radius"]), o["name"], m))
        elif k == "sphere":
            sph.append((np.asarray(o["centre"], float), float(o["radius"]), o["name"], m))
        elif k == "half_space":
            n = np.asarray(o["normal"], float)
            nn = float(np.linalg.norm(n))
            if nn < 1e-12:
                raise ValueError(f"obstacle {o['name']}: half-space normal is the zero vector")
            pl.append((n / nn, float(o["offset"]) / nn, o["name"], m))
        elif k == "box":
            R = np.asarray(o.get("rotation", np.eye(3)), float)
            box.append((np.asarray(o["centre"], float), R, np.asarray(o["half_extents"], float), o["name"], m))
        else:
            raise ValueError(f"obstacle {o.get('name')}: kind {k!r}; allowed {list(KINDS)}")
    col = lambda rows, i, shape: _arr([r[i] for r in rows], shape)  # noqa: E731
    return Scene(col(cap, 0, (-1, 3)), col(cap, 1, (-1, 3)), col(cap, 2, (-1,)), tuple(r[3] for r in cap),
                 col(sph, 0, (-1, 3)), col(sph, 1, (-1,)), tuple(r[2] for r in sph),
                 col(pl, 0, (-1, 3)), col(pl, 1, (-1,)), tuple(r[2] for r in pl),
                 col(box, 0, (-1, 3)), col(box, 1, (-1, 3, 3)), col(box, 2, (-1, 3)), tuple(r[3] for r in box),
                 col(cap, 4, (-1,)), col(sph, 3, (-1,)), col(pl, 3, (-1,)), col(box, 4, (-1,)))


def scene_obstacles(scene: Scene) -> list[dict]:
    """The obstacles of ``scene`` as JSON-ready mappings of :func:`scene_from` (the inverse)."""
    f = lambda x: np.asarray(x, float).tolist()  # noqa: E731
    out = [{"name": n, "kind": "capsule", "a": f(a), "b": f(b), "radius": float(r), "margin": float(m)}
           for n, a, b, r, m in zip(scene.cap_names, scene.cap_a, scene.cap_b, scene.cap_r, scene.cap_m)]
    out += [{"name": n, "kind": "sphere", "centre": f(c), "radius": float(r), "margin": float(m)}
            for n, c, r, m in zip(scene.sph_names, scene.sph_c, scene.sph_r, scene.sph_m)]
    out += [{"name": n, "kind": "half_space", "normal": f(nn), "offset": float(c), "margin": float(m)}
            for n, nn, c, m in zip(scene.plane_names, scene.plane_n, scene.plane_c, scene.plane_m)]
    out += [{"name": n, "kind": "box", "centre": f(c), "rotation": f(R), "half_extents": f(h), "margin": float(m)}
            for n, c, R, h, m in zip(scene.box_names, scene.box_c, scene.box_R, scene.box_h, scene.box_m)]
    return out


def transformed(scene: Scene, T: np.ndarray) -> Scene:
    """The scene moved by the rigid transform ``T`` (4, 4): x -> R x + t."""
    R, t = T[:3, :3], T[:3, 3]
    n = scene.plane_n @ R.T
    return Scene(scene.cap_a @ R.T + t, scene.cap_b @ R.T + t, scene.cap_r, scene.cap_names,
                 scene.sph_c @ R.T + t, scene.sph_r, scene.sph_names, n, scene.plane_c + n @ t, scene.plane_names,
                 scene.box_c @ R.T + t, R[None] @ scene.box_R, scene.box_h, scene.box_names,
                 scene.cap_m, scene.sph_m, scene.plane_m, scene.box_m)


# ----------------------------------------------------------------------------- the arm

def link_segments(kin: Kinematics, p=None, tol: float = 1e-9, postures: Sequence[np.ndarray] | None = None
                  ) -> list[tuple[int, int]]:
    """Frame index pairs (i, j) of the links: successive origins distinct at the zero posture
    (or at any of ``postures``, e.g. a prismatic joint's stroke)."""
    Qs = [np.zeros(kin.n)] if postures is None else [np.zeros(kin.n), *postures]
    Os = [kin.frames(np.asarray(q, float), p)[:, :3, 3] for q in Qs]
    keep = [0] + [k for k in range(1, len(Os[0]))
                  if any(np.linalg.norm(O[k] - O[k - 1]) > tol for O in Os)]
    return list(zip(keep[:-1], keep[1:]))


@dataclass(frozen=True)
class RobotModel:
    """Capsule bodies of an arm: frame pairs, radii, pairs checked for self-collision, and the
    (body, obstacle name) pairs never checked (e.g. the first link and the wall it is fixed to).

    Body k runs from the origin of frame ``segments[k][0]`` moved by ``offsets[k][0]`` [m] along
    that frame's z axis to the origin of frame ``segments[k][1]`` moved by ``offsets[k][1]`` along
    its z (offsets default 0: the frame origins; the end effector runs from the tool point back
    along the tool z)."""

    kin: Kinematics
    T_base: np.ndarray                 # (4, 4) scene pose of the base
    segments: tuple[tuple[int, int], ...]
    radii: np.ndarray                  # (L,)
    self_pairs: tuple[tuple[int, int], ...]  # non-adjacent link pairs
    exempt: tuple[tuple[int, str], ...] = ()
    body_names: tuple[str, ...] = ()
    offsets: tuple[tuple[float, float], ...] = ()
    ignored: tuple[tuple[str, str, str], ...] = ()  # self pairs left out at this design: (body, body, why)

    def __post_init__(self):
        if not self.body_names:
            object.__setattr__(self, "body_names", tuple(body_names(self.kin, self.segments)))
        if not self.offsets:
            object.__setattr__(self, "offsets", tuple((0.0, 0.0) for _ in self.segments))

    def capsules(self, Q: np.ndarray, p=None) -> tuple[np.ndarray, np.ndarray]:
        """Link segment ends (N, L, 3) each [m, scene] of postures Q (N, n)."""
        F = self.kin.frames(np.atleast_2d(Q), p)
        O = F[:, :, :3, 3] @ self.T_base[:3, :3].T + self.T_base[:3, 3]
        i, j = np.array(self.segments).T
        a, b = O[:, i], O[:, j]
        off = np.array(self.offsets, float)
        if np.any(off != 0):
            Z = F[:, :, :3, 2] @ self.T_base[:3, :3].T
            a = a + off[None, :, 0, None] * Z[:, i]
            b = b + off[None, :, 1, None] * Z[:, j]
        return a, b

    def exempt_mask(self, scene: Scene) -> np.ndarray:
        """(L, O) True where a body-obstacle pair is not checked (obstacle order of ``scene.names``)."""
        m = np.zeros((len(self.segments), len(scene)), bool)
        for li, name in self.exempt:
            m[li, [k for k, n in enumerate(scene.names) if n == name]] = True
        return m


def body_names(kin: Kinematics, segments) -> list[str]:
    """``link<j>`` for a segment ending at joint frame j, ``end_effector`` for the one ending at the tool
    (vine_prune's Prubot: its pruning end-effector)."""
    tool = kin.n + 1
    return ["end_effector" if j == tool else f"link{j}" for _, j in segments]


def robot_model(kin: Kinematics, T_base: np.ndarray, radii, exempt: Sequence[tuple[int, str]] = (),
                self_pairs: Sequence[tuple[int, int]] | None = None, segments=None) -> RobotModel:
    """Capsules of radii ``radii`` [m] (one per link segment); self pairs default to every
    non-adjacent pair."""
    seg = link_segments(kin) if segments is None else list(segments)
    r = np.broadcast_to(np.asarray(radii, float), (len(seg),)).copy()
    pairs = tuple((i, j) for i in range(len(seg)) for j in range(i + 2, len(seg))) if self_pairs is None \
        else tuple(self_pairs)
    return RobotModel(kin, np.asarray(T_base, float), tuple(seg), r, pairs, tuple(exempt))


def self_pair_candidates(kin: Kinematics, T_base: np.ndarray | None = None, exempt: Sequence[tuple[int, str]] = ()
                         ) -> RobotModel:
    """The capsule bodies of an arm file (:meth:`casadi_models.arm.Arm.collision_model`) with every
    self pair that may be checked: each pair of bodies not adjacent in the list below, less the
    file's ``ignore_pairs`` (none if the file says ``self_collision: false``). Which of them are
    checked at a design: :func:`structural_pairs_many`.

    Bodies: the segments between successive frame origins distinct at the zero posture or at
    the joints' upper limits (a prismatic stroke), the one ending at joint frame j with
    ``radii[j-1]`` (ending at the tool frame, ``flange``: the end effector's radius), then the
    end effector's own capsule (``link<j>`` ..., ``end_effector``). An arm file whose table
    contains the end effector (``end_effector_length``) has its last link end that far back
    along its frame's z."""
    arm = kin.arm
    c = arm.collision_model()
    lo, hi = arm.joint_limits()
    seg = link_segments(kin, postures=[hi, lo])
    n = kin.n
    names = [f"link{j}" if j <= n else "flange" for _, j in seg] + ["end_effector"]
    radii = [c.radii[j - 1] if j <= n else c.end_effector_radius for _, j in seg] + [c.end_effector_radius]
    segments = seg + [(n + 1, n + 1)]
    offsets = [(0.0, 0.0)] * len(seg) + [(-c.end_effector_length, -c.end_effector_tip)]
    if arm.end_effector_length and seg and seg[-1][1] >= n:
        # the table already contains the end effector (e.g. tomato7's cutter inside d7): the last
        # link stops where the end effector's own capsule begins
        offsets[len(seg) - 1] = (0.0, -float(arm.end_effector_length))
    Tb = np.eye(4) if T_base is None else np.asarray(T_base, float)
    cand = ()
    if c.self_collision:
        ignore = {frozenset(pr) for pr in c.ignore_pairs}
        cand = tuple((i, j) for i in range(len(segments)) for j in range(i + 2, len(segments))
                     if frozenset((names[i], names[j])) not in ignore and names[i] != names[j])
    return RobotModel(kin, Tb, tuple(segments), np.array(radii, float), cand, tuple(exempt), tuple(names),
                      tuple(offsets))


def _structural_postures(kin: Kinematics, p) -> np.ndarray:
    """The home posture (zero clipped into the limits) and the arm file's seeded sample of
    ``always_colliding.samples`` postures uniform within the joint limits at design ``p`` (the same
    unit draws for every design: common random numbers)."""
    c = kin.arm.collision_model()
    lo, hi = kin.arm.joint_limits(p)
    U = np.random.default_rng([int(c.always_colliding_seed), 0xAC0]).random((int(c.always_colliding_samples), kin.n))
    return np.vstack([np.clip(np.zeros(kin.n), lo, hi)[None], lo + U * (hi - lo)])


def structural_pairs_many(candidates: RobotModel, P: Sequence, batch: "BatchSelfPairs | None" = None
                          ) -> list[tuple[np.ndarray, tuple[tuple[str, str, str], ...]]]:
    """Per design of ``P`` (None: the arm file's): which candidate self pairs are checked (a bool
    mask in ``candidates.self_pairs`` order) and why the others are not. Two rules, as MoveIt's
    setup assistant builds its allowed-collision matrix: a pair touching at the home posture is a
    structural contact, and a pair in collision in at least ``always_colliding.fraction`` of the
    sampled postures (:func:`_structural_postures`) is always in collision at that design: both say
    the capsule model, not the arm, collides (two capsules around the ends of a short link), so
    counting them would make every posture of the design collide. ``batch``: the compiled
    distances of all designs' postures in one call; without it numpy, design by design."""
    kin = candidates.kin
    c = kin.arm.collision_model()
    npairs = len(candidates.self_pairs)
    if npairs == 0:
        return [(np.zeros(0, bool), ()) for _ in P]
    Qs = [_structural_postures(kin, p) for p in P]
    if batch is not None:
        pv = [kin.arm.p0 if p is None else kin.arm.design_vector(p) for p in P]
        D = batch(np.vstack(Qs), np.vstack([np.repeat(np.atleast_2d(v), len(Q), axis=0) for v, Q in zip(pv, Qs)]))
        Ds = np.split(D, np.cumsum([len(Q) for Q in Qs])[:-1])
    else:
        Ds = [self_clearances(candidates, Q, p) for Q, p in zip(Qs, P)]
    out = []
    frac = float(c.always_colliding_fraction)
    for D in Ds:
        home = D[0] <= 0
        share = (D[1:] < 0).mean(axis=0) if len(D) > 1 else np.zeros(npairs)
        always = (share >= frac) & (len(D) > 1)
        why = []
        for k, (i, j) in enumerate(candidates.self_pairs):
            a, b = candidates.body_names[i], candidates.body_names[j]
            if home[k]:
                why.append((a, b, "touching at the home posture"))
            elif always[k]:
                why.append((a, b, f"in collision in {100 * share[k]:.0f} % of {len(D) - 1} sampled postures"))
        out.append((~(home | always), tuple(why)))
    return out


def at_design(candidates: RobotModel, mask: np.ndarray, why) -> RobotModel:
    """The candidates' model with only the self pairs of ``mask`` checked (and ``why`` the others)."""
    return dataclasses.replace(candidates, self_pairs=tuple(pr for pr, m in zip(candidates.self_pairs, mask) if m),
                               ignored=tuple(why))


def arm_robot_model(kin: Kinematics, T_base: np.ndarray | None = None, exempt: Sequence[tuple[int, str]] = (),
                    p=None) -> RobotModel:
    """The capsule model of an arm file at design ``p`` (None: the file's): the bodies and
    candidate pairs of :func:`self_pair_candidates`, less the pairs structural at that design
    (:func:`structural_pairs_many`; listed in the model's ``ignored``)."""
    cand = self_pair_candidates(kin, T_base, exempt)
    if not cand.self_pairs:
        return cand
    (mask, why), = structural_pairs_many(cand, [p])
    return at_design(cand, mask, why)


# ----------------------------------------------------------------------------- distances (numpy)

def point_segment_distance(P: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance [m] of points P (..., 3) to segments a-b (..., 3) (broadcast)."""
    d = b - a
    t = np.clip(np.sum((P - a) * d, -1) / np.maximum(np.sum(d * d, -1), EPS), 0.0, 1.0)
    return np.linalg.norm(P - (a + t[..., None] * d), axis=-1)


def segment_distance(a1: np.ndarray, b1: np.ndarray, a2: np.ndarray, b2: np.ndarray) -> np.ndarray:
    """Distance [m] between segments a1-b1 and a2-b2 (..., 3), broadcast (Ericson 2005, 5.1.9)."""
    d1, d2, r = b1 - a1, b2 - a2, a1 - a2
    a, e, f = np.sum(d1 * d1, -1), np.sum(d2 * d2, -1), np.sum(d2 * r, -1)
    c, bb = np.sum(d1 * r, -1), np.sum(d1 * d2, -1)
    den = a * e - bb * bb
    s = np.where(den > EPS * np.maximum(a * e, EPS), np.clip((bb * f - c * e) / np.maximum(den, EPS), 0, 1), 0.0)
    t = (bb * s + f) / np.maximum(e, EPS)
    # t outside [0, 1]: clamp it and recompute s for the clamped t
    s = np.where(t < 0, np.clip(-c / np.maximum(a, EPS), 0, 1), np.where(t > 1, np.clip((bb - c) / np.maximum(a, EPS), 0, 1), s))
    t = np.clip(t, 0, 1)
    # degenerate segments (a point: a sphere body, a prismatic link at zero stroke), Ericson's special cases
    s = np.where(e <= EPS, np.clip(-c / np.maximum(a, EPS), 0, 1), s)
    t = np.where(e <= EPS, 0.0, t)
    s = np.where(a <= EPS, 0.0, s)
    t = np.where(a <= EPS, np.clip(f / np.maximum(e, EPS), 0, 1), t)
    return np.linalg.norm(a1 + s[..., None] * d1 - (a2 + t[..., None] * d2), axis=-1)


def _box_candidates(a: np.ndarray, d: np.ndarray, h: np.ndarray) -> np.ndarray:
    """(..., 34) candidate t in [0, 1] of the segment a + t d (box frame) against the box [-h, h]."""
    safe = np.where(np.abs(d) > EPS, d, EPS)
    cross = np.concatenate([(-h - a) / safe, (h - a) / safe], -1)                    # (..., 6)
    bnd = _ACTIVE * h[..., None, :]                                                  # (..., 26, 3)
    act = np.abs(_ACTIVE)
    num = -np.sum(act * d[..., None, :] * (a[..., None, :] - bnd), -1)
    den = np.sum(act * d[..., None, :] ** 2, -1)
    stat = num / np.maximum(den, EPS)
    t = np.concatenate([np.zeros(a.shape[:-1] + (1,)), np.ones(a.shape[:-1] + (1,)), cross, stat], -1)
    return np.clip(t, 0.0, 1.0)


def _box_signed(P: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Signed distance of points P (..., 3) (box frame) to the box [-h, h]: > 0 outside."""
    q = np.abs(P) - h
    out = np.linalg.norm(np.maximum(q, 0.0), axis=-1)
    return np.where(np.all(q <= 0, -1), np.max(q, -1), out)


def segment_box_distance(a: np.ndarray, b: np.ndarray, c: np.ndarray, R: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Signed distance [m] of segments a-b (..., 3) to boxes (centre c, axes R, half extents h),
    broadcast (module docstring: exact outside, the sign exact inside)."""
    Rt = np.swapaxes(R, -1, -2)
    al = np.einsum("...ij,...j->...i", Rt, a - c)
    dl = np.einsum("...ij,...j->...i", Rt, b - a)
    al, dl = np.broadcast_arrays(al, dl)
    hh = np.broadcast_to(h, al.shape)
    t = _box_candidates(al, dl, hh)                                                   # (..., 34)
    P = al[..., None, :] + t[..., None] * dl[..., None, :]
    return _box_signed(P, hh[..., None, :]).min(-1)


def _min(x: np.ndarray, axes, N: int) -> np.ndarray:
    return x.min(axes) if x.size else np.full(N, np.inf)


def own_capsule_clearances(robot: RobotModel, Q: np.ndarray, G: np.ndarray, p=None) -> np.ndarray:
    """(N, L) clearance [m] of every body to each posture's own capsule ``G`` (N, 9): [a, b,
    radius, margin, present] (inf where not present), e.g. a stem_sectors model's main stem."""
    a, b = robot.capsules(Q, p)
    G = np.asarray(G, float)
    d = segment_distance(a, b, G[:, None, 0:3], G[:, None, 3:6]) - robot.radii - G[:, None, 6] - G[:, None, 7]
    return np.where(G[:, None, 8] > 0, d, np.inf)


def pair_clearances(robot: RobotModel, scene: Scene, Q: np.ndarray, p=None) -> np.ndarray:
    """(N, L, O) clearance [m] of every body to every obstacle (surface distance - margin;
    ``scene.names`` order; inf where exempt)."""
    a, b = robot.capsules(Q, p)                   # (N, L, 3)
    r = robot.radii
    A_, B_ = a[:, :, None], b[:, :, None]         # (N, L, 1, 3)
    d_cap = segment_distance(A_, B_, scene.cap_a[None, None], scene.cap_b[None, None]) - r[:, None] - scene.cap_r
    d_cap = d_cap - scene.cap_m
    d_sph = point_segment_distance(scene.sph_c[None, None], A_, B_) - r[:, None] - scene.sph_r - scene.sph_m
    s = np.minimum(a @ scene.plane_n.T, b @ scene.plane_n.T) - scene.plane_c - r[:, None] - scene.plane_m
    d_box = segment_box_distance(A_, B_, scene.box_c[None, None], scene.box_R[None, None], scene.box_h[None, None]) \
        - r[:, None] - scene.box_m if len(scene.box_h) else np.zeros(a.shape[:2] + (0,))
    out = np.concatenate([d_cap, d_sph, s, d_box], axis=2)
    out[:, robot.exempt_mask(scene)] = np.inf
    return out


def self_clearances(robot: RobotModel, Q: np.ndarray, p=None) -> np.ndarray:
    """(N, P) surface distance [m] of every self-collision pair (``robot.self_pairs`` order)."""
    a, b = robot.capsules(Q, p)
    if not robot.self_pairs:
        return np.zeros((len(a), 0))
    i, j = np.array(robot.self_pairs).T
    r = robot.radii
    return segment_distance(a[:, i], b[:, i], a[:, j], b[:, j]) - r[i] - r[j]


def clearances(robot: RobotModel, scene: Scene, Q: np.ndarray, p=None) -> dict[str, np.ndarray]:
    """Smallest clearances [m] per posture (N,): to the environment and between links.

    Negative = closer than the margin (penetration with zero margins). Keys ``environment``,
    ``self`` and ``min``.
    """
    env_all = pair_clearances(robot, scene, Q, p)
    N = len(env_all)
    env = _min(env_all, (1, 2), N)
    own = _min(self_clearances(robot, Q, p), 1, N)
    return {"environment": env, "self": own, "min": np.minimum(env, own)}


def is_free(robot: RobotModel, scene: Scene, Q: np.ndarray, self_collision: bool = True, p=None) -> np.ndarray:
    """Collision-free flags (N,) of postures Q (N, n)."""
    c = clearances(robot, scene, Q, p)
    return (c["min"] if self_collision else c["environment"]) >= 0.0


def closest(robot: RobotModel, scene: Scene, Q: np.ndarray, p=None, self_collision: bool = True,
            G: np.ndarray | None = None, own_name: str = "own") -> dict:
    """Per posture (N,): the smallest clearance [m] (with margins), the true surface distance of
    that pair [m], and which body and obstacle (``self:<body>`` for another link); ``G`` (N, 9)
    each posture's own capsule (:func:`own_capsule_clearances`, named ``own_name``)."""
    E = pair_clearances(robot, scene, Q, p)
    N, L, O = E.shape
    if G is not None:
        E = np.concatenate([E, own_capsule_clearances(robot, Q, G, p)[:, :, None]], axis=2)
        scene_names, margins = scene.names + (own_name,), np.concatenate([scene.margins, [0.0]])
    else:
        scene_names, margins = scene.names, scene.margins
    O = E.shape[2]
    S = self_clearances(robot, Q, p) if self_collision else np.zeros((N, 0))
    flat = np.concatenate([E.reshape(N, L * O), S], axis=1)
    if flat.shape[1] == 0:
        return {"clearance": np.full(N, np.inf), "distance": np.full(N, np.inf),
                "body": np.array([""] * N, object), "obstacle": np.array([""] * N, object)}
    k = np.argmin(flat, axis=1)
    c = flat[np.arange(N), k]
    Mo = np.broadcast_to(margins, (N, O)) if G is None else \
        np.concatenate([np.broadcast_to(scene.margins, (N, O - 1)), G[:, 7:8]], axis=1)
    marg = np.concatenate([np.repeat(Mo[:, None, :], L, axis=1).reshape(N, L * O), np.zeros((N, S.shape[1]))], axis=1)
    names = [(robot.body_names[li], scene_names[oi]) for li in range(L) for oi in range(O)]
    names += [(robot.body_names[i], "self:" + robot.body_names[j]) for i, j in robot.self_pairs][: S.shape[1]]
    return {"clearance": c, "distance": c + marg[np.arange(N), k], "body": np.array([names[x][0] for x in k], object),
            "obstacle": np.array([names[x][1] for x in k], object)}


# ----------------------------------------------------------------------------- CasADi

def _clip01(x):
    import casadi as ca
    return ca.fmin(ca.fmax(x, 0.0), 1.0)


def _point_segment_sx(P, a, b):
    import casadi as ca
    d = b - a
    t = _clip01(ca.dot(P - a, d) / ca.fmax(ca.dot(d, d), EPS))
    return ca.norm_2(P - (a + t * d))


def _segment_sx(a1, b1, a2, b2, degenerate: bool = True):
    """CasADi form of :func:`segment_distance` (same clamping; the guards change no value of a
    non-degenerate pair)."""
    import casadi as ca
    d1, d2, r = b1 - a1, b2 - a2, a1 - a2
    a, e, f, c, bb = ca.dot(d1, d1), ca.dot(d2, d2), ca.dot(d2, r), ca.dot(d1, r), ca.dot(d1, d2)
    den = a * e - bb * bb
    s = ca.if_else(den > EPS * a * e, _clip01((bb * f - c * e) / ca.fmax(den, EPS)), 0.0)
    t = (bb * s + f) / ca.fmax(e, EPS)
    s = ca.if_else(t < 0, _clip01(-c / ca.fmax(a, EPS)), ca.if_else(t > 1, _clip01((bb - c) / ca.fmax(a, EPS)), s))
    t = _clip01(t)
    if degenerate:  # as segment_distance (no value of a non-degenerate pair changes)
        s = ca.if_else(e <= EPS, _clip01(-c / ca.fmax(a, EPS)), s)
        t = ca.if_else(e <= EPS, 0.0, t)
        s = ca.if_else(a <= EPS, 0.0, s)
        t = ca.if_else(a <= EPS, _clip01(f / ca.fmax(e, EPS)), t)
    return ca.norm_2(a1 + s * d1 - (a2 + t * d2))


def _box_sx(a, b, c: np.ndarray, R: np.ndarray, h: np.ndarray):
    """CasADi form of :func:`segment_box_distance` for one constant box."""
    import casadi as ca
    Rt = ca.DM(R.T)
    al, dl = ca.mtimes(Rt, a - ca.DM(c)), ca.mtimes(Rt, b - a)
    ts = [0.0, 1.0]
    for i in range(3):
        safe = ca.if_else(ca.fabs(dl[i]) > EPS, dl[i], EPS)
        ts += [(-h[i] - al[i]) / safe, (h[i] - al[i]) / safe]
    for s in _ACTIVE:
        idx = [i for i in range(3) if s[i]]
        num = -sum(dl[i] * (al[i] - s[i] * h[i]) for i in idx)
        den = sum(dl[i] * dl[i] for i in idx)
        ts.append(num / ca.fmax(den, EPS))
    out = []
    for t in ts:
        P = al + _clip01(t) * dl
        qv = ca.fabs(P) - ca.DM(h)
        outside = ca.norm_2(ca.fmax(qv, 0.0))
        inside = ca.fmax(ca.fmax(qv[0], qv[1]), qv[2])
        out.append(ca.if_else(inside <= 0, inside, outside))
    return ca.mmin(ca.vertcat(*out))


def clearance_terms(robot: RobotModel, scene: Scene, q, p, g=None):
    """Symbolic (environment terms, self terms) [m] of posture ``q`` and design ``p``; ``g`` (9,)
    an optional own capsule [a, b, radius, margin, present] (:func:`own_capsule_clearances`)."""
    import casadi as ca
    kin = robot.kin
    F = kin.frames_fn(q, p)
    R, o = ca.DM(robot.T_base[:3, :3]), ca.DM(robot.T_base[:3, 3])
    O = [R @ F[:3, 4 * k + 3] + o for k in range(F.shape[1] // 4)]
    Z = [R @ F[:3, 4 * k + 2] for k in range(F.shape[1] // 4)]

    def end(k: int, c: float):
        return O[k] if c == 0 else O[k] + c * Z[k]

    links = [(end(i, ci), end(j, cj), float(rr)) for (i, j), (ci, cj), rr in zip(robot.segments, robot.offsets, robot.radii)]
    skip = robot.exempt_mask(scene)
    nc, ns, npl = len(scene.cap_r), len(scene.sph_r), len(scene.plane_c)
    env = []
    for li, (a, b, rr) in enumerate(links):
        env += [_segment_sx(a, b, ca.DM(ca_), ca.DM(cb)) - rr - cr - cm
                for k, (ca_, cb, cr, cm) in enumerate(zip(scene.cap_a, scene.cap_b, scene.cap_r, scene.cap_m))
                if not skip[li, k]]
        env += [_point_segment_sx(ca.DM(c), a, b) - rr - cr - cm
                for k, (c, cr, cm) in enumerate(zip(scene.sph_c, scene.sph_r, scene.sph_m)) if not skip[li, nc + k]]
        env += [ca.fmin(ca.dot(ca.DM(n), a), ca.dot(ca.DM(n), b)) - pc - rr - pm
                for k, (n, pc, pm) in enumerate(zip(scene.plane_n, scene.plane_c, scene.plane_m))
                if not skip[li, nc + ns + k]]
        env += [_box_sx(a, b, c, Rb, h) - rr - bm
                for k, (c, Rb, h, bm) in enumerate(zip(scene.box_c, scene.box_R, scene.box_h, scene.box_m))
                if not skip[li, nc + ns + npl + k]]
        if g is not None:
            env.append(ca.if_else(g[8] > 0, _segment_sx(a, b, g[0:3], g[3:6]) - rr - g[6] - g[7], ca.inf))
    own = [_segment_sx(*links[i][:2], *links[j][:2]) - links[i][2] - links[j][2] for i, j in robot.self_pairs]
    return env, own


def clearance_function(robot: RobotModel, scene: Scene, name: str = "clearance", design: str = "fixed", p=None):
    """CasADi Function of the smallest clearances [m] (environment, self), as :func:`clearances`.

    ``design="fixed"``: q (n,) -> (environment, self) with the design ``p`` (default the arm
    file's) a constant: the planners' state validity check (one posture at a time, a few
    microseconds). ``design="symbolic"``: (q, p) -> (environment, self), one Function for every
    candidate design (the design loop's batched check, :class:`BatchClearance`).
    """
    import casadi as ca
    kin = robot.kin
    q = ca.SX.sym("q", kin.n)
    if design == "own":   # (q, p, g, m): symbolic design, each posture's own capsule g (9,), pair mask m
        ps, g = ca.SX.sym("p", kin.p.numel()), ca.SX.sym("g", 9)
        m = ca.SX.sym("m", max(1, len(robot.self_pairs)))   # 1: the self pair is checked at this design
        env, own = clearance_terms(robot, scene, q, ps, g)
        env = ca.mmin(ca.vertcat(*env))
        own = ca.mmin(ca.vertcat(*[ca.if_else(m[k] > 0, d, ca.inf) for k, d in enumerate(own)])) if own else ca.inf
        return ca.Function(name, [q, ps, g, m], [env, own], ["q", "p", "g", "m"], ["environment", "self"])
    if design == "pairs":  # (q, p) -> every self pair's surface distance (P,): the structural-pair test
        ps = ca.SX.sym("p", kin.p.numel())
        _, own = clearance_terms(robot, empty_scene(), q, ps)
        return ca.Function(name, [q, ps], [ca.vertcat(*own) if own else ca.DM.zeros(1)], ["q", "p"], ["self"])
    if design == "symbolic":
        ps = ca.SX.sym("p", kin.p.numel())
        env, own = clearance_terms(robot, scene, q, ps)
    else:
        env, own = clearance_terms(robot, scene, q, kin.arm.p0 if p is None else kin.arm.design_vector(p))
    env = ca.mmin(ca.vertcat(*env)) if env else ca.inf
    own = ca.mmin(ca.vertcat(*own)) if own else ca.inf
    if design == "symbolic":
        return ca.Function(name, [q, ps], [env, own], ["q", "p"], ["environment", "self"])
    return ca.Function(name, [q], [env, own], ["q"], ["environment", "self"])


BATCH_C = r"""
#include <math.h>
typedef long long casadi_int_t;
int CLEARANCE_NAME(const double **arg, double **res, casadi_int_t *iw, double *w, int mem);
/* env, own (N,) of postures Q (N, NQ) at design p (NP,), with own capsules G (N, 9) and the
   self-pair mask M (NM,) of that design */
void clearance_batch(long N, const double *Q, const double *p, const double *G, const double *M,
                     double *env, double *own) {
    const double *arg[SZ_ARG > 4 ? SZ_ARG : 4];
    double *res[SZ_RES > 2 ? SZ_RES : 2];
    casadi_int_t iw[SZ_IW > 1 ? SZ_IW : 1];
    double w[SZ_W > 1 ? SZ_W : 1];
    #pragma omp parallel for private(arg, res, iw, w) schedule(static) if (N > 256)
    for (long k = 0; k < N; ++k) {
        arg[0] = Q + k * NQ; arg[1] = p; arg[2] = G + k * 9; arg[3] = M;
        res[0] = env + k; res[1] = own + k;
        CLEARANCE_NAME(arg, res, iw, w, 0);
    }
}
"""

PAIRS_C = r"""
typedef long long casadi_int_t;
int CLEARANCE_NAME(const double **arg, double **res, casadi_int_t *iw, double *w, int mem);
/* D (N, NOUT): every self pair's surface distance of posture Q[k] (NQ,) at design P[k] (NP,) */
void pairs_batch(long N, const double *Q, const double *P, double *D) {
    const double *arg[SZ_ARG > 2 ? SZ_ARG : 2];
    double *res[SZ_RES > 1 ? SZ_RES : 1];
    casadi_int_t iw[SZ_IW > 1 ? SZ_IW : 1];
    double w[SZ_W > 1 ? SZ_W : 1];
    #pragma omp parallel for private(arg, res, iw, w) schedule(static) if (N > 256)
    for (long k = 0; k < N; ++k) {
        arg[0] = Q + k * NQ; arg[1] = P + k * NP;
        res[0] = D + k * NOUT;
        CLEARANCE_NAME(arg, res, iw, w, 0);
    }
}
"""


def _compiled(f, c_name: str, loop: str, group: str, entry: str, **defines):
    """``f`` generated to C with the batch ``loop`` around it, compiled into the content-keyed build
    cache and loaded; returns the loop's ctypes function ``entry``."""
    import casadi as ca
    from casadi_models.codegen import compile_library, load_library
    cg = ca.CodeGenerator(f"{c_name}.c", {"with_header": False})
    cg.add(f)
    gen = cg.dump()
    defines = {"CLEARANCE_NAME": c_name, "SZ_ARG": f.sz_arg(), "SZ_RES": f.sz_res(), "SZ_IW": f.sz_iw(),
               "SZ_W": f.sz_w(), **defines}
    head = "".join(f"#define {k} {v}\n" for k, v in defines.items())
    src = {f"{c_name}.c": gen, "batch.c": head + f'#include "{c_name}.c"\n' + loop}
    lib = compile_library(src, "batch.c", group=group, extra_key=(hashlib.sha256(gen.encode()).hexdigest()[:16],))
    fn = getattr(load_library(str(lib)), entry)
    fn.restype = None
    return str(lib), fn


_DP = np.ctypeslib.ndpointer(np.float64, flags="C_CONTIGUOUS")


def _design_vector(robot: RobotModel, p) -> np.ndarray:
    pv = np.ascontiguousarray(robot.kin.arm.p0 if p is None else robot.kin.arm.design_vector(p), dtype=np.float64)
    return pv if pv.size else np.zeros(1)


@dataclass
class BatchClearance:
    """The symbolic-design clearance Function compiled to C with a loop over postures: the
    design loop's collision check (one call per batch, no Python per posture)."""

    robot: RobotModel
    scene: Scene
    path: str = ""
    _fn: object = field(default=None, repr=False)

    def __post_init__(self):
        f = clearance_function(self.robot, self.scene, "clearance_qp", design="own")
        self.path, self._fn = _compiled(f, "clearance_qp", BATCH_C, "clearance_batch", "clearance_batch",
                                        NQ=self.robot.kin.n)
        self._fn.argtypes = [ctypes.c_long, _DP, _DP, _DP, _DP, _DP, _DP]

    def __call__(self, Q: np.ndarray, p, G: np.ndarray | None = None, mask: np.ndarray | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
        """Environment and self clearances [m] (N,) of postures Q (N, n) at design ``p`` (SI);
        ``G`` (N, 9) each posture's own capsule (None: none); ``mask`` (P,) the self pairs
        (``robot.self_pairs`` order) checked at this design (None: all)."""
        Q = np.ascontiguousarray(np.atleast_2d(Q), dtype=np.float64)
        pv = _design_vector(self.robot, p)
        G = np.zeros((len(Q), 9)) if G is None else np.ascontiguousarray(G, dtype=np.float64)
        P = max(1, len(self.robot.self_pairs))
        M = np.ones(P) if mask is None else np.ascontiguousarray(np.resize(np.asarray(mask, np.float64), P))
        env, own = np.empty(len(Q)), np.empty(len(Q))
        if len(Q):
            self._fn(len(Q), Q, pv, G, M, env, own)
        return env, own


@dataclass
class BatchSelfPairs:
    """Every self pair's surface distance [m] of postures at one design each, compiled to C:
    the structural-pair test of many designs in one call (:func:`structural_pairs_many`)."""

    robot: RobotModel
    path: str = ""
    _fn: object = field(default=None, repr=False)

    def __post_init__(self):
        f = clearance_function(self.robot, empty_scene(), "self_pairs_qp", design="pairs")
        self._n_out = f.size1_out(0)
        self.path, self._fn = _compiled(f, "self_pairs_qp", PAIRS_C, "self_pairs_batch", "pairs_batch",
                                        NQ=self.robot.kin.n, NP=max(1, self.robot.kin.p.numel()), NOUT=self._n_out)
        self._fn.argtypes = [ctypes.c_long, _DP, _DP, _DP]

    def __call__(self, Q: np.ndarray, P: np.ndarray) -> np.ndarray:
        """(N, pairs) distances of postures Q (N, n) at designs P (N, n_p) (SI design vectors)."""
        Q = np.ascontiguousarray(np.atleast_2d(Q), dtype=np.float64)
        P = np.ascontiguousarray(P, dtype=np.float64).reshape(len(Q), -1)
        if P.shape[1] == 0:
            P = np.zeros((len(Q), 1))
        D = np.empty((len(Q), self._n_out))
        if len(Q):
            self._fn(len(Q), Q, P, D)
        return D[:, :len(self.robot.self_pairs)]
