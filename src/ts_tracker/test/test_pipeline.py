"""Head state interpolation at the image stamp and the pairing of views in the pipeline."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ts_tracker.camera_model import StereoRig
from ts_tracker.errors import CameraInfoError, HeadStateError, ImageError
from ts_tracker.head_state import HeadStateBuffer
from ts_tracker.pipeline import TrackingPipeline
from ts_tracker.synthetic import Cylinder, render_pair


def test_head_state_is_interpolated_and_not_extrapolated_far() -> None:
    buffer = HeadStateBuffer(max_extrapolation_s=0.1)
    with pytest.raises(HeadStateError, match='no head joint state'):
        buffer.at(0.0)
    buffer.add(1.0, 0.0, 0.2)
    buffer.add(1.2, 0.2, 0.4)
    buffer.add(1.1, 0.1, 0.3)  # out of order is sorted in
    assert buffer.at(1.05) == pytest.approx((0.05, 0.25))
    assert buffer.at(1.25) == pytest.approx((0.2, 0.4))  # nearest, within 0.1 s
    with pytest.raises(HeadStateError, match=r'within 0\.1 s'):
        buffer.at(1.5)
    with pytest.raises(HeadStateError, match='not finite'):
        buffer.add(1.3, math.nan, 0.0)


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
    pipeline.add_head_state(0.9, 0.0, 0.3)
    assert pipeline.add_image('left', 1_000_000_000, left) == []
    assert pipeline.add_image('right', 1_000_000_000, right) == []  # head known only to 0.9 s
    (out,) = pipeline.add_head_state(1.1, 0.2, 0.3)  # pan 0.1 at t = 1.0 by interpolation
    assert out.pan == pytest.approx(0.1)
    assert np.linalg.norm(out.frame.objects['red'].position - [0.0, 0.0, 0.8]) < 0.005
    assert pipeline.take_errors() == []
