"""Bottle prior: correct the triangulated silhouette centroid of a known surface of revolution.

A bottle (wide body, shoulder, narrow neck) is tracked at its reference point, the centroid of
its side silhouette on its axis (``int z r(z) dz / int r(z) dz`` of its profile; what a
centroid tracker measures when the bottle is seen from the side, and the point ts_sim publishes).
Seen obliquely or tipped, the silhouette centroid is not the image of that point: the end caps'
rim ellipses (semi-axis r |cos(axis, line of sight)|) and the perspective shift it, and
differently in the two views. On the pour bags the tipped bottle's centroid disparity was 0.4-0.6
px too large (7-13 mm too near, docs/tracker.md). This module predicts the silhouette of the
profile at a pose: each frustum between two profile rings is convex, so its silhouette is the
convex hull of its two projected rim circles; adjacent hulls overlap in their shared rim ellipse,
so the first moments of the silhouette are the hulls' minus the inner rims' (polygon moments).

The predicted offset ``silhouette centroid - projected reference point`` of each view depends on
the axis, and where the axis is nearly perpendicular to the line of sight (tipped along the
baseline) it changes by about a pixel of disparity within a few degrees of the axis' elevation
(which end cap faces the cameras), where the measured axis is least certain. The offset is
therefore averaged over the elevation (tilt towards the camera) with a Gaussian of
``elevation_std_deg`` (Gauss-Hermite quadrature, five nodes), then subtracted from the observed
centroids and the pair triangulated again (once more at the corrected centre changes it by
< 0.1 mm).
No ROS, numpy and OpenCV only.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from ts_tracker.camera_model import StereoRig
from ts_tracker.errors import ConfigError

Array = NDArray[np.float64]

_RIM_POINTS = 24
# the frusta's hulls overlap only in their shared rims while the axis is at least this far
# from the line of sight (50 deg: predicted centroids within 0.06 px of the filled union;
# 30-40 deg: up to 0.5 px), so the prior corrects no centre seen closer to end-on
MAX_ELEVATION = math.radians(40.0)
# the inner five nodes of the seven-point Gauss-Hermite rule for a standard normal variable (the
# outer two, at +-3.75 std, weigh 0.0005 each); three points average the offsets too coarsely,
# they change steeply within a few degrees of elevation
_NODES, _WEIGHTS = (a[1:-1] for a in np.polynomial.hermite_e.hermegauss(7))
_WEIGHTS = _WEIGHTS / _WEIGHTS.sum()


@dataclass(frozen=True)
class BottleModel:
    """A surface of revolution of ``diameter`` and ``height`` (m) whose ``profile`` is a flat
    sequence of (radius / (diameter / 2), height / height) pairs from the bottom up (first
    height 0, last 1, strictly rising)."""

    diameter: float
    height: float
    profile: tuple[float, ...] = (1.0, 0.0, 1.0, 1.0)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.diameter) and math.isfinite(self.height)
                and self.diameter > 0.0 and self.height > 0.0):
            raise ConfigError(f'a bottle needs a positive diameter and height (m), got '
                              f'{self.diameter}, {self.height}')
        p = self.profile
        if len(p) < 4 or len(p) % 2:
            raise ConfigError(f'a bottle profile is pairs (radius fraction, height fraction), at '
                              f'least 2 pairs; got {list(p)}')
        r, z = np.array(p[0::2], float), np.array(p[1::2], float)
        if not (np.all(np.isfinite(p)) and np.all(r > 0.0) and z[0] == 0.0 and z[-1] == 1.0
                and np.all(np.diff(z) > 0.0)):
            raise ConfigError(f'a bottle profile needs radius fractions > 0 and height fractions '
                              f'rising from 0 to 1, got {list(p)}')

    @property
    def rings(self) -> Array:
        """(n, 2): radius (m) and height above the bottom (m) of each profile ring."""
        p = np.array(self.profile, float).reshape(-1, 2)
        return np.column_stack([0.5 * self.diameter * p[:, 0], self.height * p[:, 1]])

    def rim_points(self, centre: Array, axes: Array, points: int) -> Array:
        """3D points (K, n rings, ``points``, 3) of each profile ring's rim circle with the
        reference point at ``centre`` (3,) and the axis along each of ``axes`` (K, 3) (unit,
        bottom to top), in the frame of ``centre``."""
        axes = np.asarray(axes, float)
        ref = np.where(np.abs(axes[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
        e1 = _cross(axes, ref)
        e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
        e2 = _cross(axes, e1)
        # every rim point is height a + r cos e1 + r sin e2: one product for all candidates
        coefficients = self._rim_coefficients(points)  # (n P, 3)
        basis = np.stack([axes, e1, e2], axis=1)  # (K, 3, 3)
        rim = coefficients @ basis  # (K, n P, 3)
        return (rim + np.asarray(centre, float)).reshape(len(axes), -1, points, 3)

    @functools.lru_cache(maxsize=4)  # noqa: B019 (a frozen dataclass, hashable, lives long)
    def _rim_coefficients(self, points: int) -> Array:
        """(n rings x ``points``, 3): height above the reference point, r cos, r sin."""
        cos, sin = _circle(points)
        rings = self.rings
        heights = rings[:, 1] - self.reference_fraction * self.height
        return np.stack([np.broadcast_to(heights[:, None], (len(rings), points)),
                         rings[:, :1] * cos, rings[:, :1] * sin], axis=-1).reshape(-1, 3)

    @property
    def reference_fraction(self) -> float:
        """Height fraction of the reference point: int z r dz / int r dz (side silhouette
        centroid) of the piecewise linear profile."""
        p = np.array(self.profile, float).reshape(-1, 2)
        r0, r1 = p[:-1, 0], p[1:, 0]
        z0, z1 = p[:-1, 1], p[1:, 1]
        dz = z1 - z0
        area = 0.5 * (r0 + r1) * dz
        moment = dz * (r0 * (2.0 * z0 + z1) + r1 * (z0 + 2.0 * z1)) / 6.0
        return float(moment.sum() / area.sum())


class BottlePrior:
    """Predicts the silhouette centroids of a :class:`BottleModel` in a rectified rig and
    corrects triangulated centroids with them."""

    def __init__(self, model: BottleModel, rig: StereoRig, elevation_std_deg: float = 8.0
                 ) -> None:
        if not (math.isfinite(elevation_std_deg) and elevation_std_deg >= 0.0):
            raise ConfigError(f'elevation_std_deg must be >= 0, got {elevation_std_deg}')
        self.model = model
        self.rig = rig
        self.elevation_std = math.radians(elevation_std_deg)

    def reset(self) -> None:
        """No state between frames (for the tracker's reset)."""

    # -- prediction ------------------------------------------------------------------------------
    def rim_pixels(self, centre: Array, axes: Array) -> Array:
        """Rectified pixels (2 views, K, n rings, P, 2) of the profile rings' rim circles for
        each candidate unit axis (K, 3) (bottom to top, left rectified frame)."""
        return self.rig.rectified_pixels(self.model.rim_points(centre, axes, _RIM_POINTS))

    def offsets(self, centre: Array, axes: Array) -> Array:
        """Per view (left, right) and candidate unit axis (K, 3) (bottom to top, left rectified
        frame): silhouette centroid minus projected reference point (2, K, 2), rectified px."""
        left = self.rig.left
        fx, fy, cx, cy = left.fx, left.fy, left.cx, left.cy
        uv = self.rim_pixels(centre, axes)  # (2, K, n, P, 2)
        shifts = np.array([0.0, self.rig.baseline])
        projected = np.column_stack([fx * (centre[0] - shifts) / centre[2] + cx,
                                     np.full(2, fy * centre[1] / centre[2] + cy)])
        rim = _shoelace(uv)  # (2, K, n, 3)
        # each frustum's silhouette is the convex hull of its two rims
        pairs = np.concatenate([uv[:, :, :-1], uv[:, :, 1:]], axis=3).astype(np.float32)
        flat = pairs.reshape(-1, pairs.shape[3], 2)
        hulls = [cv2.convexHull(p)[:, 0] for p in flat]
        counts = np.array([len(h) for h in hulls])
        vertices = np.concatenate(hulls).astype(float)
        starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
        following = np.arange(len(vertices)) + 1
        following[np.cumsum(counts) - 1] = starts  # close each polygon
        x, y = vertices[:, 0], vertices[:, 1]
        xn, yn = x[following], y[following]
        cross = x * yn - xn * y
        moments = np.stack([np.add.reduceat(cross, starts) / 2.0,
                            np.add.reduceat((x + xn) * cross, starts) / 6.0,
                            np.add.reduceat((y + yn) * cross, starts) / 6.0], axis=-1)
        moments *= np.where(moments[:, :1] < 0.0, -1.0, 1.0)
        hull = moments.reshape(*pairs.shape[:3], 3)
        # the inner rims lie in two hulls each
        total = hull.sum(axis=2) - rim[:, :, 1:-1].sum(axis=2)
        out = total[..., 1:] / np.maximum(total[..., :1], 1e-9) - projected[:, None]
        return out

    def averaged_offsets(self, centre: Array, axis: Array, elevation_std: float | None = None
                         ) -> Array:
        """The offsets (2, 2) averaged over the axis' elevation towards the camera (Gaussian,
        ``elevation_std`` rad, by default the prior's) about ``axis``."""
        std = self.elevation_std if elevation_std is None else elevation_std
        if std == 0.0:
            return self.offsets(centre, axis[None])[:, 0]
        sight = centre / np.linalg.norm(centre)
        across = axis - float(axis @ sight) * sight
        norm = float(np.linalg.norm(across))
        if norm < 1e-6:  # seen end-on: no elevation to average over
            return self.offsets(centre, axis[None])[:, 0]
        across /= norm
        elevation = math.atan2(float(axis @ sight), float(axis @ across))
        phi = np.clip(elevation + std * _NODES, -MAX_ELEVATION, MAX_ELEVATION)
        axes = np.cos(phi)[:, None] * across + np.sin(phi)[:, None] * sight
        return np.einsum('k,vkc->vc', _WEIGHTS, self.offsets(centre, axes))

    # -- correction ------------------------------------------------------------------------------
    def correct(self, centroid_left: Array, centroid_right: Array, axis: Array, centre: Array,
                iterations: int = 1, elevation_std: float | None = None) -> Array:
        """The reference point (3,) in the left rectified frame from the observed rectified
        centroids (2,) of both views, the measured unit ``axis`` (3,) pointing from the bottom
        to the top, and the plain triangulation ``centre`` (3,). An axis within 50 deg of the
        line of sight (elevation > ``MAX_ELEVATION``) leaves ``centre`` as it is."""
        sight = centre / np.linalg.norm(centre)
        if abs(float(axis @ sight)) > math.sin(MAX_ELEVATION):
            return centre
        uv_left = np.asarray(centroid_left, float)
        uv_right = np.asarray(centroid_right, float)
        for _ in range(iterations):
            bias = self.averaged_offsets(centre, axis, elevation_std)
            centre = self.rig.points_from_rectified(uv_left - bias[0], uv_right - bias[1])[0]
        return centre


def _shoelace(polygons: Array) -> Array:
    """Area and first moments (m00, m10, m01) (..., 3) of simple polygons (..., P, 2), whatever
    their orientation (shoelace / Green's theorem)."""
    x, y = polygons[..., 0], polygons[..., 1]
    xn = np.concatenate([x[..., 1:], x[..., :1]], axis=-1)
    yn = np.concatenate([y[..., 1:], y[..., :1]], axis=-1)
    cross = x * yn - xn * y
    out = np.stack([cross.sum(-1) / 2.0, ((x + xn) * cross).sum(-1) / 6.0,
                    ((y + yn) * cross).sum(-1) / 6.0], axis=-1)
    return out * np.where(out[..., :1] < 0.0, -1.0, 1.0)


@functools.lru_cache(maxsize=4)
def _circle(points: int) -> tuple[Array, Array]:
    """Cosines and sines of ``points`` angles evenly around a circle."""
    angles = np.linspace(0.0, 2.0 * math.pi, points, endpoint=False)
    return np.cos(angles), np.sin(angles)


def _cross(a: Array, b: Array) -> Array:
    """Row-wise cross products (K, 3) (numpy's cross is slow on small arrays)."""
    return np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                     a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=1)
