"""Head state interpolation at the image stamp and the pairing of views in the pipeline."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ts_tracker.camera_model import StereoRig
from ts_tracker.errors import CameraInfoError, ConfigError, HeadStateError, ImageError
from ts_tracker.head_state import HeadStateBuffer
from ts_tracker.pipeline import PipelineConfig, TrackingPipeline
from ts_tracker.synthetic import Cylinder, render_pair


def test_head_state_is_interpolated_and_not_extrapolated_far() -> None:
    buffer = HeadStateBuffer(max_extrapolation_s=0.1)
    with pytest.raises(HeadStateError, match='no head joint state'):
        buffer.at(0.0)
    buffer.add(1.0, 0.0, 0.2)
    with pytest.raises(HeadStateError, match='one head joint state only'):
        buffer.at(0.98)  # whether the head moves is not known yet
    buffer.add(1.2, 0.2, 0.4)
    buffer.add(1.1, 0.1, 0.3)  # out of order is sorted in
    assert buffer.at(1.05) == pytest.approx((0.05, 0.25))
    with pytest.raises(HeadStateError, match=r'moves at 1\.00 rad/s'):
        buffer.at(1.25)  # the nearest state, but the head was turning there
    buffer.add(1.3, 0.2, 0.4)  # and stopped
    assert buffer.at(1.35) == pytest.approx((0.2, 0.4))  # nearest, within 0.1 s, head still
    with pytest.raises(HeadStateError, match=r'within 0\.1 s'):
        buffer.at(1.5)
    with pytest.raises(HeadStateError, match='not finite'):
        buffer.add(1.3, math.nan, 0.0)


def test_a_gap_of_lost_head_states_across_a_stop_gives_no_pose() -> None:
    """The start of bags/leapfrog (the head turns at 2 rad/s and stops at 0.067 s) with the
    states at 0.033 and 0.067 s lost: interpolating between 0 and 0.1 s would put the head
    0.04 rad (4 cm at 1 m) off at 0.067 s; with every state, or with the head still, the
    interpolation stands."""
    full = [(0.0, 0.0), (1 / 30, -0.0667), (2 / 30, -0.1333), (0.1, -0.1389),
            (4 / 30, -0.1389), (5 / 30, -0.1389)]
    buffer = HeadStateBuffer()
    for t, pan in (full[0], *full[3:]):
        buffer.add(t, pan, 0.42)
    with pytest.raises(HeadStateError, match='head states lost'):
        buffer.at(2 / 30)
    assert buffer.at(0.15) == pytest.approx((-0.1389, 0.42))
    every = HeadStateBuffer()
    for t, pan in full:
        every.add(t, pan, 0.42)
    assert every.at(2 / 30)[0] == pytest.approx(-0.1333)
    assert every.at(0.5 / 30)[0] == pytest.approx(-0.0333, abs=1e-4)  # steady turn
    # a steady turn across a lost state is still a line
    steady = HeadStateBuffer()
    for k in (0, 1, 3, 4):
        steady.add(k / 30, 0.1 * k, 0.42)
    assert steady.at(2 / 30)[0] == pytest.approx(0.2)


def test_an_interval_the_head_moved_over_is_settled_by_the_next_state() -> None:
    buffer = HeadStateBuffer()
    buffer.add(0.0, 0.0, 0.42)
    assert not buffer.settled(0.05)  # no state after it yet
    buffer.add(0.1, -0.1389, 0.42)
    assert buffer.settled(0.1) and not buffer.settled(0.05)  # moved: wait for the next
    buffer.add(0.2, -0.1389, 0.42)
    assert buffer.settled(0.05) and buffer.settled(0.15)  # 0.1..0.2: the head stood still
    with pytest.raises(HeadStateError, match='head states lost'):
        buffer.at(0.05)  # a stop inside 0.0..0.1 (the next interval's speed is 0)


def test_pair_waits_for_the_head_state_after_its_stamp() -> None:
    rig = StereoRig.default()
    left, right = render_pair([Cylinder('red', (0.0, 0.0, 0.8))], pan=0.1, tilt=0.3, rig=rig)
    pipeline = TrackingPipeline()
    with pytest.raises(CameraInfoError, match='no camera info for the left camera'):
        pipeline.add_image('left', 0, left)
    pipeline.set_camera('left', rig.left)
    pipeline.set_camera('right', rig.right)
    with pytest.raises(ImageError, match='camera info says 640x480'):
        pipeline.add_image('left', 0, left[:10, :10])
    with pytest.raises(ImageError, match='left image has no stamp'):
        pipeline.add_image('left', 0, left)
    with pytest.raises(HeadStateError, match='head joint state has no stamp'):
        pipeline.add_head_state(0.0, 0.0, 0.3)
    pipeline.add_head_state(0.9, 0.0, 0.3)
    assert pipeline.add_image('left', 1_000_000_000, left) == []
    assert pipeline.add_image('right', 1_000_000_000, right) == []  # head known only to 0.9 s
    # the head turned between 0.9 and 1.1 s: the state after 1.1 s tells whether at a steady
    # speed
    assert pipeline.add_head_state(1.1, 0.2, 0.3) == []
    (out,) = pipeline.add_head_state(1.2, 0.3, 0.3)  # pan 0.1 at t = 1.0 by interpolation
    assert out.pan == pytest.approx(0.1)
    assert np.linalg.norm(out.frame.objects['red'].position - [0.0, 0.0, 0.8]) < 0.005
    assert pipeline.take_errors() == []


def test_a_state_again_at_a_stamp_already_held_replaces_it() -> None:
    buffer = HeadStateBuffer()
    for t, pan in ((1.0, 0.0), (1.1, 0.1), (1.2, 0.2), (1.3, 0.3)):
        buffer.add(t, pan, 0.4)
    buffer.add(1.1, 0.1, 0.4)  # the same state once more, out of order
    assert len(buffer) == 4
    assert buffer.at(1.15) == pytest.approx((0.15, 0.4))


def test_stamps_jumping_back_start_the_pipeline_over() -> None:
    """A bag restarted (bag_play --loop): without starting over, the head states of the pass
    before would crowd the new ones out of the buffer and the new pass's pairs be dropped."""
    rig = StereoRig.default()
    left, right = render_pair([Cylinder('red', (0.0, 0.0, 0.8))], pan=0.1, tilt=0.3, rig=rig)
    pipeline = TrackingPipeline()
    pipeline.set_camera('left', rig.left)
    pipeline.set_camera('right', rig.right)

    def one_pass() -> int:
        tracked = 0
        for k in range(60):  # 4 s at 15 Hz, longer than the head states' 3 s horizon
            stamp_ns = 1_000_000_000 + k * 66_666_667
            pipeline.add_head_state(stamp_ns * 1e-9, 0.1, 0.3)
            tracked += len(pipeline.add_image('left', stamp_ns, left))
            tracked += len(pipeline.add_image('right', stamp_ns, right))
        return tracked

    assert one_pass() == 60 and pipeline.restarts == 0
    assert one_pass() == 60 and pipeline.restarts == 1
    assert pipeline.take_errors() == []
    assert pipeline.saliency.salient is None


def _pipeline(**config) -> tuple[TrackingPipeline, np.ndarray, np.ndarray]:
    rig = StereoRig.default()
    left, right = render_pair([Cylinder('red', (0.0, 0.0, 0.8))], pan=0.1, tilt=0.3, rig=rig)
    pipeline = TrackingPipeline(PipelineConfig(**config))
    pipeline.set_camera('left', rig.left)
    pipeline.set_camera('right', rig.right)
    for k in range(19):  # 1.0-1.9 s
        pipeline.add_head_state(1.0 + 0.05 * k, 0.1, 0.3)
    return pipeline, left, right


def test_views_of_cameras_not_triggered_together_pair_only_within_the_skew() -> None:
    # the right camera 3 ms after the left: by default (equal stamps only) never a pair, and
    # the dropped views say how near the other camera came
    pipeline, left, right = _pipeline()
    tracked = []
    for k in range(20):  # 15 Hz for 1.3 s
        t = 1_000_000_000 + k * 66_666_667
        tracked += pipeline.add_image('left', t, left)
        tracked += pipeline.add_image('right', t + 3_000_000, right)
    assert tracked == []
    errors = [str(e) for e in pipeline.take_errors()]
    assert errors and all(isinstance(e, str) for e in errors)
    assert 'dropped: no right image at its stamp' in errors[0], errors[0]
    assert 'the nearest right view is 3.0 ms away; pipeline.max_pair_skew_s' in errors[0]
    # with a skew of 5 ms they pair, at the left stamp; the nearest waiting view is taken
    pipeline, left, right = _pipeline(max_pair_skew_s=0.005)
    assert pipeline.add_image('right', 1_097_000_000, right) == []
    assert pipeline.add_image('right', 1_102_000_000, right) == []
    (out,) = pipeline.add_image('left', 1_100_000_000, left)
    assert out.frame.stamp == pytest.approx(1.1)
    assert np.linalg.norm(out.frame.objects['red'].position - [0.0, 0.0, 0.8]) < 0.005
    assert pipeline.add_image('left', 1_300_000_000, left) == []  # 198 ms from the other
    with pytest.raises(ConfigError, match='max_pair_skew_s'):
        PipelineConfig(max_pair_skew_s=-0.1)


def test_a_reconfigured_pipeline_tracks_with_the_new_settings_and_keeps_its_inputs() -> None:
    from ts_tracker.config import default_parameters, pipeline_config_from_parameters

    pipeline, left, right = _pipeline()
    (out,) = pipeline.add_image('left', 1_000_000_000, left) or pipeline.add_image(
        'right', 1_000_000_000, right)
    assert 'red' in out.frame.objects
    flat = default_parameters()
    pipeline.reconfigure(pipeline_config_from_parameters(
        {**flat, 'red.hsv_ranges': [90, 120, 60, 100, 255, 255], 'saliency.window_s': 0.8}))
    assert pipeline.saliency.config.window_s == 0.8
    # the head states and cameras stay: the next pair is tracked, without red (no colour match)
    pipeline.add_image('left', 1_100_000_000, left)
    (out,) = pipeline.add_image('right', 1_100_000_000, right)
    assert 'red' not in out.frame.objects and 'red' in out.frame.missing
