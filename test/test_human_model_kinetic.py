"""Kinetic criterion (ts_human_model) inside the selector (ts_selector) on a ts_pool pool.

The simulated VICON teacher (ts_sim.mocap_teacher) draws an "8" with the right hand while the
left arm is held still: in an effortful posture (straight out sideways, II) its hand task space
is kept, resting comfortably at the side (I) it is not.
"""

import numpy as np
import pytest

from ts_human_model.kinetic_criterion import KineticCriterion, trace_from_sequence
from ts_human_model.model import HumanModel
from ts_human_model.pipeline import HumanModelPipeline, collect, hand_observations
from ts_pool.demonstration import RawDemonstration
from ts_pool.pool import PoolConfig, build_pool
from ts_selector.criteria import Criterion, VarianceCriterion
from ts_selector.selection import SelectionConfig, select
from ts_sim.mocap_teacher import held_arm_demonstrations


@pytest.fixture(scope='module')
def model():
    return HumanModel()


def _observe(model, posture):
    demos = held_arm_demonstrations(posture, 3, np.random.default_rng(2), model=model)
    pipeline = HumanModelPipeline(model)
    raws, traces = [], {}
    for d in demos:
        pipeline.reset()
        seq = collect([pipeline.process(t, d.labels, d.positions[k])
                       for k, t in enumerate(d.times)])
        positions, orientations = hand_observations(model, seq)
        raws.append(RawDemonstration(d.index, seq.times, positions, orientations, None))
        traces[d.index] = trace_from_sequence(seq)
    return raws, traces


@pytest.fixture(scope='module')
def effortful(model):
    return _observe(model, 'II')


@pytest.fixture(scope='module')
def resting(model):
    return _observe(model, 'I')


def test_implements_the_selector_protocol(effortful):
    assert isinstance(KineticCriterion(effortful[1]), Criterion)


@pytest.mark.parametrize('case,kept', [('effortful', True), ('resting', False)])
def test_still_left_hand_is_kept_only_when_effortful(request, case, kept):
    raws, traces = request.getfixturevalue(case)
    kinetic = KineticCriterion(traces)
    config = SelectionConfig()
    # the left hand alone: nothing but the kinetic criterion can have an opinion on it
    left = build_pool(raws, PoolConfig(kinds=('A.1', 'A.3'), objects=('left_hand',)))
    result = select(left, [VarianceCriterion(), kinetic], config)
    scores = {s.name: s for s in result.spaces}
    assert np.isnan(scores['A.1[left_hand]'].scores['variance'])  # held still: no variance
    assert ('A.1[left_hand]' in result.selected) is kept
    # both hands: the moving right hand gets no kinetic opinion, the still left hand does
    both = build_pool(raws, PoolConfig(kinds=('A.1', 'A.3')))
    k = kinetic.score(both, None)
    assert np.isnan(k['A.1[right_hand]']) and np.isnan(k['A.3[right_hand]'])
    if kept:
        assert k['A.1[left_hand]'] > config.min_score
    else:
        assert k['A.1[left_hand]'] < 0.1


def test_fitness_is_time_resolved(effortful):
    raws, traces = effortful
    pool = build_pool(raws, PoolConfig(kinds=('A.1',)))
    result = select(pool, [VarianceCriterion(), KineticCriterion(traces)])
    left = result.space_names.index('A.1[left_hand]')
    assert np.nanmean(result.fitness[:, left]) > 0.6
