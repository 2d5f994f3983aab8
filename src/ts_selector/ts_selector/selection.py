"""The task space selector (paper section IV): scores, selection under conflicts, blending.

1. Every criterion scores every task space; the combined score is the weighted mean of the
   criteria that have an opinion (finite score) on it.
2. Exclusive selection for the representation: task spaces in order of combined score; a space
   is taken if its score is at least ``min_score`` and at least ``relative_threshold`` times the
   best score, it is not an alias of a named space (a role-based space whose roles resolve to the
   same objects in every demonstration), and the stacked task Jacobian of the chosen spaces plus
   it keeps full row rank (``conflict_method='jacobian'``; or the predefined conflict groups,
   ``'predefined'``). Between two conflicting spaces this is winner-takes-all; in general it is
   greedy by score.
3. The demonstrations are aligned by DTW on the selected spaces (stacked, radians scaled to
   metres) to the reference demonstration (medoid: least summed DTW distance to the others); the
   same warping paths align every pool column, so all task spaces share one time grid.
4. Time-continuous fitness for reproduction: fitness(t, i) per dimension, the weighted mean of the
   criteria's time-resolved fitness (a criterion without one contributes its constant score);
   B_t^(ii) = fitness(t, i) (eq. 8), or only the variance criterion's eq. 7 when
   ``blending='eq7'``. Among conflicting spaces, per time step only the fittest ones stay active
   (same greedy rule on the per-step fitness).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ts_pool.conflicts import jacobian_full_row_rank, predefined_conflict, redundant
from ts_pool.pool import TaskSpacePool
from ts_pool.task_spaces import TaskSpace

from . import dtw
from .criteria import (
    AttentionCriterion,
    Criterion,
    CriterionContext,
    VarianceConfig,
    VarianceCriterion,
    unit_scale,
)
from .errors import InputError, SelectorError


@dataclass(frozen=True)
class SelectionConfig:
    """Options of the selector (module doc)."""

    min_score: float = 0.6
    relative_threshold: float = 0.6
    conflict_method: str = 'jacobian'
    blending: str = 'eq8'
    variance: VarianceConfig = field(default_factory=VarianceConfig)

    def __post_init__(self) -> None:
        if self.conflict_method not in ('jacobian', 'predefined'):
            raise SelectorError(
                f"conflict_method must be 'jacobian' or 'predefined', got {self.conflict_method!r}")
        if self.blending not in ('eq7', 'eq8'):
            raise SelectorError(f"blending must be 'eq7' or 'eq8', got {self.blending!r}")


@dataclass
class SpaceResult:
    """Outcome for one task space: criterion scores, combined score, rank, selected, reason."""

    name: str
    kind: str
    objects: list[str]
    unit: str
    conflict_group: str
    scores: dict[str, float]
    score: float
    rank: int
    selected: bool
    reason: str
    dissimilarity: float


@dataclass
class SelectionResult:
    """Everything the selector decides.

    ``selected`` task space names (in selection order); ``spaces`` one :class:`SpaceResult` per
    pool task space, ranked; ``dimension_names`` the selected dimensions; ``times`` (T,) the
    common time grid (s, from the reference demonstration); ``blending`` (T, D_selected) the
    diagonal of B_t (eq. 7 or 8); ``aligned`` (J, T, D_selected) the demonstrations DTW-aligned
    to the reference in the selected dimensions; ``fitness`` (T, n_spaces) per task space (mean
    over its dims) and ``active`` (T, n_spaces) the time-continuous selection, columns in
    ``space_names`` order; ``demonstrations`` indices; ``reference`` the reference index.
    """

    selected: list[str]
    spaces: list[SpaceResult]
    criteria: list[str]
    dimension_names: list[str]
    times: NDArray[np.float64]
    blending: NDArray[np.float64]
    blending_rule: str
    aligned: NDArray[np.float64]
    fitness: NDArray[np.float64]
    active: NDArray[np.bool_]
    space_names: list[str]
    demonstrations: list[int]
    reference: int

    def to_json(self) -> dict[str, Any]:
        """Machine-readable result (documented in docs/selector.md)."""

        def num(v: float) -> float | None:
            return None if not math.isfinite(v) else float(v)

        return {
            'selected': list(self.selected),
            'criteria': list(self.criteria),
            'demonstrations': list(self.demonstrations),
            'reference_demonstration': int(self.reference),
            'blending_rule': self.blending_rule,
            'dimension_names': list(self.dimension_names),
            'task_spaces': [
                {
                    'name': s.name,
                    'kind': s.kind,
                    'objects': list(s.objects),
                    'unit': s.unit,
                    'conflict_group': s.conflict_group,
                    'scores': {k: num(v) for k, v in s.scores.items()},
                    'score': num(s.score),
                    'dissimilarity': num(s.dissimilarity),
                    'rank': s.rank,
                    'selected': s.selected,
                    'reason': s.reason,
                }
                for s in self.spaces
            ],
        }


def default_criteria() -> list[Criterion]:
    """Variance (weight 1.0) and attention (weight 0.5)."""
    return [VarianceCriterion(1.0), AttentionCriterion(0.5)]


def combine(scores: dict[str, float], weights: dict[str, float],
            modifiers: frozenset[str] = frozenset()) -> float:
    """Weighted mean of the finite criterion scores; NaN if no criterion that is not a
    modifier (attention) has a finite score."""
    num = den = 0.0
    evidence = False
    for name, v in scores.items():
        if math.isfinite(v):
            num += weights[name] * v
            den += weights[name]
            evidence = evidence or name not in modifiers
    return num / den if den > 0 and evidence else float('nan')


_CONFLICT_CACHE: dict[tuple[int, str, frozenset[str]], bool] = {}


def _conflicts(method: str, spaces: Sequence[TaskSpace], pool: TaskSpacePool) -> bool:
    # the answer depends only on the set, the pool's objects and roles: cache it per pool
    key = (id(pool), method, frozenset(s.name for s in spaces))
    hit = _CONFLICT_CACHE.get(key)
    if hit is not None:
        return hit
    if method == 'predefined':
        value = predefined_conflict(spaces, pool.objects, pool.roles)
    else:
        value = not jacobian_full_row_rank(spaces, pool.objects, pool.roles)
    _CONFLICT_CACHE[key] = value
    return value


def _static_basis(candidate: TaskSpace, static: Sequence[TaskSpace], pool: TaskSpacePool,
                  config: SelectionConfig) -> list[TaskSpace]:
    """The static task spaces that may make ``candidate`` redundant: neither the candidate
    itself nor a static space that conflicts with it (shares its rows, e.g. A.3 of the same
    object), which only says the same thing; otherwise a static space could never be chosen
    once anything is, and such spaces are exactly the ones only the kinetic criterion
    speaks for."""
    return [t for t in static if t is not candidate and t.name != candidate.name
            and not _conflicts(config.conflict_method, [t, candidate], pool)]


def alignment_series(pool: TaskSpacePool, selected: Sequence[str], config: VarianceConfig,
                     ) -> list[NDArray[np.float64]]:
    """The series that drive the alignment: per demonstration the ``selected`` task spaces
    stacked (all non-alias spaces if none is selected), radians scaled to metres."""
    by_name = {s.name: s for s in pool.task_spaces}
    drive = ([by_name[n] for n in selected] if selected
             else [s for s in pool.task_spaces if not s.alias_of])
    return [
        np.hstack([d.values[:, pool.columns(s.name)] * unit_scale(s.unit, config) for s in drive])
        for d in pool.demonstrations
    ]


def align_to_reference(
    series: Sequence[NDArray[np.float64]], full: Sequence[NDArray[np.float64]],
    backend: str = 'dtaidistance',
) -> tuple[int, NDArray[np.float64]]:
    """DTW-align demonstrations to their medoid.

    ``series`` (n_j, d) drive the alignment; ``full`` (n_j, D) are the columns that are aligned.
    Returns the reference position in the list and aligned (J, n_ref, D): for every reference
    sample, the mean of the samples of demonstration j the warping path maps onto it.
    """
    ref, paths = dtw.medoid_paths(series, backend)
    n_ref = len(series[ref])
    out = np.empty((len(series), n_ref, full[0].shape[1]))
    for j, (path, f) in enumerate(zip(paths, full, strict=True)):
        if path is None:
            out[j] = f
            continue
        acc = np.zeros((n_ref, f.shape[1]))
        cnt = np.zeros(n_ref)
        np.add.at(acc, path[:, 1], f[path[:, 0]])
        np.add.at(cnt, path[:, 1], 1.0)
        out[j] = acc / cnt[:, None]
    return ref, out


def select(
    pool: TaskSpacePool,
    criteria: Sequence[Criterion] | None = None,
    config: SelectionConfig | None = None,
) -> SelectionResult:
    """Run the selector on ``pool`` (module doc)."""
    config = config or SelectionConfig()
    criteria = list(criteria) if criteria is not None else default_criteria()
    _CONFLICT_CACHE.clear()
    if len(pool.demonstrations) < 2:
        raise InputError(
            f'the selector needs at least 2 demonstrations, the pool has '
            f'{len(pool.demonstrations)} ({[d.index for d in pool.demonstrations]})')
    for d in pool.demonstrations:
        if not np.all(np.isfinite(d.values)):
            raise InputError(f'demonstration {d.index} holds NaN or infinite pool values')
    context = CriterionContext(variance=config.variance)
    names = [c.name for c in criteria]
    if len(set(names)) != len(names):
        raise SelectorError(f'criterion names must be unique, got {names}')
    weights = {c.name: float(c.weight) for c in criteria}
    modifiers = frozenset(c.name for c in criteria if getattr(c, 'modifier', False))
    per_criterion = {c.name: c.score(pool, context) for c in criteria}
    rows = []
    for s in pool.task_spaces:
        scores = {c: float(per_criterion[c].get(s.name, float('nan'))) for c in names}
        rows.append((s, scores, combine(scores, weights, modifiers)))
    static = [s for s in pool.task_spaces
              if context.motion.get(s.name, np.inf) < config.variance.static_threshold_m]
    rows.sort(key=lambda r: (-(r[2] if math.isfinite(r[2]) else -1.0), r[0].alias_of != '',
                             r[0].name))
    finite = [r[2] for r in rows if math.isfinite(r[2]) and not r[0].alias_of]
    best = max(finite) if finite else float('nan')
    chosen: list[TaskSpace] = []
    results: list[SpaceResult] = []
    for rank, (s, scores, score) in enumerate(rows, start=1):
        reason = 'selected'
        if s.alias_of:
            reason = f'same as {s.alias_of} in every demonstration'
        elif not math.isfinite(score):
            reason = 'no criterion has an opinion (static)'
        elif score < config.min_score:
            reason = f'score below min_score {config.min_score}'
        elif score < config.relative_threshold * best:
            reason = f'score below {config.relative_threshold} x best'
        elif _conflicts(config.conflict_method, [*chosen, s], pool):
            winners = [c.name for c in chosen if _conflicts(config.conflict_method, [c, s], pool)]
            reason = f'conflicts with {", ".join(winners or [c.name for c in chosen])}'
        elif chosen and redundant(s, [*chosen, *_static_basis(s, static, pool, config)],
                                  pool.objects, pool.roles):
            reason = f'redundant: determined by {", ".join(c.name for c in chosen)} and the ' \
                     'static task spaces'
        else:
            chosen.append(s)
        results.append(SpaceResult(
            name=s.name, kind=s.kind, objects=list(s.objects), unit=s.unit,
            conflict_group=s.conflict_group, scores=scores, score=score, rank=rank,
            selected=reason == 'selected', reason=reason,
            dissimilarity=context.dissimilarity.get(s.name, float('nan')),
        ))
    series = alignment_series(pool, [s.name for s in chosen], config.variance)
    ref, aligned_all = align_to_reference(series, [d.values for d in pool.demonstrations],
                                          config.variance.dtw_backend)
    times = pool.demonstrations[ref].times.copy()
    context.times, context.aligned, context.reference_index = times, aligned_all, ref
    fitness_dims = _fitness(pool, criteria, context, per_criterion, weights, config)
    sel_cols = np.concatenate([np.arange(pool.columns(s.name).start, pool.columns(s.name).stop)
                               for s in chosen]) if chosen else np.zeros(0, dtype=int)
    space_fitness = np.stack([fitness_dims[:, pool.columns(s.name)].mean(axis=1)
                              for s in pool.task_spaces], axis=1)
    active = _active(pool, space_fitness, config)
    return SelectionResult(
        selected=[s.name for s in chosen],
        spaces=results,
        criteria=names,
        dimension_names=[d for s in chosen for d in s.dimension_names],
        times=times,
        blending=fitness_dims[:, sel_cols],
        blending_rule=config.blending,
        aligned=aligned_all[:, :, sel_cols],
        fitness=space_fitness,
        active=active,
        space_names=[s.name for s in pool.task_spaces],
        demonstrations=[d.index for d in pool.demonstrations],
        reference=pool.demonstrations[ref].index,
    )


def _fitness(pool: TaskSpacePool, criteria: Sequence[Criterion], context: CriterionContext,
             per_criterion: dict[str, dict[str, float]], weights: dict[str, float],
             config: SelectionConfig) -> NDArray[np.float64]:
    T, D = context.aligned.shape[1], context.aligned.shape[2]  # type: ignore[union-attr]
    if config.blending == 'eq7':
        f = VarianceCriterion().fitness(pool, context)
        if f is None:
            raise SelectorError('eq. 7 needs the aligned demonstrations')
        return f
    num = np.zeros((T, D))
    den = np.zeros((T, D))
    for c in criteria:
        f = c.fitness(pool, context)
        if f is None:
            row = np.concatenate([np.full(len(s.dims), per_criterion[c.name].get(
                s.name, float('nan'))) for s in pool.task_spaces])
            f = np.tile(row, (T, 1))
        f = np.asarray(f, dtype=float)
        if f.shape != (T, D):
            raise SelectorError(
                f'criterion {c.name!r} returned fitness of shape {f.shape}, expected {(T, D)}')
        ok = np.isfinite(f)
        num += np.where(ok, weights[c.name] * f, 0.0)
        den += np.where(ok, weights[c.name], 0.0)
    return np.where(den > 0, num / np.where(den > 0, den, 1.0), 0.0)


def _active(pool: TaskSpacePool, space_fitness: NDArray[np.float64],
            config: SelectionConfig) -> NDArray[np.bool_]:
    T, n = space_fitness.shape
    active = np.zeros((T, n), dtype=bool)
    spaces = pool.task_spaces
    usable = [i for i, s in enumerate(spaces) if not s.alias_of]
    for t in range(T):
        order = sorted(usable, key=lambda i: -space_fitness[t, i])
        best = space_fitness[t, order[0]] if order else 0.0
        chosen: list[TaskSpace] = []
        for i in order:
            f = space_fitness[t, i]
            if f <= 0 or f < config.min_score or f < config.relative_threshold * best:
                break
            if not _conflicts(config.conflict_method, [*chosen, spaces[i]], pool):
                chosen.append(spaces[i])
                active[t, i] = True
    return active
