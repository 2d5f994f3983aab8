"""Synthetic demonstrations for the selector's unit tests (no ts_sim needed)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from ts_pool.demonstration import RawDemonstration

UP = np.array([0.0, 0.0, 0.0, 1.0])


def leapfrog_demos(seed: int = 0, n_demos: int = 4, noise: float = 0.002,
                   rate: float = 20.0) -> list[RawDemonstration]:
    """Paper's leapfrog: the salient object hops over the other one (alternating movers, random
    placements, random start offset relative to the other object, random time warp)."""
    rng = np.random.default_rng(seed)
    demos = []
    for j in range(n_demos):
        mover, other = ('red', 'green') if j % 2 == 0 else ('green', 'red')
        base = np.array([rng.uniform(-0.2, 0.2), rng.uniform(-0.3, 0.3), 0.75])
        start = np.array([rng.uniform(-0.03, 0.03), -0.15 + rng.uniform(-0.03, 0.03), 0.0])
        dur = rng.uniform(2.5, 3.5)
        n = int(dur * rate)
        t = np.linspace(0.0, dur, n)
        u = t / dur
        u = u + rng.uniform(-0.2, 0.2) * np.sin(np.pi * u) / np.pi
        rel = np.stack([start[0] * (1 - u), start[1] + (0.15 - start[1]) * u,
                        0.17 * np.sin(np.pi * u)], axis=1)
        pos = {other: np.tile(base, (n, 1)), mover: base + rel}
        pos = {k: v + rng.normal(0.0, noise, v.shape) for k, v in pos.items()}
        ori = {k: np.tile(UP, (n, 1)) for k in pos}
        demos.append(RawDemonstration(j, t, pos, ori, mover))
    return demos


@pytest.fixture
def leapfrog() -> Callable[..., list[RawDemonstration]]:
    return leapfrog_demos
