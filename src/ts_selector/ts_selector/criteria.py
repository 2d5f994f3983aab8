"""Selection criteria (paper section V) and the interface other criteria implement.

A criterion gives every task space of the pool a score in [0, 1] (NaN = no opinion, e.g. the
variance criterion on a task space that never moves) and may give a time-resolved fitness
(T, D) on the common, DTW-aligned time grid of the :class:`CriterionContext` (eq. 8). The
kinetic criterion of ts_human_model implements the same :class:`Criterion` protocol.

Variance criterion (V-B). For task space i and demonstrations j, k, the optimal DTW warping path
P (length L) gives the squared distances c_l of its steps; the pair's normalised distance is
their trimmed RMS per dimension, ``delta_jk = sqrt(mean of the (1 - trim) L smallest c_l / D_i)``
(``trim_fraction`` = 0.25 by default; with 0 it is DTW(T_ij, T_ik) / sqrt(L D_i)), so spaces of
different dimensionality and demonstrations of different length compare; trimming lets a task
space whose demonstrations agree for most of the movement (e.g. relative to the glass once the
bottle has been brought there from an arbitrary start) count as similar. The space's
dissimilarity d_i is the mean of delta_jk over all pairs. Units: a space in radians is
compared with spaces in metres through a characteristic length ``orientation_length_m`` (l):
an angle theta is worth the arc length ``l * theta`` (the displacement of a point at distance l
from the object's centre, default l = 0.1 m); every d_i is therefore in metres. The score is
``s_i = (min_k d_k + eps) / (d_i + eps)`` over the moving spaces (eps = ``noise_floor_m``, the
tracking noise level), so the most similar space scores 1 and a space twice as far above the noise
floor scores about 0.5. A space whose demonstrations all stay within ``static_threshold_m``
(0.05 m) of their first sample (metre-equivalent, after a ``motion_window``-sample moving
average against tracking noise) carries no movement and gets NaN (similarity cannot explain it;
paper V-C). Time-resolved fitness: eq. 7 on the inter-trial standard deviation of the aligned
demonstrations.

Attention criterion (V-A). The score of a task space is the fraction of demonstrations in which
it involves the salient object (role-based spaces with ``salient``: 1); NaN when no demonstration
has a salient object. Its fitness is that score at every time step.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from ts_pool.pool import TaskSpacePool
from ts_pool.task_spaces import resolve

from . import dtw


@dataclass(frozen=True)
class VarianceConfig:
    """Options of the variance criterion and of eq. 7 (see module doc)."""

    orientation_length_m: float = 0.1
    noise_floor_m: float = 0.005
    static_threshold_m: float = 0.05
    motion_window: int = 7
    trim_fraction: float = 0.25
    dtw_backend: str = 'dtaidistance'
    w_max: float = 1.0
    sigma_max_m: float = 0.05


@dataclass
class CriterionContext:
    """What criteria may read beyond the pool.

    ``times`` (T,) and ``aligned`` (J, T, D_pool) are the demonstrations aligned to the common
    reference (all pool columns); they are None while scores are computed (before selection).
    ``dissimilarity`` per task space (metres), filled by the variance criterion.
    """

    variance: VarianceConfig = field(default_factory=VarianceConfig)
    times: NDArray[np.float64] | None = None
    aligned: NDArray[np.float64] | None = None
    reference_index: int | None = None
    dissimilarity: dict[str, float] = field(default_factory=dict)
    motion: dict[str, float] = field(default_factory=dict)
    pair_distances: dict[str, NDArray[np.float64]] = field(default_factory=dict)


@runtime_checkable
class Criterion(Protocol):
    """A selection criterion: ``name``, ``weight`` in the combined score, ``score`` and
    ``fitness`` (return None when it has no time-resolved opinion).

    Optional attribute ``modifier`` (default False): a modifier criterion (attention) weighs in
    the combined score only where a non-modifier criterion (variance, kinetic) has an opinion,
    so that it cannot select a task space on its own.
    """

    name: str
    weight: float

    def score(self, pool: TaskSpacePool, context: CriterionContext) -> dict[str, float]:
        """Score in [0, 1] (or NaN = no opinion) for every task space name of ``pool``."""
        ...

    def fitness(self, pool: TaskSpacePool, context: CriterionContext,
                ) -> NDArray[np.float64] | None:
        """Time-resolved fitness (T, D_pool) on ``context.times``, or None."""
        ...


def unit_scale(unit: str, config: VarianceConfig) -> float:
    """Factor turning a distance in ``unit`` into metres (radians: the characteristic length)."""
    return config.orientation_length_m if unit == 'rad' else 1.0


def motion_extent(series: NDArray[np.float64], window: int) -> float:
    """Largest distance of the moving-average-smoothed series (``window`` samples) from its
    smoothed first sample: how far a task space moves, robust to tracking noise."""
    w = max(1, min(int(window), len(series)))
    kernel = np.ones(w) / w
    smooth = np.stack([np.convolve(series[:, k], kernel, mode='valid')
                       for k in range(series.shape[1])], axis=1)
    return float(np.max(np.linalg.norm(smooth - smooth[0], axis=1)))


def trimmed_rms(step_cost: NDArray[np.float64], dims: int, trim_fraction: float) -> float:
    """RMS per dimension of the per-step distance along a warping path, leaving out the
    ``trim_fraction`` largest steps (0: the path-normalised DTW distance
    DTW / sqrt(L * D))."""
    c = np.sort(step_cost)
    keep = max(1, int(np.ceil((1.0 - trim_fraction) * c.size)))
    return float(np.sqrt(np.mean(c[:keep]) / dims))


def trimmed_rms_many(step_cost: NDArray[np.float64], bounds: NDArray[np.intp], dims: int,
                     trim_fraction: float) -> NDArray[np.float64]:
    """:func:`trimmed_rms` of every path of a :class:`dtw.PairBatch` (``step_cost[bounds[p]:
    bounds[p + 1]]`` for pair p), bit-identical: one row-wise sort of all of them (padded with
    +inf), then the kept prefix of every row."""
    L = np.diff(bounds)
    if len(L) == 0:
        return np.zeros(0)
    keep = np.maximum(1, np.ceil((1.0 - trim_fraction) * L).astype(np.intp))
    c = np.full((len(L), int(L.max())), np.inf)
    c[np.repeat(np.arange(len(L)), L),
      np.arange(int(L.sum())) - np.repeat(bounds[:-1] - bounds[0], L)] = \
        step_cost[bounds[0]:bounds[-1]]
    c.sort(axis=1)
    sums = np.array([c[p, :k].sum() for p, k in enumerate(keep.tolist())])
    return np.sqrt(sums / keep / dims)


def pairwise_dtw(series: dict[str, list[NDArray[np.float64]]], backend: str = 'dtaidistance',
                 ) -> dict[str, dtw.PairBatch]:
    """The variance criterion's DTW step: every pair j < k of demonstrations in every task
    space (``series``: name -> the J demonstrations' (n_j, D_i) trajectories), one
    :func:`dtw.all_pairs` batch per dimensionality. Returns name -> its J (J-1) / 2 pairs in
    the order (0,1), (0,2), ..., (J-2,J-1).

    Task spaces whose trajectories are bit-identical in every demonstration (a role-based
    space and the named space its roles resolve to in every demonstration, e.g.
    ``A.1[salient]`` and ``A.1[red]`` when red is always the salient object) share one
    computation: identical input, identical result."""
    first: dict[tuple[tuple[tuple[int, ...], ...], bytes], str] = {}
    same_as: dict[str, str] = {}
    for name, trajectories in series.items():
        key = (tuple(t.shape for t in trajectories),
               b''.join(np.ascontiguousarray(t).tobytes() for t in trajectories))
        same_as[name] = first.setdefault(key, name)
    out: dict[str, dtw.PairBatch] = {}
    by_dim: dict[int, list[str]] = {}
    for name in first.values():
        by_dim.setdefault(series[name][0].shape[1], []).append(name)
    for names in by_dim.values():
        batch = dtw.all_pairs([series[n] for n in names], backend)
        per = len(batch) // len(names)
        for q, name in enumerate(names):
            out[name] = batch.part(q * per, (q + 1) * per)
    return {name: out[same_as[name]] for name in series}


def eq7(sigma: NDArray[np.float64], w_max: float | NDArray[np.float64],
        sigma_max: float | NDArray[np.float64]) -> NDArray[np.float64]:
    """Eq. 7: w_max - w_max / sigma_max * sigma for sigma < sigma_max, else 0."""
    b = w_max - (w_max / sigma_max) * sigma
    return np.where(sigma < sigma_max, b, 0.0)


class VarianceCriterion:
    """Inter-trial similarity by pairwise multi-dimensional DTW (module doc)."""

    name = 'variance'

    def __init__(self, weight: float = 1.0) -> None:
        self.weight = weight

    def score(self, pool: TaskSpacePool, context: CriterionContext) -> dict[str, float]:
        cfg = context.variance
        J = len(pool.demonstrations)
        keys = [(j, k) for j in range(J) for k in range(j + 1, J)]
        series: dict[str, list[NDArray[np.float64]]] = {}
        for space in pool.task_spaces:
            scale = unit_scale(space.unit, cfg)
            series[space.name] = [t * scale for t in pool.trajectories(space.name)]
            context.motion[space.name] = max(
                motion_extent(s, cfg.motion_window) for s in series[space.name])
        results = pairwise_dtw(series, cfg.dtw_backend)
        rows, cols = np.triu_indices(J, 1)  # the pair order (0,1), (0,2), ... of pairwise_dtw
        d: dict[str, float] = {}
        for space in pool.task_spaces:
            delta = np.zeros((J, J))
            batch = results[space.name]
            delta[rows, cols] = trimmed_rms_many(batch.step_cost, batch.bounds,
                                                 len(space.dims), cfg.trim_fraction)
            delta[cols, rows] = delta[rows, cols]
            context.pair_distances[space.name] = delta
            d[space.name] = float(np.mean(delta[rows, cols])) if keys else 0.0
        context.dissimilarity = d
        moving = [n for n in d if context.motion[n] >= cfg.static_threshold_m]
        if not moving:
            return {n: float('nan') for n in d}
        best = min(d[n] for n in moving)
        eps = cfg.noise_floor_m
        return {
            n: (best + eps) / (d[n] + eps) if n in moving else float('nan') for n in d
        }

    def fitness(self, pool: TaskSpacePool, context: CriterionContext,
                ) -> NDArray[np.float64] | None:
        if context.aligned is None:
            return None
        cfg = context.variance
        sigma = inter_trial_std(context.aligned)
        sigma_max = np.concatenate([
            np.full(len(s.dims), cfg.sigma_max_m / unit_scale(s.unit, cfg))
            for s in pool.task_spaces
        ])
        return eq7(sigma, cfg.w_max, sigma_max)


def inter_trial_std(aligned: NDArray[np.float64]) -> NDArray[np.float64]:
    """Time-resolved inter-trial standard deviation sigma_t (T, D) of aligned (J, T, D)."""
    return np.std(aligned, axis=0, ddof=1) if aligned.shape[0] > 1 else np.zeros(aligned.shape[1:])


class AttentionCriterion:
    """Importance from the salient object of each demonstration (module doc)."""

    name = 'attention'
    modifier = True

    def __init__(self, weight: float = 0.5) -> None:
        self.weight = weight

    def score(self, pool: TaskSpacePool, context: CriterionContext) -> dict[str, float]:
        salients = pool.salients
        if not any(s is not None for s in salients):
            return {s.name: float('nan') for s in pool.task_spaces}
        out = {}
        for space in pool.task_spaces:
            hits = 0
            for roles in pool.roles:
                s = roles[0]
                if s is None:
                    continue
                if 'salient' in space.objects or s in resolve(space, roles, pool.objects):
                    hits += 1
            out[space.name] = hits / len(salients)
        return out

    def fitness(self, pool: TaskSpacePool, context: CriterionContext,
                ) -> NDArray[np.float64] | None:
        if context.times is None:
            return None
        scores = self.score(pool, context)
        row = np.concatenate([np.full(len(s.dims), scores[s.name]) for s in pool.task_spaces])
        return np.tile(row, (len(context.times), 1))
