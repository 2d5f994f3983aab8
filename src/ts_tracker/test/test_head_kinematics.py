"""Unit tests of the pan/tilt head chain (no ROS)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ts_tracker.head_kinematics import (
    DEFAULT_GEOMETRY,
    HeadGeometry,
    HeadLimits,
    camera_poses,
    frame_transforms,
    gaze_error,
    look_at,
)


def test_zero_pose_cameras_look_along_world_x() -> None:
    g = DEFAULT_GEOMETRY
    poses = camera_poses(0.0, 0.0)
    left, right = poses['camera_left'], poses['camera_right']
    # Optical z = world +x, optical x = world -y (right), optical y = world -z (down).
    np.testing.assert_allclose(left[:3, 2], [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(left[:3, 0], [0, -1, 0], atol=1e-12)
    np.testing.assert_allclose(left[:3, 1], [0, 0, -1], atol=1e-12)
    base = np.array(g.base_position)
    offset = np.array([g.camera_forward, g.baseline / 2, g.neck_height + g.camera_up])
    np.testing.assert_allclose(
        left[:3, 3], base + offset
    )
    # The right camera sits baseline along the left camera's optical +x.
    d = right[:3, 3] - left[:3, 3]
    np.testing.assert_allclose(left[:3, :3].T @ d, [g.baseline, 0, 0], atol=1e-12)


def test_pan_turns_left_and_tilt_looks_down() -> None:
    panned = camera_poses(math.pi / 2, 0.0)['camera_left']
    np.testing.assert_allclose(panned[:3, 2], [0, 1, 0], atol=1e-12)
    tilted = camera_poses(0.0, 0.5)['camera_left']
    np.testing.assert_allclose(tilted[:3, 2], [math.cos(0.5), 0, -math.sin(0.5)], atol=1e-12)


def test_chain_edges_compose_to_camera_poses() -> None:
    edges = frame_transforms(0.3, -0.1)
    T = edges[('world', 'head_base')] @ edges[('head_base', 'head')]
    T = T @ edges[('head', 'camera_left')]
    np.testing.assert_allclose(T, camera_poses(0.3, -0.1)['camera_left'], atol=1e-12)
    for T in edges.values():
        np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-12)
        assert np.linalg.det(T[:3, :3]) == pytest.approx(1.0)


@pytest.mark.parametrize('point', [(0.0, 0.0, 0.8), (0.4, 0.3, 0.85), (-0.2, -0.35, 0.75)])
def test_look_at_centres_table_points(point: tuple[float, float, float]) -> None:
    pan, tilt = look_at(point)
    assert gaze_error(point, pan, tilt) < 1e-9
    assert tilt > 0.0  # the table is below the head
    distance = np.linalg.norm(np.array(point) - np.array(DEFAULT_GEOMETRY.base_position))
    assert 0.8 <= distance <= 1.5


def test_look_at_clamps_into_limits() -> None:
    limits = HeadLimits()
    pan, tilt = look_at((-1.0, 5.0, 1.2))  # far to the left
    assert pan == limits.pan_max
    raw_pan, _ = look_at((-1.0, 5.0, 1.2), clamp=False)
    assert raw_pan > limits.pan_max
    assert limits.within(pan, tilt)
    assert not limits.within(raw_pan, tilt)


def test_base_yaw_rotates_the_whole_head() -> None:
    g = HeadGeometry(base_yaw=0.5)
    pan, tilt = look_at((0.0, 0.0, 0.8), geometry=g, clamp=False)
    pan0, tilt0 = look_at((0.0, 0.0, 0.8), clamp=False)
    assert pan == pytest.approx(pan0 - 0.5)
    assert tilt == pytest.approx(tilt0)
