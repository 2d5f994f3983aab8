"""Soft segmentation edges (hue fall-off) and the nested-object occlusion rule of the accuracy
evaluation (no ROS)."""

from __future__ import annotations

import numpy as np
import pytest

from ts_tracker.errors import ConfigError
from ts_tracker.evaluation import _nested
from ts_tracker.geometry import axis_to_quaternion
from ts_tracker.segmentation import SegmentationConfig, soft_membership

RED = (((0, 120, 60), (8, 255, 255)), ((170, 120, 60), (179, 255, 255)))


def test_hue_ramp_gives_mixed_edge_pixels_a_partial_weight() -> None:
    # hues 175 (inside), 165 and 160 (outside the upper red range by 5 and 10), 130 (blue)
    hsv = np.array([[[175, 200, 200], [165, 200, 200], [160, 200, 200], [130, 200, 200]]],
                   np.uint8)
    binary_hue = soft_membership(hsv, RED, 15.0)
    np.testing.assert_allclose(binary_hue[0], [1.0, 0.0, 0.0, 0.0])
    soft_hue = soft_membership(hsv, RED, 15.0, hue_ramp=20.0)
    np.testing.assert_allclose(soft_hue[0], [1.0, 0.75, 0.5, 0.0])
    # circular hue: 12 is 4 above the lower red range 0..8
    wrap = soft_membership(np.array([[[12, 200, 200]]], np.uint8), RED, 15.0, hue_ramp=20.0)
    assert wrap[0, 0] == pytest.approx(0.8)
    with pytest.raises(ConfigError, match='hue_ramp'):
        SegmentationConfig(hue_ramp=-1.0)


def test_an_object_inside_a_container_counts_as_occluded() -> None:
    up = axis_to_quaternion(np.array([0.0, 0.0, 1.0]))
    tipped = axis_to_quaternion(np.array([0.0, 1.0, 0.05]))
    scales = {'red': np.array([0.05, 0.05, 0.05]), 'blue': np.array([0.16, 0.16, 0.09]),
              'green': np.array([0.065, 0.065, 0.2])}
    basket = (np.array([0.1, 0.0, 0.795]), up)
    inside = {'red': (np.array([0.12, 0.01, 0.80]), up), 'blue': basket}
    assert _nested(inside, scales) == {'red', 'blue'}
    above = {'red': (np.array([0.1, 0.0, 0.795 + 0.11]), up), 'blue': basket}
    assert _nested(above, scales) == set()
    beside = {'red': (np.array([0.1, 0.2, 0.775]), up), 'blue': basket}
    assert _nested(beside, scales) == set()
    tilted = {'green': (np.array([0.1, 0.0, 0.85]), tipped), 'blue': basket}
    assert _nested(tilted, scales) == set()  # only upright objects are tested
