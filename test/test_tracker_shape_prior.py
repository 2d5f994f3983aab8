"""Shape prior on images rendered by ts_sim (shading, room clutter, noise, JPEG): boxes and the
open container are tracked nearer their centre with their shape parameters than without."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ts_sim.render import (
    COLOURS_BGR,
    Renderer,
    SceneObject,
    default_room,
    object_faces,
    render_stereo_pair,
)
from ts_tracker.camera_model import StereoRig, invert_transform, transform_points
from ts_tracker.config import pipeline_config_from_parameters
from ts_tracker.head_kinematics import DEFAULT_GEOMETRY, camera_poses, look_at
from ts_tracker.tracker import StereoTracker


def _errors(shape: str, size: tuple[float, float, float], poses: int, seed: int
            ) -> tuple[list[float], list[float]]:
    rig = StereoRig.default()
    rng = np.random.default_rng(seed)
    room = default_room(rng, 0.75)
    renderers = (Renderer(rig.left, room, seed=seed + 1), Renderer(rig.right, room, seed=seed + 2))
    plain = StereoTracker(rig, pipeline_config_from_parameters({}).tracker)
    model = 'box' if shape == 'basket' else shape
    prior = StereoTracker(rig, pipeline_config_from_parameters(
        {'red.shape': model, 'red.size_m': list(size)}).tracker)
    out: tuple[list[float], list[float]] = ([], [])
    for _ in range(poses):
        yaw = rng.uniform(-0.8, 0.8)
        position = np.array([rng.uniform(-0.15, 0.3), rng.uniform(-0.3, 0.3),
                             0.75 + 0.5 * size[2]])
        rotation = np.array([[math.cos(yaw), -math.sin(yaw), 0.0],
                             [math.sin(yaw), math.cos(yaw), 0.0], [0.0, 0.0, 1.0]])
        scene = [SceneObject('red', tuple(object_faces(shape, size)), COLOURS_BGR['red'],
                             rotation, position)]
        pan, tilt = look_at(position + rng.normal(0.0, 0.05, 3), DEFAULT_GEOMETRY)
        cams = camera_poses(pan, tilt, DEFAULT_GEOMETRY)
        images = render_stereo_pair(renderers, scene, cams, rng, jpeg_quality=80)
        depth = transform_points(invert_transform(cams['camera_left']), position[None])[0, 2]
        assert 0.8 <= depth <= 1.5
        for tracker, errors in zip((plain, prior), out, strict=True):
            tracker.reset()  # independent poses
            pose = tracker.process(0.0, images[0], images[1], pan, tilt).objects['red']
            errors.append(float(np.linalg.norm(pose.position - position)))
    return out


@pytest.mark.parametrize(('shape', 'size', 'max_rmse_mm'), [
    ('box', (0.06, 0.06, 0.07), 5.0),
    ('basket', (0.16, 0.16, 0.09), 6.0),
])
def test_shape_prior_brings_the_centre_closer(
    shape: str, size: tuple[float, float, float], max_rmse_mm: float,
) -> None:
    plain, prior = _errors(shape, size, poses=16, seed=5)
    plain_rmse = 1e3 * math.sqrt(np.mean(np.square(plain)))
    prior_rmse = 1e3 * math.sqrt(np.mean(np.square(prior)))
    print(f'{shape}: centroid RMSE {plain_rmse:.2f} mm, with the shape prior {prior_rmse:.2f} mm')
    assert prior_rmse < max_rmse_mm
    assert prior_rmse < 0.8 * plain_rmse
