"""Seeded sampling helpers shared by every study."""
from __future__ import annotations

import numpy as np

from casadi_models.arm import Arm


def rng_from(seed: int, *keys: int | str) -> np.random.Generator:
    """A generator for one purpose, spawned from the run's seed and a stable key.

    String keys are hashed with a fixed byte sum so that the stream does not depend
    on Python's per-process hash randomisation.
    """
    words = [seed] + [k if isinstance(k, int) else int.from_bytes(k.encode(), "little") % (2**63) for k in keys]
    return np.random.default_rng(np.random.SeedSequence(words))


def seed_from(seed: int, *keys: int | str) -> int:
    """An integer seed (e.g. of the IK restarts) from the stream :func:`rng_from` ``(seed, *keys)``."""
    return int(rng_from(seed, *keys).integers(2**31))


def sample_joints(arm: Arm, n: int, rng: np.random.Generator, p: np.ndarray | None = None) -> np.ndarray:
    """n joint vectors drawn uniformly within the joint limits, shape (n, arm.n)."""
    lo, hi = arm.joint_limits(p)
    return lo + (hi - lo) * rng.random((n, arm.n))
