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
from typing import NamedTuple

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


def _triangle_tables(triangles: NDArray[np.int64], vertices: int) -> Array:
    """(V, 3T) matrix taking per-vertex values to, per triangle (T, 3) ``(p0, p1, p2)``, the sum
    ``p0 + p1 + p2`` (columns 0..T-1) and the edge differences ``p1 - p0`` (T..2T-1) and
    ``p2 - p0`` (2T..3T-1), so that one matrix product gives them for every view, yaw and
    per-vertex quantity (a difference of two entries is exact, as when subtracted directly)."""
    count = len(triangles)
    table = np.zeros((vertices, 3 * count))
    t = np.arange(count)
    for k in range(3):
        table[triangles[:, k], t] += 1.0
    table[triangles[:, 1], count + t] = 1.0
    table[triangles[:, 0], count + t] = -1.0
    table[triangles[:, 2], 2 * count + t] = 1.0
    table[triangles[:, 0], 2 * count + t] = -1.0
    return table


class SilhouetteMoments(NamedTuple):
    """Predicted silhouettes per view (left, right) and candidate yaw, each (2, K): area (px^2),
    centroid ``u``, ``v`` and covariance entries ``uu``, ``uv``, ``vv`` (rectified px, px^2);
    ``projected`` (2, 2): the projected centre in each view."""

    area: Array
    u: Array
    v: Array
    uu: Array
    uv: Array
    vv: Array
    projected: Array


# per view (left, right), the rows of the weighted triangle sums (see ShapePrior._moments) that
# hold sum u, sum v, sum u^2, sum v^2, sum u v over the triangles' vertices ...
_LINEAR_ROWS = np.array([[0, 2, 3, 5, 6], [1, 2, 4, 5, 7]])
# ... and (sum u)^2, (sum v)^2, (sum u)(sum v)
_SQUARED_ROWS = np.array([[8, 10, 11], [9, 10, 12]])
_VIEWS = np.arange(2)[:, None]


class ShapePrior:
    """Predicts silhouette moments of a :class:`ShapeModel` in a rectified rig and corrects
    triangulated centroids with them."""

    def __init__(self, model: ShapeModel, rig: StereoRig, yaw_step_deg: float = 6.0) -> None:
        self.model = model
        self.rig = rig
        fx, fy, cx, cy = rig.left.fx, rig.left.fy, rig.left.cx, rig.left.cy
        self._fx, self._fy, self._cx, self._cy = fx, fy, cx, cy
        self._baseline = rig.baseline
        # (X, Y, Z) in the left rectified frame -> (u_left Z, u_right Z + fx B, v Z, Z)
        self._camera = np.array([[fx, fx, 0.0, 0.0], [0.0, 0.0, fy, 0.0], [cx, cx, cy, 1.0]])
        section = model.section()
        h = 0.5 * model.size[2]
        self._local = np.vstack([np.column_stack([section, np.full(len(section), -h)]),
                                 np.column_stack([section, np.full(len(section), h)])])
        self._triangles = _prism_triangles(len(section))
        self._tables = _triangle_tables(self._triangles, len(self._local))
        period = model.yaw_period
        if period > 0.0:
            count = max(round(math.degrees(period) / yaw_step_deg), 1)
            self._yaws = np.arange(count) * (period / count)
            step = period / count
            self._fine = np.linspace(-step, step, 13)  # 1 deg for a 6 deg coarse step
        else:
            self._yaws = np.zeros(1)
            self._fine = np.zeros(1)
        # the vertices (3, V), and turned by each candidate yaw of the two searches (3, K V)
        self._vertices = np.ascontiguousarray(self._local.T)
        self._coarse_vertices = self._turned_vertices(self._yaws)
        self._fine_vertices = self._turned_vertices(self._fine)
        # fine search only around the previous yaw for this many fits between full searches
        # (faster; 0 = always search the whole period, which the measured figures use)
        self.full_search_every = 0
        self._previous_yaw: float | None = None
        self._since_full_search = 0

    def reset(self) -> None:
        """Forget the yaw of the previous frame (the next fit searches the whole period)."""
        self._previous_yaw = None

    # -- prediction ------------------------------------------------------------------------------
    @staticmethod
    def _basis(up: Array) -> Array:
        """(3, 3) rows x0, y0, z: the object frame at yaw 0 with local z = ``up`` (left
        rectified frame)."""
        ux, uy, uz = (float(a) for a in up)
        norm = math.sqrt(ux * ux + uy * uy + uz * uz)
        z0, z1, z2 = ux / norm, uy / norm, uz / norm
        # x0: the reference axis (world x, or z when up is near x) minus its part along up
        if abs(z0) < 0.9:
            x = (1.0 - z0 * z0, -z0 * z1, -z0 * z2)
        else:
            x = (-z2 * z0, -z2 * z1, 1.0 - z2 * z2)
        norm = math.sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
        x0, x1, x2 = x[0] / norm, x[1] / norm, x[2] / norm
        return np.array([[x0, x1, x2],
                         [z1 * x2 - z2 * x1, z2 * x0 - z0 * x2, z0 * x1 - z1 * x0],
                         [z0, z1, z2]])

    def _rotations(self, up: Array, yaws: Array) -> Array:
        """Object -> left rectified rotations (K, 3, 3) with local z = ``up``."""
        x0, y0, z = self._basis(up)
        c, s = np.cos(yaws)[:, None], np.sin(yaws)[:, None]
        R = np.empty((len(yaws), 3, 3))
        R[:, :, 0] = c * x0 + s * y0
        R[:, :, 1] = c * y0 - s * x0
        R[:, :, 2] = z
        return R

    def _turned_vertices(self, yaws: Array) -> Array:
        """(3, K V): the object-frame vertices turned about z by each of ``yaws`` (K)."""
        c, s = np.cos(yaws)[:, None], np.sin(yaws)[:, None]
        x, y, z = self._local.T
        return np.stack([c * x - s * y, s * x + c * y, np.broadcast_to(z, c.shape[:1] + z.shape)]
                        ).reshape(3, -1)

    @staticmethod
    def _turned(projection: Array, yaw: float) -> Array:
        """``projection`` (3, 4) of the object frame turned by ``yaw`` about its z."""
        c, s = math.cos(yaw), math.sin(yaw)
        return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]) @ projection

    def predict(self, centre: Array, up: Array, yaws: Array) -> tuple[Array, Array, Array]:
        """Per view (left, right) and candidate yaw: silhouette centroid (2, K, 2) and
        covariance (2, K, 2, 2) in rectified pixels, and the projected centre (2, 2)."""
        yaws = np.asarray(yaws, float)
        m = self._moments(centre, self._basis(up) @ self._camera, self._turned_vertices(yaws))
        cov = np.empty((*m.area.shape, 2, 2))
        cov[..., 0, 0], cov[..., 1, 1] = m.uu, m.vv
        cov[..., 0, 1] = cov[..., 1, 0] = m.uv
        return np.stack([m.u, m.v], axis=-1), cov, m.projected

    def _moments(self, centre: Array, projection: Array, vertices: Array) -> SilhouetteMoments:
        """Silhouette moments of the solid at ``centre`` whose object frame is mapped into
        the cameras by ``projection`` (3, 4) (object axes -> ``self._camera`` columns), for the
        K turned vertex sets ``vertices`` (3, K V)."""
        n = len(self._triangles)
        count = len(self._local)
        k = vertices.shape[1] // count
        c0, c1, c2 = (float(a) for a in centre)
        fx, fy, cx, cy, b = self._fx, self._fy, self._cx, self._cy, self._baseline
        # homogeneous image coordinates, then pixels (u_left, u_right, v) of every vertex
        offset = centre @ self._camera
        offset[1] -= fx * b
        image = projection.T @ vertices + offset[:, None]  # (4, K V)
        uv = image[:3] / np.maximum(image[3], 1e-6)
        # per triangle, view and yaw: sums of the coordinates, of their squares and products
        # over the triangle's vertices, and edge vectors (one matrix product for all)
        # rows u_l, u_r, v, u_l^2, u_r^2, v^2, u_l v, u_r v (the products the moments use)
        per_vertex = np.concatenate([uv, uv * uv, uv[:2] * uv[2]])
        sums = (per_vertex.reshape(8 * k, count) @ self._tables).reshape(8, k, 3 * n)
        first, edge1, edge2 = sums[..., :n], sums[:3, :, n:2 * n], sums[:3, :, 2 * n:]
        # front-facing area of each triangle in each view (2, K, T) by the shoelace formula; a
        # triangle counter-clockwise about its outward normal faces the camera when its image
        # is clockwise (negative signed area). The front faces of a convex solid tile its
        # silhouette without overlap.
        w = np.maximum(0.5 * (edge2[:2] * edge1[2] - edge1[:2] * edge2[2]), 0.0)
        # a triangle's first moments are area * sum / 3, its second ones area * (sum of
        # squares + sum^2) / 12 (for u v: sum of products + sum_u sum_v)
        sum_uv = first[:3]
        squares = np.concatenate([sum_uv * sum_uv, sum_uv[:2] * sum_uv[2]])
        weighted = np.matmul(np.concatenate([first, squares]).transpose(1, 0, 2),
                             w.transpose(1, 2, 0))  # (K, 13, 2): sum over the triangles
        moments = weighted[:, _LINEAR_ROWS, _VIEWS].transpose(1, 2, 0)  # (2, 5, K)
        moments[:, 2:] += weighted[:, _SQUARED_ROWS, _VIEWS].transpose(1, 2, 0)
        area = np.maximum(w.sum(-1), 1e-9)
        mu = moments[:, 0] / (3.0 * area)
        mv = moments[:, 1] / (3.0 * area)
        second = moments[:, 2:] / (12.0 * area)[:, None]
        projected = np.array([[fx * c0 / c2 + cx, fy * c1 / c2 + cy],
                              [fx * (c0 - b) / c2 + cx, fy * c1 / c2 + cy]])
        return SilhouetteMoments(area, mu, mv, second[:, 0] - mu * mu, second[:, 2] - mu * mv,
                                 second[:, 1] - mv * mv, projected)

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
        return self._fit(centre, self._basis(up) @ self._camera, cov_left, cov_right, areas)

    def _fit(self, centre: Array, projection: Array, cov_left: Array, cov_right: Array,
             areas: tuple[float, float] | None) -> tuple[float, Array]:
        observed = np.array([[cov_left[0, 0], cov_left[0, 1], cov_left[1, 1]],
                             [cov_right[0, 0], cov_right[0, 1], cov_right[1, 1]]], float)
        o_uu, o_uv, o_vv = observed[:, 0:1], observed[:, 1:2], observed[:, 2:3]  # (2, 1)
        scale = o_uu + o_vv
        observed_area = None if areas is None else np.array(areas, float)[:, None]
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
            if k == 0:
                yaws, m = grid, self._moments(centre, projection, self._coarse_vertices)
            else:
                yaws = best + grid
                m = self._moments(centre, self._turned(projection, best), self._fine_vertices)
            uu, uv, vv = m.uu, m.uv, m.vv
            if observed_area is not None:
                uu, uv, vv = _dilated_parts(uu, uv, vv, m.area, observed_area)
            # a threshold or blur dilates the observed mask: compare the anisotropic parts
            cost = (((uu - o_uu - (vv - o_vv)) / scale) ** 2
                    + 4.0 * ((uv - o_uv) / scale) ** 2).sum(0)
            i = int(np.argmin(cost))
            best = float(yaws[i])
        offsets = np.stack([m.u, m.v], axis=-1) - m.projected[:, None]  # (2, K, 2)
        if 0 < i < len(yaws) - 1:
            # the minimum of the parabola through three costs; offsets interpolated to it
            left, centre_cost, right = float(cost[i - 1]), float(cost[i]), float(cost[i + 1])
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
        ul, vl = (float(a) for a in centroid_left)
        ur, vr = (float(a) for a in centroid_right)
        projection = self._basis(up) @ self._camera
        centre = self._triangulate(ul, vl, ur, vr)
        yaw, bias = self._fit(centre, projection, cov_left, cov_right, areas)
        for k in range(iterations):
            if k > 0:
                m = self._moments(centre, self._turned(projection, yaw), self._vertices)
                bias = np.stack([m.u[:, 0], m.v[:, 0]], axis=-1) - m.projected
            previous = centre
            (bl_u, bl_v), (br_u, br_v) = bias.tolist()
            centre = self._triangulate(ul - bl_u, vl - bl_v, ur - br_u, vr - br_v)
            if math.dist(centre, previous) < settle_m:
                break
        return centre

    def _triangulate(self, ul: float, vl: float, ur: float, vr: float) -> Array:
        """``StereoRig.points_from_rectified`` of one pair of rectified pixels, in plain floats
        (the same operations in the same order; NaN for a disparity <= 0)."""
        d = ul - ur
        if not d > 0.0:
            return np.full(3, math.nan)
        Z = self._fx * self._baseline / d
        v = 0.5 * (vl + vr)
        return np.array([(ul - self._cx) * Z / self._fx, (v - self._cy) * Z / self._fy, Z])


def _dilated_parts(a: Array, b: Array, c: Array, area: Array, observed_area: Array
                   ) -> tuple[Array, Array, Array]:
    """Covariance entries uu ``a``, uv ``b``, vv ``c`` of silhouettes of ``area`` grown all
    round until they have ``observed_area``: + delta * cov^(1/2), delta = area growth /
    perimeter (of the ellipse of the same second moments)."""
    det = np.maximum(a * c - b * b, 1e-12)
    root_det = np.sqrt(det)
    norm = np.sqrt(np.maximum(a + c + 2.0 * root_det, 1e-12))
    # semi-axes A, B = 2 sqrt(lambda); perimeter about 2 pi sqrt((A^2 + B^2) / 2)
    perimeter = 2.0 * math.pi * np.sqrt(2.0 * (a + c))
    delta = (observed_area - area) / perimeter
    return (a + delta * (a + root_det) / norm, b + delta * b / norm,
            c + delta * (c + root_det) / norm)


def _dilated(cov: Array, area: Array, observed_area: Array) -> Array:
    """Covariances (..., 2, 2) of silhouettes of ``area`` grown all round until they have
    ``observed_area`` (:func:`_dilated_parts`)."""
    a, b, c = _dilated_parts(cov[..., 0, 0], cov[..., 0, 1], cov[..., 1, 1], area,
                             observed_area)
    out = np.empty_like(cov)
    out[..., 0, 0], out[..., 1, 1] = a, c
    out[..., 0, 1] = out[..., 1, 0] = b
    return out
