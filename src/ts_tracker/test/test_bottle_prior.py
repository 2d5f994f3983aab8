"""Bottle prior geometry (no DDS): profile, reference point, predicted silhouette centroids."""

from __future__ import annotations

import itertools
import math

import cv2
import numpy as np
import pytest

from ts_tracker.bottle_prior import _RIM_POINTS, MAX_ELEVATION, BottleModel, BottlePrior
from ts_tracker.camera_model import StereoRig
from ts_tracker.config import pipeline_config_from_parameters
from ts_tracker.errors import ConfigError

# body, shoulder, neck (radius / R, height / h), as in config/objects/pour.yaml
PROFILE = (1.0, 0.0, 1.0, 0.62, 0.75, 0.72, 0.36, 0.8, 0.36, 1.0)


def test_reference_point_is_the_side_silhouette_centroid() -> None:
    assert BottleModel(0.07, 0.1).reference_fraction == pytest.approx(0.5)
    z = np.linspace(0.0, 1.0, 200001)
    r = np.interp(z, PROFILE[1::2], PROFILE[0::2])
    expected = float((z * r).sum() / r.sum())
    assert BottleModel(0.065, 0.2, PROFILE).reference_fraction == pytest.approx(expected, abs=1e-5)


@pytest.mark.parametrize('profile', [
    (1.0, 0.0, 1.0),  # odd length
    (1.0, 0.0),  # one ring
    (1.0, 0.1, 1.0, 1.0),  # does not start at the bottom
    (1.0, 0.0, 0.5, 0.6, 0.5, 0.6, 0.3, 1.0),  # not rising
    (1.0, 0.0, 0.0, 1.0),  # zero radius
])
def test_bad_profiles_are_named(profile: tuple[float, ...]) -> None:
    with pytest.raises(ConfigError, match='profile'):
        BottleModel(0.065, 0.2, profile)
    with pytest.raises(ConfigError, match=r"object 'green'.*profile"):
        pipeline_config_from_parameters({'green.shape': 'bottle',
                                         'green.size_m': [0.065, 0.065, 0.2],
                                         'green.profile': list(profile)})


def test_bottle_parameters_reach_the_tracker() -> None:
    config = pipeline_config_from_parameters({
        'green.shape': 'bottle', 'green.size_m': [0.065, 0.065, 0.2],
        'green.profile': list(PROFILE), 'stereo.axis_elevation_std_deg': 5.0})
    green = config.tracker.objects[1]
    assert (green.shape, green.profile) == ('bottle', PROFILE)
    assert config.tracker.stereo.axis_elevation_std_deg == 5.0
    with pytest.raises(ConfigError, match='axis_elevation_std_deg'):
        pipeline_config_from_parameters({'stereo.axis_elevation_std_deg': -1.0})


def _rasterised_offsets(prior: BottlePrior, centre: np.ndarray, axis: np.ndarray,
                        supersample: int = 16) -> np.ndarray:
    """Centroid offsets of the union of the frusta's hulls (rims as polygons of the prior's
    point count) filled into a mask."""
    rig, model = prior.rig, prior.model
    e1 = np.cross(axis, [1.0, 0.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    t = np.linspace(0.0, 2.0 * math.pi, _RIM_POINTS, endpoint=False)
    ring = np.outer(np.cos(t), e1) + np.outer(np.sin(t), e2)
    rings = model.rings
    out = []
    for camera in (rig.left, rig.right):
        rims = [camera.project_rectified(centre + (z - model.reference_fraction * model.height)
                                         * axis + r * ring) for r, z in rings]
        lo = np.floor(np.vstack(rims).min(0)) - 2.0
        size = np.ceil((np.vstack(rims).max(0) - lo + 2.0) * supersample).astype(int)
        mask = np.zeros((size[1], size[0]), np.uint8)
        for a, b in itertools.pairwise(rims):
            hull = cv2.convexHull(((np.vstack([a, b]) - lo) * supersample * 16).astype(np.int32))
            cv2.fillConvexPoly(mask, hull, 1, lineType=cv2.LINE_8, shift=4)
        m = cv2.moments(mask, binaryImage=True)
        centroid = np.array([m['m10'], m['m01']]) / m['m00'] / supersample + lo
        out.append(centroid - camera.project_rectified(centre[None])[0])
    return np.array(out)


def test_predicted_centroids_match_the_filled_silhouette() -> None:
    prior = BottlePrior(BottleModel(0.065, 0.2, PROFILE), StereoRig.default())
    rng = np.random.default_rng(4)
    tested = 0
    while tested < 12:
        centre = np.array([rng.uniform(-0.2, 0.2), rng.uniform(-0.1, 0.1), rng.uniform(0.8, 1.4)])
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        if abs(axis @ centre) / np.linalg.norm(centre) > math.sin(MAX_ELEVATION):
            continue  # nearer end-on the prior is not used
        predicted = prior.offsets(centre, axis[None])[:, 0]
        assert np.abs(predicted - _rasterised_offsets(prior, centre, axis)).max() < 0.06
        tested += 1


def test_a_bottle_seen_nearly_end_on_is_not_corrected() -> None:
    prior = BottlePrior(BottleModel(0.065, 0.2, PROFILE), StereoRig.default())
    centre = np.array([0.0, 0.0, 1.0])
    axis = np.array([0.0, -math.sin(math.radians(30.0)), -math.cos(math.radians(30.0))])
    uv = np.array([319.5, 239.5])
    assert np.array_equal(prior.correct(uv, uv - [55.0, 0.0], axis, centre), centre)
    side_on = np.array([0.0, -1.0, 0.0])
    assert not np.array_equal(prior.correct(uv, uv - [55.0, 0.0], side_on, centre), centre)


def test_a_cylinder_seen_side_on_has_no_offset_and_a_tipped_bottle_has_one() -> None:
    rig = StereoRig.default()
    cylinder = BottlePrior(BottleModel(0.07, 0.1), rig)
    side_on = cylinder.offsets(np.array([0.0, 0.0, 1.0]), np.array([[0.0, -1.0, 0.0]]))
    assert np.abs(side_on[0, 0]).max() < 1e-4  # left view: symmetric about the centre
    # a bottle lying along the baseline: the two views see its caps at different angles, so
    # its silhouette centroids are offset by different amounts (the disparity is biased)
    bottle = BottlePrior(BottleModel(0.065, 0.2, PROFILE), rig)
    tipped = bottle.offsets(np.array([0.05, 0.1, 1.0]), np.array([[1.0, 0.0, 0.05]]) /
                            math.hypot(1.0, 0.05))
    assert abs(tipped[0, 0, 0] - tipped[1, 0, 0]) > 0.2


def test_averaging_over_the_elevation_is_smooth() -> None:
    rig = StereoRig.default()
    sharp = BottlePrior(BottleModel(0.065, 0.2, PROFILE), rig, elevation_std_deg=0.0)
    smooth = BottlePrior(BottleModel(0.065, 0.2, PROFILE), rig, elevation_std_deg=8.0)
    centre = np.array([0.05, 0.1, 1.0])
    steps = []
    for prior in (sharp, smooth):
        disparity = []
        for elevation in np.radians(np.arange(-6.0, 6.5, 1.0)):
            axis = np.array([math.cos(elevation), 0.0, math.sin(elevation)])
            o = prior.averaged_offsets(centre, axis)
            disparity.append(o[0, 0] - o[1, 0])
        steps.append(np.abs(np.diff(disparity)).max())
    # within a few degrees of elevation the caps' sides swap: a step in the sharp offsets
    assert steps[0] > 0.1
    assert steps[1] < 0.5 * steps[0]
