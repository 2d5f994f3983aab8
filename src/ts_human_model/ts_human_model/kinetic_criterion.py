"""The kinetic criterion (section V-C): importance of a still arm from its effort and discomfort.

It implements the selector's ``Criterion`` protocol (``ts_selector.criteria``) structurally, so
ts_human_model stays importable without the selector: ``name``, ``weight``,
``score(pool, context)`` and ``fitness(pool, context)``.

For every task space that involves an arm's hand object (e.g. ``A.1[left_hand]``,
``A.4[left_hand,right_hand]``): during the static phases of that arm (smoothed hand speed below
the threshold) the combined cost c gives the importance ``1 / (1 + exp(-k (c / c_th - 1)))``
(0.5 at the threshold c_th). The score is that importance at the mean combined cost over the
arm's static frames of all demonstrations; an arm that is still in less than
``min_static_fraction`` of its frames gets no opinion (NaN): while it moves, the other criteria
decide. Task spaces without a hand get NaN. The fitness is the same importance per time step of
the reference demonstration (NaN while the arm moves).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .model import SIDES


@dataclass(frozen=True)
class ArmCostTrace:
    """Per demonstration: times (N,) s from its start, and per arm combined cost and stillness."""

    times: NDArray[np.float64]
    combined: Mapping[str, NDArray[np.float64]]
    static: Mapping[str, NDArray[np.bool_]]


def trace_from_sequence(sequence: Any) -> ArmCostTrace:
    """An :class:`ArmCostTrace` from a :class:`ts_human_model.pipeline.SequenceResult`."""
    t = np.asarray(sequence.times, dtype=float)
    return ArmCostTrace(t - t[0], {s: np.asarray(sequence.combined[s]) for s in SIDES},
                        {s: np.asarray(sequence.static[s], dtype=bool) for s in SIDES})


class KineticCriterion:
    """Criterion ``kinetic`` over hand task spaces (see module doc).

    traces: demonstration index -> ArmCostTrace; hand_objects: arm side -> pool object name.
    """

    modifier = False

    def __init__(self, traces: Mapping[int, ArmCostTrace],
                 hand_objects: Mapping[str, str] | None = None, weight: float = 1.0,
                 threshold: float = 0.25, steepness: float = 4.0,
                 min_static_fraction: float = 0.2, name: str = 'kinetic') -> None:
        self.name = name
        self.weight = float(weight)
        self.traces = dict(traces)
        self.hand_objects = dict(hand_objects or {'left': 'left_hand', 'right': 'right_hand'})
        self.threshold = float(threshold)
        self.steepness = float(steepness)
        self.min_static_fraction = float(min_static_fraction)

    def importance(self, combined: NDArray[np.float64] | float) -> NDArray[np.float64]:
        """Logistic map of the combined cost: 0.5 at the threshold, towards 1 above it."""
        c = np.asarray(combined, dtype=float)
        return 1.0 / (1.0 + np.exp(-self.steepness * (c / self.threshold - 1.0)))

    def _arms(self, objects: list[str]) -> list[str]:
        return [side for side, obj in self.hand_objects.items() if obj in objects]

    def arm_score(self, side: str, demonstrations: list[int] | None = None) -> float:
        """Importance of one arm over the (given) demonstrations, NaN if it rarely stays still."""
        keys = demonstrations if demonstrations is not None else list(self.traces)
        costs, n_total = [], 0
        for k in keys:
            trace = self.traces.get(k)
            if trace is None:
                continue
            static = np.asarray(trace.static[side], dtype=bool)
            n_total += len(static)
            costs.append(np.asarray(trace.combined[side])[static])
        if n_total == 0:
            return float('nan')
        still = np.concatenate(costs) if costs else np.zeros(0)
        if len(still) < self.min_static_fraction * n_total:
            return float('nan')
        return float(self.importance(float(np.mean(still))))

    def score(self, pool: Any, context: Any) -> dict[str, float]:
        """Score per task space name of ``pool`` (NaN for spaces without a hand)."""
        demos = [d.index for d in pool.demonstrations]
        arm = {side: self.arm_score(side, demos) for side in self.hand_objects}
        out = {}
        for space in pool.task_spaces:
            values = [arm[s] for s in self._arms(list(_objects(space, pool)))
                      if np.isfinite(arm[s])]
            out[space.name] = float(np.mean(values)) if values else float('nan')
        return out

    def fitness(self, pool: Any, context: Any) -> NDArray[np.float64] | None:
        """(T, D_pool) importance over the reference demonstration's time grid (NaN = moving)."""
        times = getattr(context, 'times', None)
        ref = getattr(context, 'reference_index', None)
        if times is None or ref is None:
            return None
        demo_index = pool.demonstrations[ref].index
        trace = self.traces.get(demo_index)
        D = sum(len(s.dims) for s in pool.task_spaces)
        out = np.full((len(times), D), np.nan)
        if trace is None:
            return out
        t = np.asarray(times, dtype=float) - float(times[0])
        per_arm = {}
        for side in self.hand_objects:
            c = np.interp(t, trace.times, np.asarray(trace.combined[side], dtype=float))
            still = np.interp(t, trace.times, np.asarray(trace.static[side], dtype=float)) >= 0.5
            per_arm[side] = np.where(still, self.importance(c), np.nan)
        col = 0
        for space in pool.task_spaces:
            arms = self._arms(list(_objects(space, pool)))
            if arms:
                stack = np.stack([per_arm[s] for s in arms])
                n = np.isfinite(stack).sum(axis=0)
                value = np.where(n > 0, np.nansum(stack, axis=0) / np.maximum(n, 1), np.nan)
                out[:, col:col + len(space.dims)] = value[:, None]
            col += len(space.dims)
        return out


def _objects(space: Any, pool: Any) -> list[str]:
    """Object names of a task space; role names (salient/other) resolve through the pool."""
    objects = list(getattr(space, 'objects', []))
    resolved = []
    salients = list(getattr(pool, 'salients', []) or [])
    for o in objects:
        if o in ('salient', 'other') and salients:
            names = getattr(pool, 'objects', [])
            s = salients[0]
            if o == 'salient' and s:
                resolved.append(s)
            elif o == 'other' and s:
                resolved.extend(n for n in names if n != s)
        else:
            resolved.append(o)
    return resolved
