"""Shape prior: analytic silhouette moments and the centroid-to-centre correction (no DDS)."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from ts_tracker.camera_model import StereoRig
from ts_tracker.config import pipeline_config_from_parameters
from ts_tracker.errors import ConfigError
from ts_tracker.shape_prior import ShapeModel, ShapePrior

SUPERSAMPLE = 16


def _raster_silhouette(points: np.ndarray, fx: float, cx: float, cy: float,
                       offset: float) -> tuple[np.ndarray, np.ndarray]:
    """Centroid and covariance (rectified px) of the convex hull of projected 3D points,
    rasterised at 1/16 px."""
    p = points - np.array([offset, 0.0, 0.0])
    uv = np.column_stack([fx * p[:, 0] / p[:, 2] + cx, fx * p[:, 1] / p[:, 2] + cy])
    origin = np.floor(uv.min(axis=0)) - 2
    size = (np.ceil(uv.max(axis=0) - origin) + 4).astype(int) * SUPERSAMPLE
    mask = np.zeros((size[1], size[0]), np.uint8)
    hull = cv2.convexHull(np.round((uv - origin) * SUPERSAMPLE).astype(np.int32))
    cv2.fillConvexPoly(mask, hull, 1)
    ys, xs = np.nonzero(mask)
    xy = np.column_stack([xs, ys]) / SUPERSAMPLE + origin
    return xy.mean(axis=0), np.cov(xy.T, bias=True)


def _box_points(model: ShapeModel, prior: ShapePrior, centre: np.ndarray, up: np.ndarray,
                yaw: float) -> np.ndarray:
    R = prior._rotations(up, np.array([yaw]))[0]
    return prior._local @ R.T + centre


@pytest.mark.parametrize('yaw_deg', [0.0, 17.0, 44.0, 71.0])
def test_predicted_box_silhouette_matches_a_rasterised_hull(yaw_deg: float) -> None:
    rig = StereoRig.default()
    model = ShapeModel('box', (0.06, 0.06, 0.07))
    prior = ShapePrior(model, rig)
    centre = np.array([0.12, 0.05, 1.1])
    up = np.array([0.0, -math.cos(0.4), math.sin(0.4)])  # looking 23 deg down
    yaw = math.radians(yaw_deg)
    centroids, covariances, _ = prior.predict(centre, up, np.array([yaw]))
    points = _box_points(model, prior, centre, up, yaw)
    for view, offset in enumerate((0.0, rig.baseline)):
        c, cov = _raster_silhouette(points, rig.left.fx, rig.left.cx, rig.left.cy, offset)
        assert np.allclose(centroids[view, 0], c, atol=0.03)
        assert np.allclose(covariances[view, 0], cov, rtol=0.02, atol=0.3)


@pytest.mark.parametrize(('shape', 'size', 'max_rms_mm'), [
    ('box', (0.06, 0.06, 0.07), 0.8), ('box', (0.07, 0.05, 0.05), 0.8),
    ('box', (0.16, 0.16, 0.09), 3.0), ('cylinder', (0.065, 0.065, 0.07), 0.8),
])
def test_correction_recovers_the_centre_from_exact_silhouettes(
    shape: str, size: tuple[float, float, float], max_rms_mm: float,
) -> None:
    """Centroids of the true silhouettes over a sweep of yaws: plain triangulation is off by
    millimetres (the two views see different faces), the corrected centre by much less."""
    rig = StereoRig.default()
    model = ShapeModel(shape, size)
    prior = ShapePrior(model, rig)
    centre = np.array([-0.08, 0.04, 1.15])
    up = np.array([0.0, -math.cos(0.35), math.sin(0.35)])
    plain_errors, corrected_errors = [], []
    for yaw_deg in np.arange(1.0, 180.0, 7.0) if shape != 'cylinder' else [0.0]:
        points = _box_points(model, prior, centre, up, math.radians(yaw_deg))
        (cl, cov_l), (cr, cov_r) = (
            _raster_silhouette(points, rig.left.fx, rig.left.cx, rig.left.cy, offset)
            for offset in (0.0, rig.baseline))
        plain_errors.append(np.linalg.norm(rig.points_from_rectified(cl, cr)[0] - centre))
        prior.reset()  # unrelated poses: no yaw continuity
        corrected_errors.append(np.linalg.norm(prior.correct(cl, cr, cov_l, cov_r, up) - centre))
    plain_rms = 1e3 * math.sqrt(np.mean(np.square(plain_errors)))
    corrected_rms = 1e3 * math.sqrt(np.mean(np.square(corrected_errors)))
    assert corrected_rms < max_rms_mm
    if shape == 'box':
        assert corrected_rms < 0.4 * plain_rms, (plain_rms, corrected_rms)


def test_shape_parameters_reach_the_tracker_and_bad_ones_are_named() -> None:
    config = pipeline_config_from_parameters(
        {'red.shape': 'box', 'red.size_m': [0.06, 0.06, 0.07]})
    red = config.tracker.objects[0]
    assert (red.shape, red.size_m) == ('box', (0.06, 0.06, 0.07))
    assert config.tracker.objects[1].shape == 'none'
    with pytest.raises(ConfigError, match='shape must be one of'):
        pipeline_config_from_parameters({'red.shape': 'sphere', 'red.size_m': [0.1, 0.1, 0.1]})
    with pytest.raises(ConfigError, match=r"object 'red'.*3 positive sizes"):
        pipeline_config_from_parameters({'red.shape': 'box'})
    with pytest.raises(ConfigError, match=r'red\.size_m needs 3 numbers'):
        pipeline_config_from_parameters({'red.shape': 'box', 'red.size_m': [0.1, 0.1]})


def test_yaw_is_followed_between_frames_and_searched_again_after_a_reset() -> None:
    rig = StereoRig.default()
    model = ShapeModel('box', (0.06, 0.06, 0.07))
    prior = ShapePrior(model, rig)
    prior.full_search_every = 15
    centre = np.array([0.05, 0.02, 1.0])
    up = np.array([0.0, -math.cos(0.35), math.sin(0.35)])

    def fit(yaw_deg: float) -> float:
        points = _box_points(model, prior, centre, up, math.radians(yaw_deg))
        (_, cov_l), (_, cov_r) = (
            _raster_silhouette(points, rig.left.fx, rig.left.cx, rig.left.cy, offset)
            for offset in (0.0, rig.baseline))
        return math.degrees(prior.fit(centre, up, cov_l, cov_r)[0])

    for yaw_deg in (20.0, 23.0, 26.0, 29.0):  # a box turning 3 deg per frame
        assert abs(fit(yaw_deg) - yaw_deg) < 1.0
    prior.reset()
    assert abs(fit(62.0) - 62.0) < 1.0


def test_scene_object_files_load_with_their_priors() -> None:
    from ts_tracker.config import CONFIG_DIR, load_parameters

    files = sorted((CONFIG_DIR / 'objects').glob('*.yaml'))
    assert {f.stem for f in files} >= {'leapfrog', 'basket', 'place', 'gesture', 'pour'}
    for path in files:
        config = pipeline_config_from_parameters(load_parameters(path)).tracker
        assert any(o.shape != 'none' for o in config.objects), path
        assert config.names == ('red', 'green', 'blue', 'yellow')


def test_dilation_of_the_predicted_covariance_follows_the_area_growth() -> None:
    """An ellipse of semi-axes 20 and 8 px grown by 0.5 px all round: the dilated prediction has
    the anisotropic part of the grown ellipse's covariance (a grown mask is not read as a yaw)."""
    from ts_tracker.shape_prior import _dilated

    def ellipse(a: float, b: float, angle: float) -> tuple[np.ndarray, float]:
        R = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
        return R @ np.diag([a * a / 4.0, b * b / 4.0]) @ R.T, math.pi * a * b

    cov, area = ellipse(20.0, 8.0, 0.4)
    grown, grown_area = ellipse(20.5, 8.5, 0.4)
    out = _dilated(cov[None], np.array([area]), np.array([grown_area]))[0]

    def aniso(m: np.ndarray) -> np.ndarray:
        return np.array([m[0, 0] - m[1, 1], 2.0 * m[0, 1]])

    change = aniso(grown) - aniso(cov)
    np.testing.assert_allclose(aniso(out) - aniso(cov), change, rtol=0.1)
    assert np.trace(out) == pytest.approx(np.trace(grown), rel=0.01)
