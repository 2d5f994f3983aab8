import numpy as np
import pinocchio as pin
import pytest

from ts_human_model.markers import strip_prefix
from ts_human_model.model import HumanModel
from ts_human_model.pipeline import HumanModelPipeline, collect
from ts_sim.mocap_teacher import (
    LEFT_ARM_POSTURES,
    Figure8Config,
    figure8_demonstration,
    held_arm_demonstrations,
)


@pytest.fixture(scope='module')
def model():
    return HumanModel()


@pytest.fixture(scope='module')
def demo(model):
    return figure8_demonstration(Figure8Config(phase_s=2.0, transition_s=0.5), model=model)


def test_deterministic_and_labelled(model, demo):
    again = figure8_demonstration(Figure8Config(phase_s=2.0, transition_s=0.5), model=model)
    assert np.array_equal(demo.positions, again.positions)
    assert all(label.startswith('Teacher:') for label in demo.labels)
    assert 'LSHO' in {strip_prefix(label) for label in demo.labels}
    assert demo.positions.shape == (len(demo.times), len(demo.labels), 3)
    assert np.allclose(np.diff(demo.times), 0.01)


def test_left_arm_follows_the_postures(model, demo):
    phase = np.array(demo.phase)
    for name in ('I', 'II', 'III', 'IV'):
        rows = demo.q[phase == name]
        assert len(rows) > 100
        for joint, deg in LEFT_ARM_POSTURES[name].items():
            assert np.allclose(rows[:, model.v_index[joint] + 1], np.radians(deg))
        left = [model.v_index[n] + 1 for n in model.arm_joint_names['left']]
        assert np.ptp(rows[:, left], axis=0).max() == 0.0  # held still
    assert '' in phase  # transitions between postures


def test_right_hand_draws_an_eight(model, demo):
    data = model.model.createData()
    hand = []
    for q in demo.q:
        pin.forwardKinematics(model.model, data, q)
        hand.append(data.oMi[model.segment_joint['r_hand']].translation.copy())
    hand = np.array(hand)
    # the teacher faces -x: lateral is world y, vertical world z
    assert 0.12 < np.ptp(hand[:, 1]) < 0.35
    assert 0.2 < np.ptp(hand[:, 2]) < 0.4
    # an "8": the lateral motion runs at twice the frequency of the vertical one
    y = hand[:, 1] - hand[:, 1].mean()
    z = hand[:, 2] - hand[:, 2].mean()
    spectrum_y, spectrum_z = np.abs(np.fft.rfft(y)), np.abs(np.fft.rfft(z))
    assert np.argmax(spectrum_y) == pytest.approx(2 * np.argmax(spectrum_z), abs=1)


def test_markers_are_the_model_body_points(model, demo):
    """The human model's own IK recovers the generating posture from the markers."""
    pipeline = HumanModelPipeline(model)
    seq = collect([pipeline.process(t, demo.labels, demo.positions[k])
                   for k, t in enumerate(demo.times[:300])])
    assert np.median(seq.residual_rms) < 2e-3


def test_noise_and_held_arm_variants(model):
    demos = held_arm_demonstrations('II', 2, np.random.default_rng(1), noise_m=0.002, model=model)
    assert [d.index for d in demos] == [0, 1]
    assert not np.array_equal(demos[0].times, demos[1].times)
    clean = figure8_demonstration(Figure8Config(phases=('I',), phase_s=1.0), model=model)
    noisy = figure8_demonstration(Figure8Config(phases=('I',), phase_s=1.0, noise_m=0.002),
                                  model=model)
    assert 0.001 < np.std(noisy.positions - clean.positions) < 0.003
