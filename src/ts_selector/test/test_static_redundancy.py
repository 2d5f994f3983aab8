"""Redundancy check of static task spaces (the kinetic criterion's case): a static space is not
"determined by" itself or by a static space that says the same thing (its conflict twin)."""

from __future__ import annotations

import numpy as np

from ts_pool.demonstration import RawDemonstration
from ts_pool.pool import build_pool
from ts_selector.criteria import AttentionCriterion, VarianceCriterion
from ts_selector.selection import select


class HeldStill:
    """Speaks only for the held object's position spaces (as the kinetic criterion does)."""

    name = 'kinetic'
    weight = 1.0
    modifier = False

    def __init__(self, held: str, value: float = 0.95) -> None:
        self.held = held
        self.value = value

    def score(self, pool, context) -> dict[str, float]:
        return {s.name: (self.value if list(s.objects) == [self.held] and s.kind in ('A.1', 'A.3')
                         else float('nan')) for s in pool.task_spaces}

    def fitness(self, pool, context):
        return None


def _demos() -> list[RawDemonstration]:
    # red draws the same figure in every demonstration, blue is held still
    rng = np.random.default_rng(3)
    demos = []
    for j in range(4):
        n = 80
        u = np.linspace(0, 1, n)[:, None]
        red = (np.array([0.3, 0.0, 0.8]) + np.hstack(
            [0.2 * np.sin(2 * np.pi * u), 0.1 * np.sin(4 * np.pi * u), 0 * u])
            + rng.normal(0, 0.001, (n, 3)))
        blue = np.array([0.0, 0.3, 0.9]) + rng.normal(0, 0.001, (n, 3))
        q = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
        demos.append(RawDemonstration(j, np.linspace(0, 4, n), {'red': red, 'blue': blue},
                                      {'red': q, 'blue': q.copy()}, None))
    return demos


def test_static_space_with_an_opinion_is_selected_next_to_a_moving_one() -> None:
    pool = build_pool(_demos())
    result = select(pool, [VarianceCriterion(1.0), AttentionCriterion(0.5), HeldStill('blue')])
    assert result.selected == ['A.1[red]', 'A.1[blue]']
    by_name = {s.name: s for s in result.spaces}
    assert by_name['A.3[blue]'].reason == 'conflicts with A.1[blue]'
    # the relative space stays out: it conflicts with the two absolute ones
    assert not by_name['A.4[blue,red]'].selected


def test_static_spaces_still_make_relative_spaces_redundant() -> None:
    # without an opinion on blue, A.4 is determined by A.1[red] and the static blue
    pool = build_pool(_demos())
    result = select(pool)
    assert result.selected == ['A.1[red]']
    reason = {s.name: s.reason for s in result.spaces}['A.4[blue,red]']
    assert reason.startswith('redundant')
