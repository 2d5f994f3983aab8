"""The tracker's faster formulations give what the direct computations give (no DDS).

Each test computes a quantity the plain way (pixel by pixel, triangle by triangle, through the
rig) and compares it with the code the tracker runs: exactly where only the order of the
operations could differ, to floating-point rounding otherwise.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from ts_tracker.camera_model import StereoRig
from ts_tracker.segmentation import (
    ObjectColour,
    PlaneThresholds,
    SegmentationConfig,
    ViewSegmenter,
    blob_from_mask,
    threshold,
    to_hsv,
)
from ts_tracker.shape_prior import ShapeModel, ShapePrior
from ts_tracker.tracker import DEFAULT_OBJECTS


def _random_blob(rng: np.random.Generator, soft: bool) -> np.ndarray:
    """A rotated ellipse with a hole and a stray patch in a box, binary (0/255) or soft."""
    height, width = rng.integers(20, 90, size=2)
    mask = np.zeros((height, width), np.uint8)
    centre = (int(rng.integers(5, width - 5)), int(rng.integers(5, height - 5)))
    axes = (int(rng.integers(3, max(width // 2, 4))), int(rng.integers(2, max(height // 3, 3))))
    cv2.ellipse(mask, centre, axes, float(rng.uniform(0.0, 180.0)), 0.0, 360.0, 255, -1)
    cv2.circle(mask, centre, int(rng.integers(0, 3)), 0, -1)
    mask[rng.integers(0, height), rng.integers(0, width)] = 255
    if not soft:
        return mask
    return cv2.GaussianBlur(mask.astype(np.float32) / 255.0, (5, 5), float(rng.uniform(0.5, 2.0)))


@pytest.mark.parametrize('soft', [False, True])
def test_blob_ends_and_bounding_box_are_those_of_every_pixel(soft: bool) -> None:
    rng = np.random.default_rng(5)
    for _ in range(60):
        mask = _random_blob(rng, soft)
        offset = (int(rng.integers(0, 500)), int(rng.integers(0, 400)))
        blob = blob_from_mask(mask, offset)
        assert blob is not None
        ys, xs = np.nonzero(mask >= 0.5 if soft else mask)
        cu, cv = blob.centroid
        along = (xs + (offset[0] - cu)) * blob.axis[0] + (ys + (offset[1] - cv)) * blob.axis[1]
        np.testing.assert_allclose(blob.extent, (along.min() - 0.5, along.max() + 0.5),
                                   rtol=0.0, atol=1e-9)
        assert blob.bbox == (int(xs.min()) + offset[0], int(ys.min()) + offset[1],
                             int(xs.max() - xs.min() + 1), int(ys.max() - ys.min() + 1))
    assert blob_from_mask(np.zeros((5, 7), np.uint8), (0, 0)) is None
    # weights all below one half: moments but no pixel inside
    assert blob_from_mask(np.full((5, 7), 0.2, np.float32), (0, 0)) is None


@pytest.mark.parametrize('kernel', [0, 3, 5])
def test_coarse_components_are_those_of_the_whole_mask(kernel: int) -> None:
    """Opening, closing and contours inside the mask's grown bounding box give the contours of
    the whole mask: blobs anywhere (also at the image border), specks the opening removes,
    gaps the closing fills."""
    segmenter = ViewSegmenter((ObjectColour('red', (((0, 0, 0), (179, 255, 255)),)),),
                              SegmentationConfig(morphology_kernel=kernel))
    rng = np.random.default_rng(11)
    for trial in range(80):
        mask = np.zeros((60, 80), np.uint8)
        for _ in range(rng.integers(0, 4)):
            centre = (int(rng.integers(-3, 83)), int(rng.integers(-3, 63)))
            axes = (int(rng.integers(1, 12)), int(rng.integers(1, 9)))
            cv2.ellipse(mask, centre, axes, float(rng.uniform(0.0, 180.0)), 0.0, 360.0, 255, -1)
        specks = rng.integers(0, 6)
        mask[rng.integers(0, 60, specks), rng.integers(0, 80, specks)] = 255
        mask[rng.integers(0, 60, specks), rng.integers(0, 80, specks)] = 0
        whole = mask
        if segmenter._kernel is not None:
            whole = cv2.morphologyEx(whole, cv2.MORPH_OPEN, segmenter._kernel)
            whole = cv2.morphologyEx(whole, cv2.MORPH_CLOSE, segmenter._kernel)
        expected, _ = cv2.findContours(whole, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        got = segmenter._components(mask)
        assert len(got) == len(expected), trial
        for a, b in zip(got, expected, strict=True):
            np.testing.assert_array_equal(a, b)


def test_masks_from_the_planes_are_those_of_the_colour_image() -> None:
    rng = np.random.default_rng(3)
    hsv = rng.integers(0, 256, size=(48, 64, 3), dtype=np.uint8)
    hsv[..., 0] %= 180
    hsv[:4] = (0, 255, 255)
    hsv[4:8] = (179, 0, 0)
    ranges = [o.hsv_ranges for o in DEFAULT_OBJECTS]
    for _ in range(40):
        lo = rng.integers(0, [180, 256, 256])
        hi = np.minimum(lo + rng.integers(0, 120, size=3), [179, 255, 255])
        if rng.random() < 0.5:
            hi[1:] = 255
        ranges.append(((tuple(int(v) for v in lo), tuple(int(v) for v in hi)),))
    ranges.append((((0, 0, 0), (179, 255, 255)),))
    planes = PlaneThresholds(hsv)
    for r in ranges + ranges[:3]:  # the second time from the tested channels
        np.testing.assert_array_equal(planes.mask(r), threshold(hsv, r))


def test_colour_conversion_of_a_box_is_opencvs() -> None:
    rng = np.random.default_rng(2)
    image = rng.integers(0, 256, size=(120, 160, 3), dtype=np.uint8)
    for v0, v1, u0, u1 in ((3, 90, 7, 31), (0, 120, 0, 160), (50, 51, 10, 90), (9, 60, 99, 100)):
        box = image[v0:v1, u0:u1]
        np.testing.assert_array_equal(to_hsv(box), cv2.cvtColor(box, cv2.COLOR_BGR2HSV))


def _silhouettes_per_triangle(prior: ShapePrior, centre: np.ndarray, up: np.ndarray,
                              yaws: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Centroids (2, K, 2), covariances (2, K, 2, 2) and areas (2, K) of the front-facing
    triangles' union, summed triangle by triangle in each view."""
    rig = prior.rig
    fx, fy, cx, cy = rig.left.fx, rig.left.fy, rig.left.cx, rig.left.cy
    centroids = np.zeros((2, len(yaws), 2))
    covariances = np.zeros((2, len(yaws), 2, 2))
    areas = np.zeros((2, len(yaws)))
    for k, R in enumerate(prior._rotations(up, yaws)):
        points = prior._local @ R.T + centre
        for view, shift in enumerate((0.0, rig.baseline)):
            uv = np.column_stack([fx * (points[:, 0] - shift) / points[:, 2] + cx,
                                  fy * points[:, 1] / points[:, 2] + cy])
            m00, m1, m2 = 0.0, np.zeros(2), np.zeros((2, 2))
            for triangle in prior._triangles:
                p0, p1, p2 = uv[triangle]
                signed = 0.5 * ((p1[0] - p0[0]) * (p2[1] - p0[1])
                                - (p2[0] - p0[0]) * (p1[1] - p0[1]))
                if signed >= 0.0:  # faces away from the camera
                    continue
                a = -signed
                m00 += a
                m1 += a * (p0 + p1 + p2) / 3.0
                m2 += a * (np.outer(p0, p0) + np.outer(p1, p1) + np.outer(p2, p2)
                           + np.outer(p0 + p1 + p2, p0 + p1 + p2)) / 12.0
            areas[view, k] = m00
            centroids[view, k] = m1 / m00
            covariances[view, k] = m2 / m00 - np.outer(m1 / m00, m1 / m00)
    return centroids, covariances, areas


@pytest.mark.parametrize(('shape', 'size'), [
    ('box', (0.06, 0.06, 0.07)), ('box', (0.16, 0.16, 0.09)), ('cylinder', (0.065, 0.065, 0.07)),
])
def test_predicted_moments_are_the_sums_over_front_facing_triangles(
    shape: str, size: tuple[float, float, float],
) -> None:
    rig = StereoRig.default()
    prior = ShapePrior(ShapeModel(shape, size), rig)
    rng = np.random.default_rng(8)
    for _ in range(6):
        centre = np.array([rng.uniform(-0.3, 0.3), rng.uniform(-0.2, 0.2), rng.uniform(0.6, 1.6)])
        tilt = rng.uniform(0.1, 0.7)
        up = np.array([rng.normal(0.0, 0.1), -math.cos(tilt), math.sin(tilt)])
        yaws = rng.uniform(0.0, math.pi, size=5)
        centroids, covariances, projected = prior.predict(centre, up, yaws)
        ref_centroids, ref_covariances, ref_areas = _silhouettes_per_triangle(
            prior, centre, up, yaws)
        np.testing.assert_allclose(centroids, ref_centroids, rtol=0.0, atol=1e-9)
        np.testing.assert_allclose(covariances, ref_covariances, rtol=1e-10, atol=1e-8)
        areas = prior._moments(centre, prior._basis(up) @ prior._camera,
                               prior._turned_vertices(yaws)).area
        np.testing.assert_allclose(areas, ref_areas, rtol=1e-12)
        for view, shift in enumerate((0.0, rig.baseline)):
            assert projected[view, 0] == pytest.approx(
                rig.left.fx * (centre[0] - shift) / centre[2] + rig.left.cx, abs=1e-9)
            assert projected[view, 1] == pytest.approx(
                rig.left.fy * centre[1] / centre[2] + rig.left.cy, abs=1e-9)


def test_the_fine_search_grid_turns_about_the_coarse_yaw() -> None:
    """The fine search's vertices turned by the grid and the projection turned by the best
    coarse yaw predict what the vertices turned by their sum predict."""
    rig = StereoRig.default()
    prior = ShapePrior(ShapeModel('box', (0.07, 0.05, 0.05)), rig)
    centre = np.array([0.1, -0.05, 1.2])
    up = np.array([0.0, -math.cos(0.4), math.sin(0.4)])
    projection = prior._basis(up) @ prior._camera
    best = 0.7
    turned = prior._moments(centre, prior._turned(projection, best), prior._fine_vertices)
    direct = prior._moments(centre, projection, prior._turned_vertices(best + prior._fine))
    for a, b in zip(turned, direct, strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-9)


def test_triangulation_in_floats_is_the_rigs() -> None:
    rig = StereoRig.default()
    prior = ShapePrior(ShapeModel('box', (0.06, 0.06, 0.07)), rig)
    rng = np.random.default_rng(4)
    for _ in range(200):
        left = rng.uniform([0.0, 0.0], [640.0, 480.0])
        right = left - [rng.uniform(-5.0, 200.0), rng.normal(0.0, 2.0)]
        expected = rig.points_from_rectified(left, right)[0]
        got = prior._triangulate(*left, *right)
        if left[0] - right[0] > 0.0:
            assert np.array_equal(got, expected)
        else:
            assert np.isnan(got).all() and np.isnan(expected[2])


def test_both_views_pixels_are_each_cameras_projection() -> None:
    # a calibrated (not the default) rig: the right camera's P has its own Tx only
    rig = StereoRig.default(focal_px=612.0, baseline_m=0.12)
    rng = np.random.default_rng(5)
    points = rng.uniform([-0.4, -0.3, 0.5], [0.4, 0.3, 2.0], (7, 5, 3))
    pixels = rig.rectified_pixels(points)
    assert pixels.shape == (2, 7, 5, 2)
    for view, camera in enumerate((rig.left, rig.right)):
        expected = camera.project_rectified(points.reshape(-1, 3)).reshape(7, 5, 2)
        np.testing.assert_allclose(pixels[view], expected, rtol=0.0, atol=1e-9)


@pytest.mark.parametrize('nodes', [[0, 3, 9, 10, 19], [0, 19], [2, 7, 15]])
def test_interpolation_weights_are_numpys_interp(nodes: list[int]) -> None:
    from ts_tracker.bottle_ends import _interpolation

    rng = np.random.default_rng(6)
    elevations = np.sort(rng.uniform(-0.6, 0.6, 20))
    values = rng.normal(size=(len(nodes), 3))
    weights = _interpolation(elevations, np.array(nodes))
    for c in range(3):
        expected = np.interp(elevations, elevations[nodes], values[:, c])
        np.testing.assert_allclose(weights @ values[:, c], expected, rtol=0.0, atol=1e-12)
