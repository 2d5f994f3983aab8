"""Selector core: criteria, units rule, selection under conflicts, eq. 7 and eq. 8."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from ts_pool.demonstration import RawDemonstration
from ts_pool.pool import PoolDemonstration, TaskSpacePool, build_pool
from ts_pool.task_spaces import make_space
from ts_selector.criteria import (
    AttentionCriterion,
    Criterion,
    CriterionContext,
    VarianceConfig,
    VarianceCriterion,
    eq7,
)
from ts_selector.errors import InputError
from ts_selector.selection import SelectionConfig, select


def test_core_does_not_import_rclpy() -> None:
    code = ('import sys, ts_selector.selection, ts_selector.offline; '
            "sys.exit('rclpy' in sys.modules)")
    assert subprocess.run([sys.executable, '-c', code], check=False).returncode == 0


def test_leapfrog_selects_position_relative_to_salient(leapfrog) -> None:
    pool = build_pool(leapfrog(seed=2))
    result = select(pool)
    assert result.selected == ['A.5[salient,other]']
    top = result.spaces[0]
    assert top.name == 'A.5[salient,other]' and top.rank == 1 and top.selected
    absolute = next(s for s in result.spaces if s.name == 'A.1[red]')
    assert absolute.scores['variance'] < 0.5 * top.scores['variance']


def test_winner_takes_all_between_conflicting_spaces() -> None:
    # the object always ends at one spot (A.1) from random starts; A.3 is similar at the start
    rng = np.random.default_rng(5)
    demos = []
    for j in range(5):
        n = 60
        u = np.linspace(0, 1, n)[:, None]
        start = np.array([rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), 0.75])
        goal = np.array([0.1, 0.1, 0.75])
        reach = np.minimum(u / 0.2, 1.0)  # reach the spot quickly, then a fixed motion there
        p = start + (goal - start) * reach + np.array([0, 0, 0.1]) * np.sin(np.pi * u)
        q = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
        demos.append(RawDemonstration(j, np.linspace(0, 3, n), {'red': p}, {'red': q}, 'red'))
    pool = build_pool(demos)
    result = select(pool, config=SelectionConfig(min_score=0.0, relative_threshold=0.0))
    assert result.selected[0] == 'A.1[red]'
    a3 = next(s for s in result.spaces if s.name == 'A.3[red]')
    assert not a3.selected and a3.reason.startswith('conflicts with A.1[red]')


def _pool_from(spaces, arrays) -> TaskSpacePool:
    demos = [PoolDemonstration(j, np.arange(len(v)) * 0.05, v, 'red')
             for j, v in enumerate(arrays)]
    return TaskSpacePool(spaces, demos, 0.05, ['blue', 'red'])


def test_units_rule_orientation_length() -> None:
    """The same spread, theta rad in A.2 and l * theta metres in A.1, gives the same
    dissimilarity (per dimension) and the same variance score."""
    rng = np.random.default_rng(0)
    spaces = [make_space('A.1', ('red',)), make_space('A.2', ('red',))]
    ell = 0.1
    u = np.linspace(0, 1, 40)
    arrays = []
    for _ in range(4):
        off = rng.normal(0.0, 0.05, size=2)  # radians
        ori = np.stack([u, 0 * u], axis=1) + off
        pos = np.column_stack([ell * ori, 0.0 * u])  # the same motion and spread, in metres
        arrays.append(np.hstack([pos, ori]))
    pool = _pool_from(spaces, arrays)
    for length, equal in ((ell, True), (1.0, False)):
        ctx = CriterionContext(variance=VarianceConfig(orientation_length_m=length))
        scores = VarianceCriterion().score(pool, ctx)
        d = ctx.dissimilarity
        # A.1 has a third, constant axis: per-dimension RMS scales by sqrt(2/3)
        same = np.isclose(d['A.1[red]'], d['A.2[red]'] * np.sqrt(2 / 3), rtol=1e-9)
        assert same == equal
        assert (scores['A.2[red]'] <= 1.0) and (scores['A.1[red]'] <= 1.0)


def test_eq7() -> None:
    sigma = np.array([0.0, 0.025, 0.05, 0.1])
    assert np.allclose(eq7(sigma, 1.0, 0.05), [1.0, 0.5, 0.0, 0.0])


class ConstantKinetic:
    """A criterion with a time-resolved fitness, as the kinetic criterion provides."""

    name = 'kinetic'

    def __init__(self, value: float, weight: float = 1.0) -> None:
        self.value = value
        self.weight = weight

    def score(self, pool, context) -> dict[str, float]:
        return {s.name: float('nan') for s in pool.task_spaces}

    def fitness(self, pool, context):
        T = len(context.times)
        f = np.full((T, len(pool.dimension_names)), self.value)
        f[: T // 2] = 0.0
        return f


def test_blending_eq7_and_eq8_with_a_plugged_criterion(leapfrog) -> None:
    pool = build_pool(leapfrog(seed=4))
    assert isinstance(ConstantKinetic(1.0), Criterion)
    r7 = select(pool, config=SelectionConfig(blending='eq7'))
    T = len(r7.times)
    assert r7.blending.shape == (T, 3) and r7.aligned.shape == (4, T, 3)
    assert np.all((r7.blending >= 0) & (r7.blending <= 1))
    sigma = np.std(r7.aligned, axis=0, ddof=1)
    assert np.allclose(r7.blending, eq7(sigma, 1.0, 0.05))
    crit = [VarianceCriterion(1.0), AttentionCriterion(0.5), ConstantKinetic(1.0)]
    r8 = select(pool, crit, SelectionConfig(blending='eq8'))
    assert r8.selected == r7.selected
    # eq. 8: weighted mean of eq. 7 (w 1), attention (w 0.5, score 1) and kinetic (w 1)
    expected = (r7.blending + 0.5 * 1.0 + np.where(np.arange(T)[:, None] < T // 2, 0.0, 1.0)) / 2.5
    assert np.allclose(r8.blending, expected)
    assert r8.active.shape == (T, len(pool.task_spaces))
    column = r8.active[:, r8.space_names.index('A.5[salient,other]')]
    assert column[T // 2:].all() and column.sum() > column[: T // 2].sum()


def test_attention_scores_fraction_of_salient_demonstrations(leapfrog) -> None:
    pool = build_pool(leapfrog(seed=1))
    scores = AttentionCriterion().score(pool, CriterionContext())
    assert scores['A.5[salient,other]'] == 1.0
    assert scores['A.1[red]'] == 0.5  # red is salient in demonstrations 0 and 2 of 4


def test_bad_inputs(leapfrog) -> None:
    pool = build_pool(leapfrog(seed=1)[:1])
    with pytest.raises(InputError, match='at least 2 demonstrations'):
        select(pool)
    pool = build_pool(leapfrog(seed=1))
    pool.demonstrations[1].values[3, 2] = np.nan
    with pytest.raises(InputError, match='demonstration 1 holds NaN'):
        select(pool)


def test_json_fields(leapfrog) -> None:
    pool = build_pool(leapfrog(seed=3))
    out = select(pool).to_json()
    assert out['selected'] == ['A.5[salient,other]']
    entry = out['task_spaces'][0]
    for key in ('name', 'kind', 'objects', 'scores', 'selected', 'conflict_group', 'rank'):
        assert key in entry
    assert entry['kind'] == 'A.5' and entry['objects'] == ['salient', 'other']


def test_leapfrog_among_static_distractors_uses_the_nearest_other(leapfrog) -> None:
    rng = np.random.default_rng(8)
    demos = leapfrog(seed=6)
    for d in demos:
        n = len(d.times)
        for name in ('blue', 'yellow'):
            p = np.array([rng.uniform(0.5, 0.8), rng.uniform(-0.4, 0.4), 0.75])
            d.positions[name] = p + rng.normal(0.0, 0.002, (n, 3))
            d.orientations[name] = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
    pool = build_pool(demos)
    assert [d.other for d in pool.demonstrations] == ['green', 'red', 'green', 'red']
    assert select(pool).selected == ['A.5[salient,other]']
