"""The bottle's bottom-end ellipse in both views: the elevation of a bottle along the baseline.

A bottle lying along the baseline is degenerate for stereo: both views' image axis lines
back-project to nearly the same plane, and its tilt towards the cameras (its elevation) shows
only as the depth difference of its two ends, 0.19 px of disparity per degree for a 0.2 m bottle
at 1 m. That cue errs by several degrees, often with the elevation's sign flipped (more than half
of the tracker's errors above 3 deg on the pour bags; ``bench/bottle_budget.py``).

Another cue has the sign. The end of a silhouette is the outer half of the projected rim circle,
an ellipse whose semi-axis along the image axis is e = R |sin(elevation)| (R the rim's radius in
pixels), and the two views see the rim under elevations that differ by the angle the baseline
subtends at the bottle (about 5.7 deg at 1 m): e_left = R |sin(el + d/2)| against e_right =
R |sin(el - d/2)| gives el with its sign, without the disparity. Per view, the coverage
(``Blob.coverage``, the matted silhouette) is integrated along lines parallel to the image axis
from the centroid outwards: for a linearly matted edge that integral is where the line leaves the
silhouette, exactly; and those ends, at offsets t across the axis, are fitted with
s(t) = s_c + e sqrt(1 - (t / R)^2) + k t (k: the ellipse's skew under perspective). The bottom
end is used: its rim is the body's, the top one (the neck's) is a third as wide and was no use.
The elevation is then the one whose predicted bottom-end ellipses fit both views' e best,
weighted against the two-cue elevation (``bench/bottle_end_ellipses.py`` measured the cue: fitted
e within 0.5-0.7 px of the true one on the pour bags, JPEG 75).
No ROS, numpy and OpenCV only.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
from numpy.typing import NDArray

from ts_tracker.bottle_prior import BottleModel
from ts_tracker.camera_model import StereoRig
from ts_tracker.segmentation import Blob

Array = NDArray[np.float64]

# the lines across the end reach 0.8 R either side (nearer the rim's ends the body's sides meet
# it), 1 px apart; 4 samples per px along them
_ACROSS = 0.8
_STEP = 0.25
# the fit's rms residual (px) beyond which an end is not used (occluded, cut, merged)
_MAX_RESIDUAL_PX = 0.6
_ELEVATIONS = np.radians(np.arange(-40.0, 40.001, 0.2))


def end_bulge(coverage: NDArray, origin: tuple[int, int], start: Array, outward: Array,
              radius_px: float, reach_px: float) -> tuple[float, float, float] | None:
    """(s_c, e, rms residual) (px) of the silhouette end reached from ``start`` (raw pixel,
    inside the silhouette) along the unit image direction ``outward``: the ends of lines parallel
    to it, |t| <= 0.8 ``radius_px`` across, fitted with s_c + e sqrt(1 - (t / R)^2) + k t.
    ``coverage`` is the silhouette's coverage (float in [0, 1], or a 0/255 mask) whose first
    pixel is ``origin``; None when fewer than 5 lines fit."""
    if radius_px < 2.0:
        return None
    scale = 1.0 / 255.0 if coverage.dtype == np.uint8 else 1.0
    offsets = np.arange(-_ACROSS * radius_px, _ACROSS * radius_px + 1e-9, 1.0)
    if len(offsets) < 5:
        return None
    along = np.arange(0.5 * _STEP, reach_px, _STEP)  # midpoints: the sum is the integral
    normal = np.array([-outward[1], outward[0]])
    # every line's samples in one remap (rows: lines)
    u = start[0] - origin[0] + along[None, :] * outward[0] + offsets[:, None] * normal[0]
    v = start[1] - origin[1] + along[None, :] * outward[1] + offsets[:, None] * normal[1]
    samples = cv2.remap(np.ascontiguousarray(coverage, dtype=np.float32), u.astype(np.float32),
                        v.astype(np.float32), cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                        borderValue=0)
    ends = samples.sum(axis=1) * (_STEP * scale)
    basis = np.column_stack([np.ones_like(offsets),
                             np.sqrt(np.clip(1.0 - (offsets / radius_px) ** 2, 0.0, 1.0)),
                             offsets])
    coefficients, *_ = np.linalg.lstsq(basis, ends, rcond=None)
    residual = float(np.sqrt(np.mean((basis @ coefficients - ends) ** 2)))
    return float(coefficients[0]), float(coefficients[1]), residual


class BottleEnds:
    """Refines the elevation of a bottle's measured axis from both views' bottom-end ellipses."""

    def __init__(self, model: BottleModel, rig: StereoRig, bulge_px: float = 0.7,
                 elevation_std_deg: float = 20.0) -> None:
        self.model = model
        self.rig = rig
        self.bulge_px = bulge_px
        self.elevation_std = math.radians(elevation_std_deg)
        self._bottom_radius = float(model.rings[0, 0])
        self._below_reference = model.reference_fraction * model.height

    def refine(self, left: Blob, right: Blob, upwards: Array, centre: Array) -> Array | None:
        """The unit axis (3,) (bottom to top, left rectified frame) with the elevation that fits
        the bottom-end ellipses of the raw blobs ``left`` and ``right`` (with coverage) best, for
        the measured axis ``upwards`` and reference point ``centre``; None when an end does not
        fit (then the measured axis stands)."""
        if left.coverage is None or right.coverage is None:
            return None
        sight = centre / np.linalg.norm(centre)
        across = upwards - float(upwards @ sight) * sight
        norm = float(np.linalg.norm(across))
        if norm < 1e-6:
            return None
        across /= norm
        measured = math.atan2(float(upwards @ sight), float(upwards @ across))
        bottom = centre - self._below_reference * upwards
        eyes = (np.zeros(3), np.array([self.rig.baseline, 0.0, 0.0]))
        bulges = []
        for blob, camera, eye in ((left, self.rig.left, eyes[0]), (right, self.rig.right, eyes[1])):
            # the bottom end in the raw view: through the view's rectified frame and R
            point = (bottom - eye) @ camera.R  # rectified -> optical frame (R^T applied)
            if point[2] <= 0.0:
                return None
            bottom_raw = camera.project_raw(point[None])[0]
            offset = bottom_raw - blob.centroid
            outward = blob.axis if float(offset @ blob.axis) >= 0.0 else -blob.axis
            radius_px = self._bottom_radius * camera.fx / float(point[2])
            fit = end_bulge(blob.coverage, blob.coverage_origin, blob.centroid, outward,
                            radius_px, float(offset @ outward) + 3.0 * radius_px + 6.0)
            if fit is None or fit[2] > _MAX_RESIDUAL_PX:
                return None
            bulges.append((fit[1], eye))
        # Predicted bulges for every candidate elevation: the bottom point moves with it.
        axes = (np.cos(_ELEVATIONS)[:, None] * across + np.sin(_ELEVATIONS)[:, None] * sight)
        bottoms = centre - self._below_reference * axes
        cost = ((_ELEVATIONS - measured) / self.elevation_std) ** 2
        for e, eye in bulges:
            rays = bottoms - eye
            distance = np.linalg.norm(rays, axis=1)
            depth = rays[:, 2]
            predicted = (self._bottom_radius * self.rig.left.fx / depth
                         * np.abs(np.einsum('kc,kc->k', axes, rays)) / distance)
            cost = cost + ((e - predicted) / self.bulge_px) ** 2
        return axes[int(np.argmin(cost))]
