"""Stereo matching of blobs, triangulation and 3D principal axis (numpy only, no ROS).

Blobs of the same object in the two views are paired when their rectified centroids lie on the
same row (epipolar consistency), their disparity gives a depth inside the working range and their
areas agree. The pair is triangulated from the rectified pixels of the centroids. The 3D principal
axis is the intersection of the two planes through each camera centre and its image principal
axis (the back-projected image lines); when those planes are almost the same (the axis lies in
an epipolar plane) the axis comes from triangulating the blob ends instead.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from ts_tracker.camera_model import PinholeCamera, StereoRig
from ts_tracker.errors import ConfigError
from ts_tracker.segmentation import Blob
from ts_tracker.shape_prior import ShapePrior

Array = NDArray[np.float64]


@dataclass(frozen=True)
class StereoConfig:
    """Epipolar tolerance (rectified pixels, plus ``epipolar_fraction`` of the blob's minor
    extent), working depth range (m), the largest left/right area ratio, and the assumed
    standard deviations (rad) of the back-projected axis planes and of the blob-ends direction
    that weight the two axis cues."""

    epipolar_tolerance_px: float = 3.0
    epipolar_fraction: float = 0.25
    min_depth_m: float = 0.25
    max_depth_m: float = 4.0
    max_area_ratio: float = 2.0
    plane_sigma: float = 0.002
    ends_sigma: float = 1.0

    def __post_init__(self) -> None:
        if self.epipolar_tolerance_px <= 0.0 or not (0.0 < self.min_depth_m < self.max_depth_m):
            raise ConfigError('need epipolar_tolerance_px > 0 and 0 < min_depth_m < max_depth_m')
        if self.max_area_ratio < 1.0:
            raise ConfigError(f'max_area_ratio must be >= 1, got {self.max_area_ratio}')


@dataclass(frozen=True)
class StereoMeasurement:
    """A triangulated object in the LEFT rectified frame: centre (3,), unit axis (3,) or None when
    the object is not elongated in both views, and the match quality."""

    position: Array
    axis: Array | None
    epipolar_error_px: float
    disparity_px: float


_UNDISTORT_CRITERIA = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 20, 1e-10)


def rectify_points(camera: PinholeCamera, uv_raw: Array) -> Array:
    """Rectified pixels (N, 2) of raw pixels (N, 2): the same mapping as
    ``PinholeCamera.rectify_point`` (plumb_bob inverse, R, P), computed by OpenCV for speed."""
    if len(uv_raw) == 0:
        return np.zeros((0, 2))
    out = cv2.undistortPoints(
        np.ascontiguousarray(uv_raw, dtype=np.float64).reshape(-1, 1, 2), camera.K, camera.D,
        R=camera.R, P=camera.P, criteria=_UNDISTORT_CRITERIA,
    )
    return out.reshape(-1, 2)


@dataclass(frozen=True)
class RectifiedBlob:
    """A blob with its centroid (2,), unit principal direction (2,) and two ends (2, 2) in the
    rectified image."""

    blob: Blob
    centroid: Array
    direction: Array
    ends: Array


def rectify_blobs(camera: PinholeCamera, blobs: list[Blob]) -> list[RectifiedBlob]:
    """Rectify centroid, axis tip and ends of every blob of a view in one call."""
    if not blobs:
        return []
    raw = []
    for b in blobs:
        step = max(b.major_std, 1.0)
        raw.extend([b.centroid, b.centroid + step * b.axis,
                    b.centroid + b.extent[0] * b.axis, b.centroid + b.extent[1] * b.axis])
    rect = rectify_points(camera, np.array(raw)).reshape(len(blobs), 4, 2)
    out = []
    for b, r in zip(blobs, rect, strict=True):
        d = r[1] - r[0]
        out.append(RectifiedBlob(b, r[0], d / max(float(np.linalg.norm(d)), 1e-12), r[2:4]))
    return out


def _cross(a: Array, b: Array) -> Array:
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _ray(camera: PinholeCamera, uv_rect: Array) -> Array:
    return np.array([(uv_rect[0] - camera.cx) / camera.fx, (uv_rect[1] - camera.cy) / camera.fy,
                     1.0])


class StereoMatcher:
    """Pairs and triangulates blobs of a rectified stereo rig."""

    def __init__(self, rig: StereoRig, config: StereoConfig) -> None:
        self.rig = rig
        self.config = config
        self._disparity_min = rig.left.fx * rig.baseline / config.max_depth_m
        self._disparity_max = rig.left.fx * rig.baseline / config.min_depth_m

    def match(
        self, left: list[RectifiedBlob], right: list[RectifiedBlob], min_elongation: float,
        prior: ShapePrior | None = None, up: Array | None = None,
    ) -> StereoMeasurement | None:
        """The most consistent left/right pair of one object's blobs, triangulated, or None.

        With a shape ``prior`` (and ``up``, world z in the left rectified frame) the centre is
        the prior's correction of the centroid triangulation (see :mod:`ts_tracker.shape_prior`).
        """
        if not left or not right:
            return None
        best: tuple[float, int, int, float, float] | None = None
        for i, rl in enumerate(left):
            bl = rl.blob
            minor = 2.0 * bl.minor_std
            tolerance = self.config.epipolar_tolerance_px + self.config.epipolar_fraction * minor
            for j, rr in enumerate(right):
                br = rr.blob
                dv = abs(float(rl.centroid[1] - rr.centroid[1]))
                disparity = float(rl.centroid[0] - rr.centroid[0])
                ratio = max(bl.area, br.area) / max(min(bl.area, br.area), 1e-9)
                if (dv > tolerance or ratio > self.config.max_area_ratio
                        or not (self._disparity_min <= disparity <= self._disparity_max)):
                    continue
                cost = dv / tolerance + math.log(ratio)
                if best is None or cost < best[0]:
                    best = (cost, i, j, dv, disparity)
        if best is None:
            return None
        _, i, j, dv, disparity = best
        elongated = (left[i].blob.elongation >= min_elongation
                     and right[j].blob.elongation >= min_elongation)
        # the reference point of an object is its silhouette centroid (for a bottle that is
        # below the middle of its height; ts_sim's ground truth uses the same point)
        if prior is not None and up is not None:
            position = prior.correct(left[i].centroid, right[j].centroid,
                                     left[i].blob.covariance, right[j].blob.covariance, up)
        else:
            position = self.rig.points_from_rectified(left[i].centroid, right[j].centroid)[0]
        axis = self._axis(left[i], right[j]) if elongated else None
        return StereoMeasurement(position, axis, dv, disparity)

    def _axis(self, rl: RectifiedBlob, rr: RectifiedBlob) -> Array | None:
        """3D principal axis (unit, left rectified frame) of a matched pair.

        Least squares over unit vectors a: the axis lies in both back-projected planes
        (n_left . a = 0, n_right . a = 0) and, with a small weight, along the line through the
        triangulated blob ends; the ends only decide when the two planes (nearly) coincide.
        """
        left, right = self.rig.left, self.rig.right
        n_left = _cross(_ray(left, rl.centroid), _ray(left, rl.centroid + rl.direction))
        n_right = _cross(_ray(right, rr.centroid), _ray(right, rr.centroid + rr.direction))
        n_left /= np.linalg.norm(n_left)
        n_right /= np.linalg.norm(n_right)
        M = (np.outer(n_left, n_left) + np.outer(n_right, n_right)) / self.config.plane_sigma**2
        ends = self._ends_direction(rl, rr)
        if ends is not None:
            M += (np.eye(3) - np.outer(ends, ends)) / self.config.ends_sigma**2
        eigenvalues, eigenvectors = np.linalg.eigh(M)
        axis = eigenvectors[:, 0]
        if eigenvalues[1] - eigenvalues[0] < 1e-6 * eigenvalues[2]:
            return None  # not determined
        if axis[1] > 0.0:  # image-up (rectified -y) sign; the world sign is chosen later
            axis = -axis
        return axis

    def _ends_direction(self, rl: RectifiedBlob, rr: RectifiedBlob) -> Array | None:
        """Unit direction between the two triangulated blob ends, or None."""
        ends_l, ends_r = rl.ends, rr.ends
        if np.dot(ends_l[1] - ends_l[0], ends_r[1] - ends_r[0]) < 0.0:
            ends_r = ends_r[::-1]
        points = self.rig.points_from_rectified(ends_l, ends_r)
        d = points[1] - points[0]
        norm = float(np.linalg.norm(d))
        if not np.isfinite(norm) or norm == 0.0:
            return None
        return d / norm
