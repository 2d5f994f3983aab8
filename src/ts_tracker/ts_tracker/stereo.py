"""Stereo matching of blobs, triangulation and 3D principal axis (numpy only, no ROS).

Blobs of the same object in the two views are paired when their rectified centroids lie on the
same row (epipolar consistency), their disparity gives a depth inside the working range and their
areas and their widths along the rows agree (an object that another hides in part in one view
only is narrower there, and its centroid's disparity errs by up to half the hidden width). The
pair is triangulated from the rectified pixels of the centroids. The 3D principal
axis is the intersection of the two planes through each camera centre and its image principal
axis (the back-projected image lines); when those planes are almost the same (the axis lies in
an epipolar plane) the axis comes from triangulating the blob ends instead.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import cv2
import numpy as np
from numpy.typing import NDArray

from ts_tracker.bottle_prior import BottlePrior
from ts_tracker.camera_model import PinholeCamera, StereoRig
from ts_tracker.errors import ConfigError
from ts_tracker.segmentation import Blob
from ts_tracker.shape_prior import ShapePrior

if TYPE_CHECKING:  # bottle_ends rectifies with this module's rectify_points
    from ts_tracker.bottle_ends import BottleEnds

Array = NDArray[np.float64]


@dataclass(frozen=True)
class StereoConfig:
    """Epipolar tolerance (rectified pixels, plus ``epipolar_fraction`` of the blob's minor
    extent), working depth range (m), the largest left/right area ratio, the largest width
    ratio (of the blobs' boxes along the rows) of a pair that touches another object's blob (an
    object that another hides in part in one view only is narrower there, and its centroid's
    disparity errs by up to half the hidden width; alone, a thin box's two views differ by up
    to 1.27x), and the assumed pixel
    errors that weight the two axis cues: ``axis_line_px`` of the image axis line across its
    direction at the blob ends, ``axis_end_px`` of the blob ends along it. With
    ``right_search_window`` the right view is searched only where a blob can match one of the
    left view's (rows and disparities; faster, the same pairs). A bottle's axis within
    ``end_ellipse_max_deg`` of the epipolar plane gets its elevation from both views' bottom-end
    ellipses (:mod:`ts_tracker.bottle_ends`; 0: never), and with ``end_cap_face`` also from
    the bottom's cap face where a view sees it darker than the body; before any face has been
    seen, ``end_cap_min_contrast`` (luma levels, 0: no assumption) is the least a face in view
    is assumed darker (a scene lit from above: its object files set it). ``end_tip_px`` is the
    assumed error of the silhouette's tips (where its centre line leaves each end; 0: not
    used), ``end_tip_scale_std`` the prior of their common scale (relative std),
    ``end_tip_bias_px`` how far the matted edge lies outside the silhouette's; the tips'
    scale gives the bottle's depth, weighed against the centroids' disparity's, whose relative
    error is ``centroid_depth_std``. A bottle's axis farther from the epipolar plane gets its
    elevation refined by the tips alone, weighed against the two-cue elevation, whose error
    is that of the two back-projected planes' intersection: each view's image axis angle errs
    by ``end_tip_axis_std_deg`` (0: not refined there)."""

    epipolar_tolerance_px: float = 3.0
    epipolar_fraction: float = 0.25
    min_depth_m: float = 0.25
    max_depth_m: float = 4.0
    max_area_ratio: float = 2.0
    max_width_ratio: float = 1.25
    axis_line_px: float = 0.05
    axis_end_px: float = 0.15
    axis_elevation_std_deg: float = 8.0
    right_search_window: bool = True
    end_ellipse_max_deg: float = 30.0
    end_ellipse_elevation_std_deg: float = 4.0
    end_cap_face: bool = True
    end_cap_min_contrast: float = 0.0
    end_tip_px: float = 0.35
    end_tip_scale_std: float = 0.01
    end_tip_bias_px: float = 0.2
    centroid_depth_std: float = 0.01
    end_tip_axis_std_deg: float = 0.09

    def __post_init__(self) -> None:
        if self.epipolar_tolerance_px <= 0.0 or not (0.0 < self.min_depth_m < self.max_depth_m):
            raise ConfigError('need epipolar_tolerance_px > 0 and 0 < min_depth_m < max_depth_m')
        if not self.end_cap_min_contrast >= 0.0:
            raise ConfigError(f'end_cap_min_contrast must be >= 0, got {self.end_cap_min_contrast}')
        if not (self.end_tip_px >= 0.0 and self.end_tip_scale_std > 0.0
                and self.centroid_depth_std > 0.0 and math.isfinite(self.end_tip_bias_px)):
            raise ConfigError(f'need end_tip_px >= 0, end_tip_scale_std > 0, '
                              f'centroid_depth_std > 0 and a finite end_tip_bias_px, got '
                              f'{self.end_tip_px}, {self.end_tip_scale_std}, '
                              f'{self.centroid_depth_std}, {self.end_tip_bias_px}')
        if not self.end_tip_axis_std_deg >= 0.0:
            raise ConfigError(f'end_tip_axis_std_deg must be >= 0, got '
                              f'{self.end_tip_axis_std_deg}')
        if self.max_area_ratio < 1.0 or self.max_width_ratio < 1.0:
            raise ConfigError(f'max_area_ratio and max_width_ratio must be >= 1, got '
                              f'{self.max_area_ratio}, {self.max_width_ratio}')
        if not (self.axis_line_px > 0.0 and self.axis_end_px > 0.0):
            raise ConfigError(f'axis_line_px and axis_end_px must be > 0, got '
                              f'{self.axis_line_px}, {self.axis_end_px}')
        if not self.end_ellipse_elevation_std_deg >= 0.0:
            raise ConfigError(f'end_ellipse_elevation_std_deg must be >= 0, got '
                              f'{self.end_ellipse_elevation_std_deg}')
        if not 0.0 <= self.end_ellipse_max_deg <= 90.0:
            raise ConfigError(f'end_ellipse_max_deg must be in [0, 90], got '
                              f'{self.end_ellipse_max_deg}')
        if not self.axis_elevation_std_deg >= 0.0:
            raise ConfigError(f'axis_elevation_std_deg must be >= 0, got '
                              f'{self.axis_elevation_std_deg}')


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
    """A blob with its centroid (2,), unit principal direction (2,), two ends (2, 2) and
    covariance (2, 2) (through the local Jacobian of the rectification) in the rectified
    image."""

    blob: Blob
    centroid: Array
    direction: Array
    ends: Array
    covariance: Array


# a bar of length L has its ends at +-sqrt(3) standard deviations of its silhouette
_END_STDS = math.sqrt(3.0)
_JACOBIAN_STEP = 4.0  # px, for the local Jacobian of the rectification
_STEP_U = np.array([_JACOBIAN_STEP, 0.0])
_STEP_V = np.array([0.0, _JACOBIAN_STEP])


def rectify_blobs(camera: PinholeCamera, blobs: list[Blob]) -> list[RectifiedBlob]:
    """Rectify centroid, axis tip and ends of every blob of a view in one call. The ends are
    the moment ends, centroid -+ sqrt(3) major standard deviations along the principal axis:
    they come from every pixel of the silhouette (sub-pixel), unlike its extreme pixels."""
    if not blobs:
        return []
    raw = []
    for b in blobs:
        step = max(b.major_std, 1.0)
        half = _END_STDS * b.major_std
        raw.extend([b.centroid, b.centroid + step * b.axis,
                    b.centroid - half * b.axis, b.centroid + half * b.axis,
                    b.centroid + _STEP_U, b.centroid + _STEP_V])
    rect = rectify_points(camera, np.array(raw)).reshape(len(blobs), 6, 2)
    out = []
    for b, r in zip(blobs, rect, strict=True):
        d = r[1] - r[0]
        J = np.column_stack([r[4] - r[0], r[5] - r[0]]) / _JACOBIAN_STEP
        out.append(RectifiedBlob(b, r[0], d / max(float(np.linalg.norm(d)), 1e-12), r[2:4],
                                 J @ b.covariance @ J.T))
    return out


def _cross(a: Array, b: Array) -> Array:
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _ray(camera: PinholeCamera, uv_rect: Array) -> Array:
    return np.array([(uv_rect[0] - camera.cx) / camera.fx, (uv_rect[1] - camera.cy) / camera.fy,
                     1.0])


Box = tuple[int, int, int, int]


def _touches(box: Box, others: Sequence[Box], margin_px: int = 2) -> bool:
    """Whether ``box`` (u0, v0, width, height) comes within ``margin_px`` of one of ``others``
    (a matted edge reaches about 2 px beyond a blob's box)."""
    u, v, w, h = box
    return any(ou - margin_px < u + w and u - margin_px < ou + ow
               and ov - margin_px < v + h and v - margin_px < ov + oh
               for ou, ov, ow, oh in others)


class StereoMatcher:
    """Pairs and triangulates blobs of a rectified stereo rig."""

    def __init__(self, rig: StereoRig, config: StereoConfig) -> None:
        self.rig = rig
        self.config = config
        # the disparities (px) of the working depths
        self.disparity_range = (rig.left.fx * rig.baseline / config.max_depth_m,
                                rig.left.fx * rig.baseline / config.min_depth_m)

    def match(
        self, left: list[RectifiedBlob], right: list[RectifiedBlob], min_elongation: float,
        prior: ShapePrior | BottlePrior | None = None, up: Array | None = None,
        ends: BottleEnds | None = None,
        others: tuple[Sequence[Box], Sequence[Box]] = ((), ()),
    ) -> StereoMeasurement | None:
        """The most consistent left/right pair of one object's blobs, triangulated, or None.
        ``others``: the boxes (u0, v0, width, height) of the other objects' blobs in the left
        and the right view.

        With a shape ``prior`` (and ``up``, world z in the left rectified frame) the centre is
        the prior's correction of the centroid triangulation (see :mod:`ts_tracker.shape_prior`).
        A bottle prior corrects it with the measured axis (:mod:`ts_tracker.bottle_prior`); when
        the bottle is not elongated in both views the plain triangulation stands.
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
                widths = bl.bbox[2], br.bbox[2]
                if (dv > tolerance or ratio > self.config.max_area_ratio
                        or (max(widths) > self.config.max_width_ratio * max(min(widths), 1)
                            and (_touches(bl.bbox, others[0]) or _touches(br.bbox, others[1])))
                        or not (self.disparity_range[0] <= disparity <= self.disparity_range[1])):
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
        rl, rr = left[i], right[j]
        if isinstance(prior, ShapePrior) and up is not None:
            position = prior.correct(rl.centroid, rr.centroid, rl.covariance, rr.covariance, up,
                                     areas=(rl.blob.area, rr.blob.area))
        else:
            position = self.rig.points_from_rectified(rl.centroid, rr.centroid)[0]
        axis = self._axis(rl, rr, position) if elongated else None
        if isinstance(prior, BottlePrior) and axis is not None:
            upwards = self._towards_top(rl, rr, axis, position, prior.model.reference_fraction)
            elevation_std = None
            refined = None
            if ends is not None and self._near_epipolar_plane(upwards, position):
                refined = ends.refine(rl.blob, rr.blob, upwards, position)
                if refined is not None:
                    axis = refined.axis if float(refined.axis @ axis) >= 0.0 else -refined.axis
                    upwards = refined.axis
                    elevation_std = math.radians(self.config.end_ellipse_elevation_std_deg)
            elif ends is not None and self.config.end_tip_axis_std_deg > 0.0:
                tilted = ends.refine_with_tips(rl.blob, rr.blob, upwards, position,
                                               self._plane_elevation_std(rl, rr))
                if tilted is not None:
                    axis = tilted.axis if float(tilted.axis @ axis) >= 0.0 else -tilted.axis
                    upwards = tilted.axis
                    # the tips refine an elevation known to the planes' error (1-3 deg), over
                    # which the prior's offsets hardly change: taken at the refined axis, not
                    # averaged over the prior's wide default (on the twenty pour bags averaged
                    # over the planes' error the RMSE came out within 0.01 mm of this)
                    elevation_std = 0.0
            position = prior.correct(rl.centroid, rr.centroid, upwards, position,
                                     elevation_std=elevation_std)
            if refined is not None and refined.depth_m is not None:
                position = self._with_tip_depth(position, refined.depth_m,
                                                refined.depth_std)
        return StereoMeasurement(position, axis, dv, disparity)

    def _with_tip_depth(self, position: Array, depth_m: float, depth_std: float) -> Array:
        """``position`` (left rectified frame) moved along its ray from the left camera to the
        inverse-variance mean of its depth (relative error ``centroid_depth_std``: the
        centroids' disparity, 0.8-1.1 % on the pour bags' tipped bottle) and the tips' depth
        ``depth_m`` (relative error ``depth_std``); the ray keeps the left view's image of it."""
        w_tips = 1.0 / max(depth_std, 1e-9) ** 2
        w_centroids = 1.0 / self.config.centroid_depth_std ** 2
        depth = (w_tips * depth_m + w_centroids * float(position[2])) / (w_tips + w_centroids)
        return position * (depth / float(position[2]))

    def _plane_normals(self, rl: RectifiedBlob, rr: RectifiedBlob) -> tuple[Array, Array]:
        """Unit normals of the planes through each camera centre and its image axis line."""
        left, right = self.rig.left, self.rig.right
        n_left = _cross(_ray(left, rl.centroid), _ray(left, rl.centroid + rl.direction))
        n_right = _cross(_ray(right, rr.centroid), _ray(right, rr.centroid + rr.direction))
        return n_left / np.linalg.norm(n_left), n_right / np.linalg.norm(n_right)

    def _plane_elevation_std(self, rl: RectifiedBlob, rr: RectifiedBlob) -> float:
        """Standard deviation (rad) of the elevation of the axis that the two back-projected
        planes give: either plane turned by a view's image axis error (``end_tip_axis_std_deg``)
        moves their intersection within the other by that over the sine of their angle."""
        n_left, n_right = self._plane_normals(rl, rr)
        sine = float(np.linalg.norm(_cross(n_left, n_right)))
        return (math.sqrt(2.0) * math.radians(self.config.end_tip_axis_std_deg)
                / max(sine, 1e-3))

    def _near_epipolar_plane(self, axis: Array, centre: Array) -> bool:
        """Whether ``axis`` lies within ``end_ellipse_max_deg`` of the epipolar plane through
        ``centre`` (the plane of the baseline, rectified x, and the point)."""
        normal = np.array([0.0, -float(centre[2]), float(centre[1])])
        norm = float(np.linalg.norm(normal))
        if norm == 0.0:
            return False
        return (abs(float(axis @ normal)) / norm
                < math.sin(math.radians(self.config.end_ellipse_max_deg)))

    def _towards_top(self, rl: RectifiedBlob, rr: RectifiedBlob, axis: Array, centre: Array,
                     reference_fraction: float) -> Array:
        """``axis`` or ``-axis``, whichever points from the bottle's bottom to its top: the
        silhouette reaches further from its centroid towards the end that is farther from the
        reference point (the neck when the reference point lies below the middle)."""
        # how much further each silhouette reaches along +direction than along -direction,
        # both views counted along the left view's direction (a nearly horizontal blob's
        # canonical axis may point either way in the two views)
        reach_right = rr.blob.extent[0] + rr.blob.extent[1]
        if float(rr.direction @ rl.direction) < 0.0:
            reach_right = -reach_right
        reach = rl.blob.extent[0] + rl.blob.extent[1] + reach_right
        if reference_fraction > 0.5:
            reach = -reach
        tip = self.rig.left.project_rectified((centre + 0.05 * axis)[None])[0]
        along = float((tip - rl.centroid) @ rl.direction)
        return axis if along * reach >= 0.0 else -axis

    def _axis(self, rl: RectifiedBlob, rr: RectifiedBlob, centre: Array) -> Array | None:
        """3D principal axis (unit, left rectified frame) of a matched pair near ``centre``.

        Two cues, each weighted by its covariance (so the better conditioned one decides):
        the axis lies in both back-projected planes through each camera centre and its image
        axis line (n_left . v = 0, n_right . v = 0), and it is the difference v_e of the
        triangulated moment ends, whose depth is known much worse than its lateral position
        (depth error Z^2 / (f B) per pixel of disparity). With v the axis vector of the ends,
        minimise sum_views (n . v)^2 / s_n^2 + (v - v_e)^T C_e^-1 (v - v_e): a 3x3 linear
        system. When the axis lies in an epipolar plane the two planes coincide and only the
        ends' disparity difference gives the axis' tilt in depth.
        """
        n_left, n_right = self._plane_normals(rl, rr)
        ends = self._ends_vector(rl, rr)
        depth = float(centre[2])
        if ends is None or not np.isfinite(depth) or depth <= 0.0:
            return None
        f = self.rig.left.fx
        # the axis line displaced by axis_line_px at its two ends (in opposite directions)
        s_n2 = 2.0 * (depth * self.config.axis_line_px / f) ** 2
        # each end: lateral error from the mean of two views, depth from the disparity
        s_lateral2 = (depth * self.config.axis_end_px / f) ** 2
        s_depth2 = 4.0 * (depth * depth * self.config.axis_end_px / (f * self.rig.baseline)) ** 2
        r = centre / np.linalg.norm(centre)
        rr_t = np.outer(r, r)
        C_inv = (np.eye(3) - rr_t) / s_lateral2 + rr_t / s_depth2
        M = (np.outer(n_left, n_left) + np.outer(n_right, n_right)) / s_n2 + C_inv
        v = np.linalg.solve(M, C_inv @ ends)
        norm = float(np.linalg.norm(v))
        if not np.isfinite(norm) or norm == 0.0:
            return None
        axis = v / norm
        if axis[1] > 0.0:  # image-up (rectified -y) sign; the world sign is chosen later
            axis = -axis
        return axis

    def _ends_vector(self, rl: RectifiedBlob, rr: RectifiedBlob) -> Array | None:
        """Vector (3,) between the two triangulated moment ends, or None."""
        ends_l, ends_r = rl.ends, rr.ends
        if np.dot(ends_l[1] - ends_l[0], ends_r[1] - ends_r[0]) < 0.0:
            ends_r = ends_r[::-1]
        points = self.rig.points_from_rectified(ends_l, ends_r)
        d = points[1] - points[0]
        if not np.isfinite(d).all() or not d.any():
            return None
        return d
