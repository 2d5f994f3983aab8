"""Shape prior: correct a triangulated silhouette centroid to the centre of a known solid.

The centroid of an object's silhouette is not the image of one fixed 3D point: under perspective
the nearer faces look larger, and the two cameras (0.1 m apart) see different side faces of a
box, so the left and right centroids are offset from the projected centre by different amounts
(0.1-0.8 px of disparity, 2-15 mm of depth at 1 m). When the tracker is told the solid (a
``box`` or ``cylinder`` of size x, y, z metres standing along world z), this module predicts
the silhouette of that solid analytically at the estimated centre: the silhouette of a convex
polyhedron is the union of its front-facing faces, so its area, centroid and second moments are
sums of triangle moments (shoelace formulas). The box's yaw about the vertical is the one whose
predicted silhouette covariances best match the observed ones in both views. The predicted
offset ``centroid - projected centre`` of each view is then subtracted from the observed
centroids and the pair is triangulated again (two iterations). No ROS, numpy only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ts_tracker.camera_model import StereoRig
from ts_tracker.errors import ConfigError

Array = NDArray[np.float64]

SHAPES = ('none', 'box', 'cylinder')
_CYLINDER_SIDES = 24


@dataclass(frozen=True)
class ShapeModel:
    """A solid standing along world z: ``shape`` box or cylinder, ``size`` (x, y, z) m (a
    cylinder's diameter is ``size[0]``)."""

    shape: str
    size: tuple[float, float, float]

    def __post_init__(self) -> None:
        if self.shape not in SHAPES[1:]:
            raise ConfigError(f'shape must be one of {(*SHAPES, "bottle")}, got {self.shape!r}')
        if len(self.size) != 3 or not all(math.isfinite(s) and s > 0.0 for s in self.size):
            raise ConfigError(f'a {self.shape} needs 3 positive sizes (m), got {self.size}')

    @property
    def yaw_period(self) -> float:
        """Yaw (rad) after which the solid looks the same (0 = rotationally symmetric)."""
        if self.shape == 'cylinder':
            return 0.0
        return 0.5 * math.pi if abs(self.size[0] - self.size[1]) < 1e-9 else math.pi

    def section(self) -> Array:
        """Counter-clockwise horizontal cross-section (n, 2) in the object frame."""
        if self.shape == 'box':
            hx, hy = 0.5 * self.size[0], 0.5 * self.size[1]
            return np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
        angles = np.linspace(0.0, 2.0 * math.pi, _CYLINDER_SIDES, endpoint=False)
        # a polygon of the same area as the circle
        r = 0.5 * self.size[0] * math.sqrt(
            2.0 * math.pi / (_CYLINDER_SIDES * math.sin(2.0 * math.pi / _CYLINDER_SIDES)))
        return r * np.column_stack([np.cos(angles), np.sin(angles)])


def _prism_triangles(n: int) -> NDArray[np.int64]:
    """Vertex indices (T, 3) of the triangles of a prism whose vertices are the bottom ring
    (0..n-1) and the top ring (n..2n-1) of a counter-clockwise section: the caps as fans, each
    side as two triangles; every triangle counter-clockwise about its outward normal."""
    triangles = []
    for k in range(1, n - 1):
        triangles += [[0, k + 1, k], [n, n + k, n + k + 1]]
    for i in range(n):
        j = (i + 1) % n
        triangles += [[i, j, n + j], [i, n + j, n + i]]
    return np.array(triangles)


class ShapePrior:
    """Predicts silhouette moments of a :class:`ShapeModel` in a rectified rig and corrects
    triangulated centroids with them."""

    def __init__(self, model: ShapeModel, rig: StereoRig, yaw_step_deg: float = 6.0) -> None:
        self.model = model
        self.rig = rig
        section = model.section()
        h = 0.5 * model.size[2]
        self._local = np.vstack([np.column_stack([section, np.full(len(section), -h)]),
                                 np.column_stack([section, np.full(len(section), h)])])
        self._triangles = _prism_triangles(len(section))
        period = model.yaw_period
        if period > 0.0:
            count = max(round(math.degrees(period) / yaw_step_deg), 1)
            self._yaws = np.arange(count) * (period / count)
            step = period / count
            self._fine = np.linspace(-step, step, 13)  # 1 deg for a 6 deg coarse step
        else:
            self._yaws = np.zeros(1)
            self._fine = np.zeros(1)
        # fine search only around the previous yaw for this many fits between full searches
        # (faster; 0 = always search the whole period, which the measured figures use)
        self.full_search_every = 0
        self._previous_yaw: float | None = None
        self._since_full_search = 0

    def reset(self) -> None:
        """Forget the yaw of the previous frame (the next fit searches the whole period)."""
        self._previous_yaw = None

    # -- prediction ------------------------------------------------------------------------------
    def _rotations(self, up: Array, yaws: Array) -> Array:
        """Object -> left rectified rotations (K, 3, 3) with local z = ``up``."""
        z = up / math.sqrt(float(up @ up))
        ref = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
        x0 = ref - float(ref @ z) * z
        x0 /= math.sqrt(float(x0 @ x0))
        y0 = np.array([z[1] * x0[2] - z[2] * x0[1], z[2] * x0[0] - z[0] * x0[2],
                       z[0] * x0[1] - z[1] * x0[0]])
        c, s = np.cos(yaws)[:, None], np.sin(yaws)[:, None]
        R = np.empty((len(yaws), 3, 3))
        R[:, :, 0] = c * x0 + s * y0
        R[:, :, 1] = c * y0 - s * x0
        R[:, :, 2] = z
        return R

    def predict(self, centre: Array, up: Array, yaws: Array) -> tuple[Array, Array, Array]:
        """Per view (left, right) and candidate yaw: silhouette centroid (2, K, 2) and
        covariance (2, K, 2, 2) in rectified pixels, and the projected centre (2, 2)."""
        c, cov, projected, _ = self._predict(centre, up, yaws)
        return c, cov, projected

    def _predict(self, centre: Array, up: Array, yaws: Array
                 ) -> tuple[Array, Array, Array, Array]:
        """:meth:`predict` and the silhouette areas (2, K) (px^2)."""
        R = self._rotations(up, yaws)  # (K, 3, 3)
        points = self._local @ R.transpose(0, 2, 1) + centre  # (K, V, 3)
        left = self.rig.left
        fx, fy, cx, cy = left.fx, left.fy, left.cx, left.cy
        offsets = np.array([[0.0, 0.0, 0.0], [self.rig.baseline, 0.0, 0.0]])
        p = points[None] - offsets[:, None, None, :]  # (2, K, V, 3)
        z = np.maximum(p[..., 2], 1e-6)
        x = (fx * p[..., 0] / z + cx)[..., self._triangles]  # (2, K, T, 3)
        y = (fy * p[..., 1] / z + cy)[..., self._triangles]
        # signed triangle moments (shoelace); a triangle counter-clockwise about its outward
        # normal faces the camera when its image is clockwise (negative area). The front faces
        # of a convex solid tile its silhouette without overlap.
        x0, x1, x2 = x[..., 0], x[..., 1], x[..., 2]
        y0, y1, y2 = y[..., 0], y[..., 1], y[..., 2]
        a = 0.5 * ((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0))
        w = np.where(a < 0.0, -a, 0.0)
        mx = (x0 + x1 + x2) / 3.0
        my = (y0 + y1 + y2) / 3.0
        sxx = (x0 * x0 + x1 * x1 + x2 * x2 + x0 * x1 + x1 * x2 + x2 * x0) / 6.0
        syy = (y0 * y0 + y1 * y1 + y2 * y2 + y0 * y1 + y1 * y2 + y2 * y0) / 6.0
        sxy = (2.0 * (x0 * y0 + x1 * y1 + x2 * y2) + x0 * y1 + x1 * y0 + x1 * y2 + x2 * y1
               + x0 * y2 + x2 * y0) / 12.0
        area = np.maximum(w.sum(-1), 1e-9)
        c = np.stack([(w * mx).sum(-1), (w * my).sum(-1)], axis=-1) / area[..., None]
        cov = np.empty((*area.shape, 2, 2))
        cov[..., 0, 0] = (w * sxx).sum(-1) / area - c[..., 0] ** 2
        cov[..., 1, 1] = (w * syy).sum(-1) / area - c[..., 1] ** 2
        cov[..., 0, 1] = cov[..., 1, 0] = (w * sxy).sum(-1) / area - c[..., 0] * c[..., 1]
        q = centre - offsets
        projected = np.column_stack([fx * q[:, 0] / q[:, 2] + cx, fy * q[:, 1] / q[:, 2] + cy])
        return c, cov, projected, area

    # -- correction ------------------------------------------------------------------------------
    def fit(self, centre: Array, up: Array, cov_left: Array, cov_right: Array,
            areas: tuple[float, float] | None = None) -> tuple[float, Array]:
        """The yaw whose predicted silhouette covariances match the observed ones best (a
        coarse search over the symmetry period, then a fine one around the best) and, for that
        yaw, each view's offset (2, 2) of the silhouette centroid from the projected centre.
        With ``full_search_every`` > 0, only the fine search around the previous frame's yaw runs
        between full searches (faster, but a yaw jump is then followed only at the next one).

        With the observed silhouette ``areas`` (left, right; px^2), the predicted covariances are
        first dilated by the observed growth of the silhouette: a segmentation or blur that
        grows a silhouette by delta px all round adds delta * cov^(1/2) to its covariance (exact
        for an ellipse), which is anisotropic for an elongated silhouette and would otherwise be
        read as a yaw; delta = (observed - predicted area) / perimeter."""
        observed = np.stack([cov_left, cov_right])[:, None]  # (2, 1, 2, 2)
        scale = np.trace(observed, axis1=-2, axis2=-1)
        best = 0.0
        searches: tuple[Array, ...] = (self._yaws, self._fine)
        if len(self._yaws) == 1:
            searches = (self._yaws,)
        elif self._previous_yaw is not None and self._since_full_search < self.full_search_every:
            best = self._previous_yaw
            searches = (self._yaws[:0], self._fine)
            self._since_full_search += 1
        else:
            self._since_full_search = 0
        for k, grid in enumerate(searches):
            if len(grid) == 0:
                continue
            yaws = grid if k == 0 else best + grid
            c, cov, projected, area = self._predict(centre, up, yaws)
            if areas is not None:
                cov = _dilated(cov, area, np.asarray(areas, float)[:, None])
            # a threshold or blur dilates the observed mask: compare the anisotropic parts
            d = cov - observed
            cost = (((d[..., 0, 0] - d[..., 1, 1]) / scale) ** 2
                    + 4.0 * (d[..., 0, 1] / scale) ** 2).sum(0)
            i = int(np.argmin(cost))
            best = float(yaws[i])
        offsets = c - projected[:, None]  # (2, K, 2)
        if 0 < i < len(yaws) - 1:
            # the minimum of the parabola through three costs; offsets interpolated to it
            left, centre_cost, right = cost[i - 1], cost[i], cost[i + 1]
            curvature = left - 2.0 * centre_cost + right
            shift = 0.5 * (left - right) / curvature if curvature > 0.0 else 0.0
            shift = min(max(shift, -0.5), 0.5)
            j = i + (1 if shift > 0.0 else -1)
            offset = offsets[:, i] + abs(shift) * (offsets[:, j] - offsets[:, i])
            best += shift * float(yaws[i + 1] - yaws[i])
        else:
            offset = offsets[:, i]
        self._previous_yaw = best
        return best, offset

    def correct(
        self, centroid_left: Array, centroid_right: Array, cov_left: Array, cov_right: Array,
        up: Array, iterations: int = 2, settle_m: float = 0.002,
        areas: tuple[float, float] | None = None,
    ) -> Array:
        """The solid's centre (3,) in the left rectified frame from the observed rectified
        centroids (2,) and covariances (2, 2) of both views; ``up`` (3,) is world z
        in the left rectified frame. The offsets are predicted at the plain triangulation (and
        up to ``iterations - 1`` more times at the corrected centre, while it moves more than
        ``settle_m``)."""
        uv_left = np.asarray(centroid_left, float)
        uv_right = np.asarray(centroid_right, float)
        centre = self.rig.points_from_rectified(uv_left, uv_right)[0]
        yaw, bias = self.fit(centre, up, cov_left, cov_right, areas)
        for k in range(iterations):
            if k > 0:
                c, _, projected = self.predict(centre, up, np.array([yaw]))
                bias = c[:, 0] - projected
            previous = centre
            centre = self.rig.points_from_rectified(uv_left - bias[0], uv_right - bias[1])[0]
            if float(np.linalg.norm(centre - previous)) < settle_m:
                break
        return centre


def _dilated(cov: Array, area: Array, observed_area: Array) -> Array:
    """Covariances (..., 2, 2) of silhouettes of ``area`` grown all round until they have
    ``observed_area``: + delta * cov^(1/2), delta = area growth / perimeter (of the ellipse of
    the same second moments)."""
    a, b, c = cov[..., 0, 0], cov[..., 0, 1], cov[..., 1, 1]
    det = np.maximum(a * c - b * b, 1e-12)
    root_det = np.sqrt(det)
    norm = np.sqrt(np.maximum(a + c + 2.0 * root_det, 1e-12))
    # semi-axes A, B = 2 sqrt(lambda); perimeter about 2 pi sqrt((A^2 + B^2) / 2)
    perimeter = 2.0 * math.pi * np.sqrt(2.0 * (a + c))
    delta = (observed_area - area) / perimeter
    out = cov.copy()
    out[..., 0, 0] += delta * (a + root_det) / norm
    out[..., 1, 1] += delta * (c + root_det) / norm
    out[..., 0, 1] += delta * b / norm
    out[..., 1, 0] = out[..., 0, 1]
    return out
