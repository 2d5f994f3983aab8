"""Pixel-wise silhouette fit of the bottle (ts_tracker.bottle_silhouette), without DDS."""

from __future__ import annotations

import math
import subprocess
import sys

import cv2
import numpy as np
import pytest

from ts_tracker.bottle_prior import BottleModel
from ts_tracker.bottle_silhouette import (
    BottleSilhouette,
    SilhouetteFitConfig,
    ViewObservation,
    observe,
)
from ts_tracker.camera_model import StereoRig
from ts_tracker.errors import ConfigError

PROFILE = (1.0, 0.0, 1.0, 0.62, 0.75, 0.72, 0.36, 0.8, 0.36, 1.0)
MODEL = BottleModel(0.065, 0.2, PROFILE)


def _angle(u: np.ndarray, v: np.ndarray) -> float:
    cos = abs(float(u @ v)) / float(np.linalg.norm(u) * np.linalg.norm(v))
    return math.degrees(math.acos(min(1.0, cos)))


def _tipped(elevation_deg: float) -> np.ndarray:
    """A unit axis lying nearly along the baseline (x), tilted towards the camera."""
    e = math.radians(elevation_deg)
    axis = np.array([math.cos(e), -0.05, -math.sin(e)])
    return axis / np.linalg.norm(axis)


def _membership(fitter: BottleSilhouette, view: int, centre: np.ndarray, axis: np.ndarray,
                ) -> ViewObservation:
    """An observation drawn independently of the fit's distance model: the hulls filled by
    OpenCV on a 16 x 16 subpixel grid, averaged per pixel, blurred (0.6 px) and passed through
    a steep ramp as the soft membership is (0 below coverage 0.4, 1 above 0.6)."""
    box = fitter.box(view, centre, axis)
    u0, v0, u1, v1 = box
    s, bits = 16, 4
    fine = np.zeros(((v1 - v0) * s, (u1 - u0) * s), np.uint8)
    for hull in fitter.hulls(view, centre, axis):
        sub = ((hull - [u0, v0] + 0.5) * s - 0.5) * (1 << bits)
        cv2.fillConvexPoly(fine, np.round(sub).astype(np.int32), 255, cv2.LINE_8, bits)
    coverage = cv2.resize(fine.astype(np.float32) / 255.0, (u1 - u0, v1 - v0),
                          interpolation=cv2.INTER_AREA)
    coverage = cv2.GaussianBlur(coverage, (0, 0), 0.6)
    return ViewObservation(np.clip((coverage - 0.4) / 0.2, 0.0, 1.0).astype(np.float32), box)


def test_predicted_coverage_has_the_side_silhouette_area() -> None:
    rig = StereoRig.default(distortion_left=(0.0,) * 5, distortion_right=(0.0,) * 5)
    fitter = BottleSilhouette(MODEL, rig)
    centre, axis = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])
    u0, v0, u1, v1 = fitter.box(0, centre, axis)
    vv, uu = np.mgrid[v0:v1, u0:u1]
    pixels = np.column_stack([uu.ravel(), vv.ravel()]).astype(float)
    area = fitter.coverage(0, centre, axis, pixels).sum()
    r, z = np.array(PROFILE[0::2]), np.array(PROFILE[1::2])
    side = float(np.sum(0.5 * (r[:-1] + r[1:]) * np.diff(z))) * MODEL.diameter * MODEL.height
    # each end cap seen obliquely adds half its rim ellipse (semi-axes r_cap, r_cap sin(angle))
    caps = 0.0
    for radius, x in ((r[0], -MODEL.reference_fraction), (r[-1], 1.0 - MODEL.reference_fraction)):
        x *= MODEL.height
        caps += 0.5 * math.pi * (0.5 * MODEL.diameter * radius) ** 2 * abs(x) / math.hypot(x, 1.0)
    expected = (side + caps) * rig.left.fx ** 2
    assert area == pytest.approx(expected, rel=0.005)


@pytest.mark.parametrize('elevation_deg', [-12.0, 4.0])
def test_fit_recovers_the_tilt_in_depth_of_a_bottle_along_the_baseline(
        elevation_deg: float) -> None:
    rig = StereoRig.default()
    fitter = BottleSilhouette(MODEL, rig, SilhouetteFitConfig())
    centre, axis = np.array([0.05, 0.02, 1.05]), _tipped(elevation_deg)
    observations = [_membership(fitter, view, centre, axis) for view in (0, 1)]
    # the start: 8 deg off in depth (what the tracker's two cues leave), 6 mm off, either sign
    start_axis = -_tipped(elevation_deg + 8.0)
    start_centre = centre + np.array([0.002, -0.001, -0.006])
    fit = fitter.fit(observations, start_centre, start_axis)
    assert _angle(start_axis, axis) > 7.5
    assert _angle(fit.axis, axis) < 0.5
    assert float(fit.axis @ axis) > 0.0  # bottom to top: the neck end found
    assert np.linalg.norm(fit.centre - centre) < 1e-3
    assert fit.cost < 0.1 * fit.start_cost
    gain, offset = fit.gains[0]
    assert gain == pytest.approx(1.0, abs=0.05) and abs(offset) < 0.05


def test_observe_weighs_pixels_as_the_segmentation_does() -> None:
    image = np.zeros((40, 60, 3), np.uint8)
    image[10:30, 20:50] = (60, 165, 40)  # the bottle's green (BGR)
    obs = observe(image, (10, 5, 55, 35), (((45, 100, 50), (80, 255, 255)),), 15.0, 20.0)
    assert obs.membership.shape == (30, 45)
    assert obs.membership[10, 20] == pytest.approx(1.0)
    assert obs.membership[0, 0] == 0.0


def test_bad_configuration_is_refused() -> None:
    with pytest.raises(ConfigError, match='free'):
        SilhouetteFitConfig(free='axis')
    with pytest.raises(ConfigError, match='rim_points'):
        SilhouetteFitConfig(rim_points=4)
    with pytest.raises(ConfigError, match='band_px'):
        SilhouetteFitConfig(band_px=-1.0)


def test_module_imports_no_ros() -> None:
    code = ('import sys, ts_tracker.bottle_silhouette; '
            'sys.exit(1 if "rclpy" in sys.modules else 0)')
    assert subprocess.run([sys.executable, '-c', code], check=False).returncode == 0
