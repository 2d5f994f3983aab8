"""Unit tests of the pinhole camera and the rectified stereo rig (no ROS)."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from ts_tracker.camera_model import (
    PinholeCamera,
    StereoRig,
    distort_normalized,
    invert_transform,
    transform_points,
    undistort_normalized,
)
from ts_tracker.errors import CameraInfoError
from ts_tracker.head_kinematics import camera_poses


def test_default_rig_is_a_rectified_pair_with_10cm_baseline() -> None:
    rig = StereoRig.default()
    assert rig.left.width == 640 and rig.left.height == 480
    assert rig.baseline == pytest.approx(0.1)
    assert rig.right.Tx == pytest.approx(-rig.right.fx * 0.1)
    np.testing.assert_allclose(rig.left.P[:, :3], rig.right.P[:, :3])
    assert np.abs(rig.left.D).max() < 0.05


def test_distortion_round_trip() -> None:
    rng = np.random.default_rng(0)
    xy = rng.uniform(-0.6, 0.6, size=(500, 2))
    D = np.array([-0.02, 0.006, 0.0004, -0.0003, 0.0])
    xy_d = distort_normalized(xy, D)
    assert np.abs(xy_d - xy).max() > 1e-3  # distortion does something
    np.testing.assert_allclose(undistort_normalized(xy_d, D), xy, atol=1e-10)



def test_rational_polynomial_distortion_is_opencvs_and_inverts() -> None:
    # a wide-angle lens as depth cameras publish it (8 coefficients, rational_polynomial):
    # the same pixels as cv2.projectPoints with those coefficients, and back to the rays
    D = np.array([2.1, 0.9, 0.0004, -0.0003, 0.03, 2.4, 1.5, 0.15])
    K = np.array([[390.0, 0.0, 321.0], [0.0, 390.0, 238.0], [0.0, 0.0, 1.0]])
    camera = PinholeCamera(640, 480, K, D, distortion_model='rational_polynomial')
    rng = np.random.default_rng(3)
    points = np.column_stack([rng.uniform(-0.5, 0.5, (300, 2)), np.ones(300)])
    reference, _ = cv2.projectPoints(points, np.zeros(3), np.zeros(3), K, D)
    np.testing.assert_allclose(camera.project_raw(points), reference.reshape(-1, 2), atol=1e-9)
    plumb = distort_normalized(points[:, :2], D[:5])
    assert np.abs(distort_normalized(points[:, :2], D) - plumb).max() > 1e-2  # k4-k6 count
    rays = camera.ray_camera(camera.project_raw(points))
    np.testing.assert_allclose(rays, points / np.linalg.norm(points, axis=1, keepdims=True),
                               atol=1e-9)
    with pytest.raises(ValueError, match='unsupported distortion model'):
        PinholeCamera(640, 480, K, D, distortion_model='equidistant')
    with pytest.raises(ValueError, match='plumb_bob takes 5 coefficients'):
        PinholeCamera(640, 480, K, D)

def test_project_then_ray_round_trip() -> None:
    cam = StereoRig.default().left
    rng = np.random.default_rng(1)
    pts = np.column_stack([rng.uniform(-0.4, 0.4, 200), rng.uniform(-0.3, 0.3, 200),
                           rng.uniform(0.8, 1.5, 200)])
    uv = cam.project_raw(pts)
    assert cam.in_image(uv).all()
    rays = cam.ray_camera(uv)
    expected = pts / np.linalg.norm(pts, axis=1, keepdims=True)
    np.testing.assert_allclose(rays, expected, atol=1e-9)


def test_known_projection_of_the_optical_axis_and_behind_camera() -> None:
    cam = PinholeCamera(640, 480, np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]]))
    uv = cam.project_raw([[0.0, 0.0, 2.0], [0.1, -0.2, 1.0], [0.0, 0.0, -1.0]])
    np.testing.assert_allclose(uv[0], [320.0, 240.0])
    np.testing.assert_allclose(uv[1], [370.0, 140.0])
    assert np.isnan(uv[2]).all()


def test_rectify_unrectify_round_trip() -> None:
    rig = StereoRig.default()
    rng = np.random.default_rng(2)
    uv = rng.uniform([20, 20], [620, 460], size=(300, 2))
    for cam in (rig.left, rig.right):
        rect = cam.rectify_point(uv)
        np.testing.assert_allclose(cam.unrectify_point(rect), uv, atol=1e-8)


def test_stereo_triangulation_of_projected_world_points() -> None:
    rig = StereoRig.default()
    poses = camera_poses(0.3, 0.4)
    rng = np.random.default_rng(3)
    # Points 0.8-1.5 m in front of the left camera, expressed in world.
    local = np.column_stack([rng.uniform(-0.2, 0.2, 100), rng.uniform(-0.15, 0.15, 100),
                             rng.uniform(0.8, 1.5, 100)])
    world = transform_points(poses['camera_left'], local)
    uv_l, uv_r, z_l, _ = rig.project_world(world, poses['camera_left'], poses['camera_right'])
    np.testing.assert_allclose(z_l, local[:, 2], atol=1e-12)
    rect_l = rig.left.rectify_point(uv_l)
    rect_r = rig.right.rectify_point(uv_r)
    np.testing.assert_allclose(rect_l[:, 1], rect_r[:, 1], atol=1e-6)  # epipolar rows equal
    assert (rect_l[:, 0] > rect_r[:, 0]).all()
    points = rig.points_from_rectified(rect_l, rect_r)
    np.testing.assert_allclose(points, local, atol=1e-7)
    back = transform_points(poses['camera_left'], points)
    np.testing.assert_allclose(back, world, atol=1e-7)
    # project_rectified (P) agrees with rectify_point for both views.
    np.testing.assert_allclose(rig.right.project_rectified(local), rect_r, atol=1e-6)


def test_camera_info_round_trip_and_bad_fields() -> None:
    rig = StereoRig.default()
    left, right = rig.to_camera_info_arrays()
    assert len(left['k']) == 9 and len(left['p']) == 12 and left['distortion_model'] == 'plumb_bob'
    again = StereoRig.from_camera_info_arrays(left, right)
    np.testing.assert_allclose(again.right.P, rig.right.P)
    np.testing.assert_allclose(again.left.D, rig.left.D)
    bad = dict(left, k=[0.0] * 9)
    with pytest.raises(CameraInfoError, match='focal'):
        PinholeCamera.from_camera_info_arrays(**bad)
    with pytest.raises(CameraInfoError, match='field p'):
        PinholeCamera.from_camera_info_arrays(**dict(left, p=[1.0] * 3))
    with pytest.raises(CameraInfoError, match='rectified stereo pair'):
        StereoRig.from_camera_info_arrays(left, left)


def test_invert_transform() -> None:
    poses = camera_poses(-0.2, 0.1)
    T = poses['camera_right']
    np.testing.assert_allclose(invert_transform(T) @ T, np.eye(4), atol=1e-12)
