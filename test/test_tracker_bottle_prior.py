"""Bottle prior on images rendered by ts_sim (shading, room clutter, noise, JPEG): a bottle in
upright, tilted and tipped poses is tracked nearer its reference point with its profile than
from the plain centroid triangulation, and the prior finds which end is the neck."""

from __future__ import annotations

import math
from collections.abc import Iterator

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
from ts_sim.shapes import BOTTLE_PROFILE
from ts_tracker.camera_model import StereoRig
from ts_tracker.config import pipeline_config_from_parameters
from ts_tracker.head_kinematics import DEFAULT_GEOMETRY, camera_poses, look_at
from ts_tracker.stereo import StereoMatcher, rectify_blobs
from ts_tracker.tracker import StereoTracker

SIZE = (0.065, 0.065, 0.2)
SOFT = {'segmentation.edge_ramp': 15.0, 'segmentation.hue_ramp': 20.0}
PRIOR = {**SOFT, 'green.shape': 'bottle', 'green.size_m': list(SIZE),
         'green.profile': [v for ring in BOTTLE_PROFILE for v in ring]}


def _tilt(angle: float, yaw: float = 0.0) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    cy, sy = math.cos(yaw), math.sin(yaw)
    about_x = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    return np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]]) @ about_x


def _scenes(poses: int, seed: int, tilts_deg: tuple[float, float],
            yaw: float = 0.5) -> Iterator[tuple]:
    rig = StereoRig.default()
    rng = np.random.default_rng(seed)
    room = default_room(rng, 0.75)
    renderers = (Renderer(rig.left, room, seed=seed + 1), Renderer(rig.right, room, seed=seed + 2))
    faces = tuple(object_faces('bottle', SIZE))
    for _ in range(poses):
        rotation = _tilt(math.radians(rng.uniform(*tilts_deg)) * rng.choice([-1.0, 1.0]),
                         rng.uniform(-yaw, yaw))
        position = np.array([rng.uniform(-0.15, 0.25), rng.uniform(-0.3, 0.2),
                             0.75 + rng.uniform(0.12, 0.2)])
        scene = [SceneObject('green', faces, COLOURS_BGR['green'], rotation, position)]
        pan, tilt = look_at(position + rng.normal(0.0, 0.05, 3), DEFAULT_GEOMETRY)
        cams = camera_poses(pan, tilt, DEFAULT_GEOMETRY)
        images = render_stereo_pair(renderers, scene, cams, rng, jpeg_quality=80)
        yield rig, images, pan, tilt, position, rotation[:, 2]


@pytest.mark.parametrize(('tilts_deg', 'max_rmse_mm'), [((0.0, 45.0), 3.5), ((45.0, 88.0), 8.0)])
def test_bottle_prior_brings_the_reference_point_closer(
    tilts_deg: tuple[float, float], max_rmse_mm: float,
) -> None:
    plain = StereoTracker(StereoRig.default(), pipeline_config_from_parameters(SOFT).tracker)
    prior = StereoTracker(StereoRig.default(), pipeline_config_from_parameters(PRIOR).tracker)
    errors: tuple[list[float], list[float]] = ([], [])
    for _, images, pan, tilt, position, _ in _scenes(24, 11, tilts_deg):
        for tracker, out in zip((plain, prior), errors, strict=True):
            tracker.reset()
            pose = tracker.process(0.0, images[0], images[1], pan, tilt).objects['green']
            out.append(float(np.linalg.norm(pose.position - position)))
    plain_rmse, prior_rmse = (1e3 * math.sqrt(np.mean(np.square(e))) for e in errors)
    print(f'bottle tilted {tilts_deg} deg: centroid RMSE {plain_rmse:.2f} mm, with the bottle '
          f'prior {prior_rmse:.2f} mm')
    assert prior_rmse < max_rmse_mm
    assert prior_rmse < 0.8 * plain_rmse


def test_the_neck_end_is_found_whichever_way_up() -> None:
    config = pipeline_config_from_parameters(PRIOR).tracker
    green = next(o for o in config.objects if o.name == 'green')
    tracker = StereoTracker(StereoRig.default(), config)
    fraction = tracker._priors['green'].model.reference_fraction
    checked = 0
    for angles in ((0.0, 40.0), (100.0, 160.0), (200.0, 260.0)):
        for rig, images, pan, tilt, _, axis in _scenes(4, 3, angles):
            matcher = StereoMatcher(rig, config.stereo)
            seg = tracker._segmenter
            left = rectify_blobs(rig.left, seg.detect(images[0]).blobs['green'])
            right = rectify_blobs(rig.right, seg.detect(images[1]).blobs['green'])
            m = matcher.match(left, right, green.min_elongation)
            if m.axis is None:
                continue
            R_world_rect = camera_poses(pan, tilt, DEFAULT_GEOMETRY)['camera_left'][:3, :3]
            upwards = matcher._towards_top(left[0], right[0], m.axis, m.position, fraction)
            assert float((R_world_rect @ rig.left.R.T @ upwards) @ axis) > 0.9
            checked += 1
    assert checked >= 10


def test_the_cap_face_gives_the_tipped_bottle_its_elevation() -> None:
    """A bottle tipped 75-88 deg lies nearly along the baseline, where the two-cue axis has
    only the ends' disparity for its tilt towards the cameras; the bottom's cap face, dark
    where a view faces it (ts_sim's light), tells which views face it and how wide it is."""
    linear = {**PRIOR, 'segmentation.linear_edges': True, 'stereo.end_ellipse_max_deg': 30.0}
    trackers = {cap: StereoTracker(StereoRig.default(), pipeline_config_from_parameters(
        {**linear, 'stereo.end_cap_face': cap}).tracker) for cap in (True, False)}
    errors: dict[bool, list[float]] = {True: [], False: []}
    # turned by at most 6 deg about z: within a few degrees of the line of sight's normal
    for _, images, pan, tilt, _, axis in _scenes(40, 5, (75.0, 88.0), yaw=0.1):
        for cap, tracker in trackers.items():
            tracker.reset()
            pose = tracker.process(0.0, images[0], images[1], pan, tilt).objects['green']
            errors[cap].append(math.degrees(math.acos(min(1.0, abs(float(pose.axis @ axis))))))
    with_cap, without = (np.array(errors[c]) for c in (True, False))
    print(f'tipped bottle axis error deg, with the cap face: median {np.median(with_cap):.2f}, '
          f'p90 {np.percentile(with_cap, 90):.2f}; without: median {np.median(without):.2f}, '
          f'p90 {np.percentile(without, 90):.2f}')
    # seed 5: p90 2.93 against 4.86 deg (seeds 6-8: 3.10 / 3.84, 3.28 / 4.10, 2.64 / 3.95)
    assert np.percentile(with_cap, 90) < 0.9 * np.percentile(without, 90)
    assert np.median(with_cap) < min(np.median(without), 2.0)
