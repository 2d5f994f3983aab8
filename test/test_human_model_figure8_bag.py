"""The bundled bags/figure8 bag (make_mocap_bag) through the offline human model: Fig. 5."""

from pathlib import Path

import numpy as np
import pytest

from ts_human_model.errors import HumanModelError
from ts_human_model.offline import process_frames, read_mocap_bag
from ts_human_model.pipeline import HumanModelPipeline

BAG = Path(__file__).resolve().parents[1] / 'bags' / 'figure8'


@pytest.fixture(scope='module')
def demos():
    return read_mocap_bag(BAG)


def test_two_demonstrations_of_27_markers(demos):
    assert [d.index for d in demos] == [0, 1]
    assert all(len(lb) == 27 for lb in demos[0].labels)
    assert np.allclose(np.diff(demos[0].times), 0.01, atol=1e-6)
    assert 18.5 < demos[0].times[-1] - demos[0].times[0] < 19.5


def test_left_arm_phase_one_separates_from_two_to_four(demos):
    pipeline = HumanModelPipeline()
    seq = process_frames(demos[0], pipeline)
    t = seq.times - seq.times[0]
    threshold = pipeline.costs.settings.important_threshold
    assert np.median(seq.residual_rms) < 0.005
    still = seq.static['left']
    phases = {'I': (0.5, 4.0), 'II': (5.5, 9.0), 'III': (10.5, 14.0), 'IV': (15.5, 19.0)}
    for name, (a, b) in phases.items():
        m = (t >= a) & (t <= b) & still
        assert m.sum() > 200, name
        c = seq.combined['left'][m]
        if name == 'I':
            assert c.max() < threshold and not seq.important['left'][m].any()
        else:
            assert c.min() > threshold and seq.important['left'][m].all()
    assert not seq.static['right'][t > 0.5].any()  # drawing the 8 the whole time


def test_bag_without_markers_is_a_clear_error(tmp_path):
    from std_msgs.msg import Int32

    from ts_rosbag import BagWriter

    path = tmp_path / 'nomarkers'
    with BagWriter(path) as w:
        w.add_topic('/demonstration/index', 'std_msgs/msg/Int32', 'latched')
        w.write('/demonstration/index', 1, Int32(data=0))
    with pytest.raises(HumanModelError, match='no /mocap/markers topic'):
        read_mocap_bag(path)


def test_kinetic_inputs_from_a_mocap_bag(tmp_path):
    from ts_human_model.c3d_to_bag import write_recording_bag
    from ts_human_model.kinetic_criterion import KineticCriterion
    from ts_human_model.mocap_io import MocapRecording
    from ts_human_model.offline import kinetic_inputs_from_bag
    from ts_sim.mocap_teacher import Figure8Config, figure8_demonstration

    demo = figure8_demonstration(Figure8Config(phases=('III',), phase_s=1.5))
    n = len(demo.times)
    positions = np.concatenate([demo.positions, demo.positions])
    rec = MocapRecording(demo.labels, 100.0, positions, 'm', 'test')
    bag = tmp_path / 'two'
    write_recording_bag(rec, str(bag), demonstration_spans=[(4, 0, n), (7, n, 2 * n)])
    inputs = kinetic_inputs_from_bag(bag)
    assert sorted(inputs.traces) == [4, 7]
    assert set(inputs.positions[4]) == {'left_hand', 'right_hand'}
    assert inputs.orientations[7]['left_hand'].shape == (n, 4)
    kinetic = KineticCriterion(inputs.traces)
    assert kinetic.arm_score('left') > 0.9  # arm straight forward, held still
    assert np.isnan(kinetic.arm_score('right'))  # drawing: no opinion
