"""Pixel-wise silhouette fit of a bottle's pose to the soft membership images of both views.

An experiment for the tipped bottle's axis (issue 3, docs/tracker.md "Error budget"): the
moments of the silhouette change only to second order with the tilt in depth, and the
silhouette's ends alone give it to 2.6 deg per 0.5 px of end disparity. This module compares
the PREDICTED COVERAGE image of the bottle model with the OBSERVED soft membership image
(:func:`ts_tracker.segmentation.soft_membership`) pixel by pixel in a box around the blob in
both raw views, so the fit sees the end contours' shapes (the rim ellipses) and where each end
lies in both views directly.

Prediction: the bottle is a surface of revolution of a piecewise linear profile
(:class:`ts_tracker.bottle_prior.BottleModel`); each frustum between two profile rings is a
convex solid, its silhouette the convex hull of its two projected rim circles (``rim_points``
points each, projected through the camera's K and D into the raw image). The signed distance
of a pixel centre to the union of the hulls is the minimum over the hulls of the largest
outward edge distance (exact outside a convex polygon near its edges, and the union's outside
distance is the minimum). The pixel integrates a unit box and the optics blur the image with a
Gaussian of ``blur_px``, so the predicted coverage is Phi(-distance / sigma) with
sigma^2 = blur_px^2 + 1/12 (a locally straight edge). The soft membership is a steeper
function of the coverage (its saturation and value ramps), so the observation model is
membership = gain * Phi((shift - distance) / width) + offset, with gain and offset per view
(solved linearly at every evaluation) and the edge's shift and width shared by both views
(fitted with the pose; a shift that differed between the views would read as a tilt in depth).

Fit: Levenberg-Marquardt (``scipy.optimize.least_squares``; Jacobian by the chain rule through
each pixel's deciding hull edge, the rim pixels' derivatives by forward differences) over the
centre (3) and the axis (2: the tilt in depth, i.e. the elevation towards the camera, and the
turn in the image plane) from a start pose, or only the centre's depth along the line of sight
and the elevation (``free='depth'``), first with the edge width held at sigma (the sharp
fitted edge makes the cost nearly piecewise constant far from the minimum), then with it free.
Only pixels within ``band_px`` of the start's predicted boundary are compared. Which end is
the neck is decided by the lower cost of the two orientations at the start. The cost is flat
within a few degrees of the plane across the line of sight (an end cap's rim looks the same
tilted either way) and a fit can stop in a local minimum (a wrong depth of the centre and a
wrong elevation can make one valley), so after the first fit the cost is profiled over a grid
of elevations (the centre's depth and the edge shift fitted at each), the fit restarted from
the profile's two lowest minima that are new, and the best result kept.
No ROS; numpy, scipy and OpenCV.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray
from scipy.optimize import OptimizeResult, least_squares
from scipy.special import ndtr

from ts_tracker.bottle_prior import BottleModel
from ts_tracker.camera_model import PinholeCamera, StereoRig
from ts_tracker.errors import ConfigError
from ts_tracker.matting import linear_coverage
from ts_tracker.segmentation import HsvRange, soft_membership

Array = NDArray[np.float64]
Box = tuple[int, int, int, int]  # u0, v0, u1, v1 (raw pixels, u1 and v1 exclusive)

_FREE = ('pose', 'depth')
# beyond this distance (px) from the silhouette the predicted membership is 0 (Phi(-6) at the
# widest edge profile, sigma = 0.67 px)
_REACH_PX = 4.0


@dataclass(frozen=True)
class SilhouetteFitConfig:
    """``rim_points`` per projected rim circle, ``blur_px`` the optics' Gaussian blur (px),
    ``margin_px`` around the start pose's predicted silhouette for the fitted box,
    ``band_px`` (> 0: only pixels within that distance of the start silhouette's boundary are
    compared; 0: the whole box), ``free`` ``pose`` (centre and axis, 5 DOF) or ``depth`` (depth
    of the centre along the line of sight and the axis' elevation, 2 DOF), ``max_evaluations``
    of the cost per start, ``mirrored`` (also start from the mirrored elevation),
    ``scan_step_deg`` (> 0: also restart from the two lowest minima of the cost profiled on a
    grid of elevations of that step within ``scan_range_deg`` of the plane across the line of
    sight), ``fit_edge``
    (also fit the edge profile's shift and width, shared by both views: the soft membership is
    a steeper function of the coverage than linear, crossing 0.5 where the coverage is
    0.34-0.56 depending on the background)."""

    rim_points: int = 48
    blur_px: float = 0.6
    margin_px: int = 6
    band_px: float = 4.0
    free: str = 'pose'
    max_evaluations: int = 120
    mirrored: bool = False
    fit_edge: bool = True
    scan_step_deg: float = 3.0
    scan_range_deg: float = 30.0

    def __post_init__(self) -> None:
        if self.rim_points < 8:
            raise ConfigError(f'rim_points must be >= 8, got {self.rim_points}')
        if not (self.blur_px >= 0.0 and self.margin_px >= 1 and self.band_px >= 0.0):
            raise ConfigError(f'need blur_px >= 0, margin_px >= 1, band_px >= 0; got '
                              f'{self.blur_px}, {self.margin_px}, {self.band_px}')
        if self.free not in _FREE:
            raise ConfigError(f'free must be one of {_FREE}, got {self.free!r}')
        if not (self.scan_step_deg >= 0.0 and 0.0 <= self.scan_range_deg <= 89.0):
            raise ConfigError(f'need scan_step_deg >= 0 and scan_range_deg in 0..89, got '
                              f'{self.scan_step_deg}, {self.scan_range_deg}')
        if self.max_evaluations < 1:
            raise ConfigError(f'max_evaluations must be >= 1, got {self.max_evaluations}')


@dataclass(frozen=True)
class ViewObservation:
    """The observed membership (rows, cols) in [0, 1] of the raw-image box ``box``."""

    membership: NDArray[np.float32]
    box: Box


@dataclass(frozen=True)
class SilhouetteFit:
    """The fitted reference point (3,) and unit axis (3,, bottom to top) in the LEFT rectified
    frame, the final cost (half the sum of squared membership residuals), the cost at the start,
    the number of cost evaluations, and per view (gain, offset) of the membership."""

    centre: Array
    axis: Array
    cost: float
    start_cost: float
    evaluations: int
    gains: tuple[tuple[float, float], tuple[float, float]]
    edge: tuple[float, float] = (0.0, 0.0)


def _angle_deg(u: Array, v: Array) -> float:
    cos = abs(float(u @ v)) / float(np.linalg.norm(u) * np.linalg.norm(v))
    return math.degrees(math.acos(min(1.0, cos)))


def observe(image_bgr: NDArray[np.uint8], box: Box, hsv_ranges: Sequence[HsvRange],
            edge_ramp: float, hue_ramp: float, linear_edges: bool = False) -> ViewObservation:
    """The soft membership (as the tracker's segmentation weighs pixels) of ``box``; with
    ``linear_edges`` its edge band matted into a coverage estimate
    (:func:`ts_tracker.matting.linear_coverage`, as ``segmentation.linear_edges`` does)."""
    u0, v0, u1, v1 = box
    crop = image_bgr[v0:v1, u0:u1]
    membership = soft_membership(cv2.cvtColor(crop, cv2.COLOR_BGR2HSV), hsv_ranges, edge_ramp,
                                 hue_ramp)
    if linear_edges:
        membership = linear_coverage(crop, membership)
    return ViewObservation(membership, box)


class BottleSilhouette:
    """Predicted coverage images of a :class:`BottleModel` in the raw views of a rectified
    rig, and the pose fit to observed membership images."""

    def __init__(self, model: BottleModel, rig: StereoRig,
                 config: SilhouetteFitConfig | None = None) -> None:
        self.model = model
        self.rig = rig
        self.config = config or SilhouetteFitConfig()
        self._rings = len(model.rings)
        self._sigma = math.sqrt(self.config.blur_px ** 2 + 1.0 / 12.0)
        self._cameras = (rig.left, rig.right)
        self._shifts = (np.zeros(3), np.array([rig.baseline, 0.0, 0.0]))

    # -- prediction ------------------------------------------------------------------------------
    def rim_pixels(self, view: int, centre: Array, axis: Array) -> Array:
        """Raw-image pixels (n rings, P, 2) of the profile rings' rim circles in ``view`` (0
        left, 1 right) at the pose (reference point ``centre``, unit ``axis`` bottom to top,
        left rectified frame)."""
        camera: PinholeCamera = self._cameras[view]
        axis = np.asarray(axis, float) / np.linalg.norm(axis)
        points = self.model.rim_points(centre, axis[None], self.config.rim_points)[0]
        optical = (points - self._shifts[view]) @ camera.R  # rectified -> this optical frame
        return camera.project_raw(optical.reshape(-1, 3)).reshape(len(points), -1, 2)

    def hulls(self, view: int, centre: Array, axis: Array) -> list[Array]:
        """Raw-image convex hulls (k, 2) of the frusta between profile rings in ``view``."""
        uv = self.rim_pixels(view, centre, axis).reshape(-1, 2)
        return [uv[index] for index in self._hull_indices(uv)]

    def _hull_indices(self, uv: Array) -> list[NDArray[np.intp]]:
        """Per frustum the indices into the flat rim pixels (n * P, 2) of its convex hull."""
        P = self.config.rim_points
        out = []
        for k in range(self._rings - 1):
            pair = uv[k * P:(k + 2) * P]
            index = cv2.convexHull(pair.astype(np.float32), returnPoints=False)[:, 0]
            out.append(index.astype(np.intp) + k * P)
        return out

    def _distance(self, uv: Array, pixels: Array
                  ) -> tuple[Array, NDArray[np.intp], NDArray[np.intp], Array, Array]:
        """Signed distance (N,) of pixel centres to the union of the hulls of the flat rim
        pixels ``uv``, and per pixel its deciding edge (indices of its two end points into
        ``uv``), the pixel's position t along that edge (0 at the first end point) and the
        edge's outward unit normal (N, 2)."""
        best = np.full(len(pixels), np.inf)
        normals = np.zeros((len(pixels), 2))
        first = np.zeros(len(pixels), np.intp)
        second = np.zeros(len(pixels), np.intp)
        for index in self._hull_indices(uv):
            hull = uv[index]
            # pixels farther than _REACH_PX from a hull's box are left at >= _REACH_PX from it
            lo, hi = hull.min(axis=0) - _REACH_PX, hull.max(axis=0) + _REACH_PX
            near = np.flatnonzero((pixels[:, 0] >= lo[0]) & (pixels[:, 0] <= hi[0])
                                  & (pixels[:, 1] >= lo[1]) & (pixels[:, 1] <= hi[1]))
            if not len(near):
                continue
            nxt_index = np.roll(index, -1)
            edge = uv[nxt_index] - hull
            area2 = float(np.sum(hull[:, 0] * edge[:, 1] - edge[:, 0] * hull[:, 1]))
            normal = np.column_stack([edge[:, 1], -edge[:, 0]]) * (1.0 if area2 > 0.0 else -1.0)
            length = np.linalg.norm(normal, axis=1)
            keep = length > 1e-9
            normal = normal[keep] / length[keep, None]
            offset = np.sum(normal * hull[keep], axis=1)
            distances = pixels[near] @ normal.T - offset
            k = distances.argmax(axis=1)
            distance = distances[np.arange(len(near)), k]
            better = distance < best[near]
            chosen, k = near[better], k[better]
            best[chosen] = distance[better]
            first[chosen] = index[keep][k]
            second[chosen] = nxt_index[keep][k]
            normals[chosen] = normal[k]
        far = best > _REACH_PX
        best[far] = _REACH_PX
        first[far] = second[far] = 0
        normals[far] = 0.0
        edge = uv[second] - uv[first]
        t = np.sum((pixels - uv[first]) * edge, axis=1) / np.maximum(
            np.sum(edge * edge, axis=1), 1e-12)
        return best, first, second, t, normals

    def signed_distance(self, view: int, centre: Array, axis: Array, pixels: Array) -> Array:
        """Signed distance (N,) px of raw pixel centres (N, 2) to the predicted silhouette
        (> 0 outside)."""
        uv = self.rim_pixels(view, centre, axis).reshape(-1, 2)
        return self._distance(uv, np.asarray(pixels, float))[0]

    def coverage(self, view: int, centre: Array, axis: Array, pixels: Array) -> Array:
        """Predicted blurred coverage (N,) in [0, 1] of raw pixel centres (N, 2)."""
        return ndtr(-self.signed_distance(view, centre, axis, pixels) / self._sigma)

    def box(self, view: int, centre: Array, axis: Array) -> Box:
        """The raw-image box of the predicted silhouette plus ``margin_px``, inside the image."""
        uv = self.rim_pixels(view, centre, axis).reshape(-1, 2)
        camera = self._cameras[view]
        m = self.config.margin_px
        u0, v0 = np.floor(uv.min(axis=0)).astype(int) - m
        u1, v1 = np.ceil(uv.max(axis=0)).astype(int) + m + 1
        return (max(int(u0), 0), max(int(v0), 0), min(int(u1), camera.width),
                min(int(v1), camera.height))

    # -- fit -------------------------------------------------------------------------------------
    def fit(self, observations: Sequence[ViewObservation], centre: Array, axis: Array
            ) -> SilhouetteFit:
        """The pose that minimises the squared differences between the observed memberships of
        both views and gain * predicted coverage + offset, from the start pose (``centre``,
        unit ``axis`` in the left rectified frame, either sign)."""
        centre = np.asarray(centre, float)
        axis = np.asarray(axis, float) / np.linalg.norm(axis)
        pixels, observed = self._samples(observations, centre, axis)
        sight = centre / np.linalg.norm(centre)
        costs = [self._cost(pixels, observed, centre, a) for a in (axis, -axis)]
        axis = axis if costs[0] <= costs[1] else -axis
        first = self._fit_from(pixels, observed, centre, axis, sight)
        fits, evaluations = [first], 2 + first.evaluations
        # the cost is flat in the elevation near the plane across the line of sight and a wrong
        # depth of the centre with a wrong elevation can make one valley, so the fit can stop
        # in a local minimum: restart from the lowest minima of the cost profiled over the
        # elevation (the centre's depth and the edge shift fitted at each), keep the best
        starts: list[tuple[Array, Array]] = []
        if self.config.mirrored:
            starts.append((first.centre, first.axis - 2.0 * float(first.axis @ sight) * sight))
        if self.config.scan_step_deg > 0.0:
            minima, count = self._profile(pixels, observed, centre, first.axis, sight)
            evaluations += count
            for c, a in minima[:2]:
                if all(_angle_deg(a, b) > 0.5 * self.config.scan_step_deg
                       for b in [first.axis] + [s[1] for s in starts]):
                    starts.append((c, a))
        for c, a in starts:
            fits.append(self._fit_from(pixels, observed, c, a / np.linalg.norm(a), sight))
            evaluations += fits[-1].evaluations
        best = min(fits, key=lambda f: f.cost)
        return SilhouetteFit(best.centre, best.axis, best.cost, min(costs), evaluations,
                             best.gains, best.edge)

    def _profile(self, pixels: list[Array], observed: list[Array], centre: Array, axis: Array,
                 sight: Array) -> tuple[list[tuple[Array, Array]], int]:
        """The cost profiled over a grid of elevations (towards the camera) within
        ``scan_range_deg`` of the plane across the line of sight, the axis' turn in that plane
        kept, the centre's depth along the line of sight and the edge shift fitted at each:
        its local minima (centre, axis), lowest first, and the number of cost evaluations."""
        flat = axis - float(axis @ sight) * sight
        norm = float(np.linalg.norm(flat))
        if norm < 1e-6:
            return [], 0
        flat /= norm
        limit, step = self.config.scan_range_deg, self.config.scan_step_deg
        grid = np.radians(np.arange(-limit, limit + 0.5 * step, step))
        profile = [self._fit_from(pixels, observed, centre,
                                  math.cos(e) * flat + math.sin(e) * sight, sight, free='range')
                   for e in grid]
        costs = np.array([f.cost for f in profile])
        padded = np.concatenate([[np.inf], costs, [np.inf]])
        minima = [k for k in range(len(costs))
                  if padded[k + 1] <= padded[k] and padded[k + 1] <= padded[k + 2]]
        minima.sort(key=lambda k: costs[k])
        return ([(profile[k].centre, profile[k].axis) for k in minima],
                sum(f.evaluations for f in profile))

    def _samples(self, observations: Sequence[ViewObservation], centre: Array, axis: Array
                 ) -> tuple[list[Array], list[Array]]:
        """Per view the raw pixel centres (N, 2) and memberships (N,) compared in the fit."""
        pixels, observed = [], []
        for view, obs in enumerate(observations):
            u0, v0, u1, v1 = obs.box
            vv, uu = np.mgrid[v0:v1, u0:u1]
            p = np.column_stack([uu.ravel(), vv.ravel()]).astype(float)
            m = np.asarray(obs.membership, float).ravel()
            if self.config.band_px > 0.0:
                near = np.abs(self.signed_distance(view, centre, axis, p)) <= self.config.band_px
                p, m = p[near], m[near]
            pixels.append(p)
            observed.append(m)
        return pixels, observed

    def _residuals(self, pixels: list[Array], observed: list[Array], centre: Array,
                   axis: Array, edge: tuple[float, float] | None = None,
                   rim_jacobians: list[Array] | None = None
                   ) -> tuple[Array, list[tuple[float, float]], Array | None]:
        """Residuals membership - gain * Phi((shift - distance) / width) - offset of both views
        (``edge`` = (shift, width) px, default (0, sigma): the blurred coverage), the (gain,
        offset) per view, and with the rim pixels' derivatives (n * P, 2, D) per view also the
        residuals' Jacobian (N, D + 2), the last two columns by shift and width (gain and
        offset held: variable projection)."""
        shift, width = edge if edge is not None else (0.0, self._sigma)
        out, gains, jacobians = [], [], []
        for view in (0, 1):
            uv = self.rim_pixels(view, centre, axis).reshape(-1, 2)
            sd, first, second, t, outward = self._distance(uv, pixels[view])
            z = (shift - sd) / width
            c = ndtr(z)
            m = observed[view]
            # membership = gain * coverage + offset, least squares in closed form
            A = np.column_stack([c, np.ones_like(c)])
            (gain, offset), *_ = np.linalg.lstsq(A, m, rcond=None)
            out.append(m - gain * c - offset)
            gains.append((float(gain), float(offset)))
            if rim_jacobians is not None:
                J = rim_jacobians[view]
                # d = n . (x - p(t)): moving the edge's end points by dp, dq moves d by
                # -n . ((1 - t) dp + t dq)
                d_sd = -(np.einsum('nc,ncd->nd', outward, J[first]) * (1.0 - t)[:, None]
                         + np.einsum('nc,ncd->nd', outward, J[second]) * t[:, None])
                density = gain * np.exp(-0.5 * z * z) / (math.sqrt(2.0 * math.pi) * width)
                jacobians.append(np.column_stack([density[:, None] * d_sd, -density,
                                                  density * z]))
        jacobian = np.vstack(jacobians) if rim_jacobians is not None else None
        return np.concatenate(out), gains, jacobian

    def _cost(self, pixels: list[Array], observed: list[Array], centre: Array,
              axis: Array, edge: tuple[float, float] | None = None) -> float:
        r = self._residuals(pixels, observed, centre, axis, edge)[0]
        return 0.5 * float(r @ r)

    def _fit_from(self, pixels: list[Array], observed: list[Array], centre: Array, axis: Array,
                  sight: Array, free: str | None = None) -> SilhouetteFit:
        """Levenberg-Marquardt from (``centre``, ``axis``) over the parameters ``free`` (the
        configured ones; ``range``: only the centre's depth along the line of sight, with the
        edge shift and the blurred-coverage width, for the elevation profile)."""
        free = free or self.config.free
        across = sight - float(sight @ axis) * axis  # the elevation direction
        norm = float(np.linalg.norm(across))
        across = across / norm if norm > 1e-9 else np.cross(axis, [1.0, 0.0, 0.0])
        turn = np.cross(axis, across)
        turn /= np.linalg.norm(turn)
        scale_m = 1e-3  # parameters in mm and mrad
        n = {'pose': 5, 'depth': 2, 'range': 1}[free]

        def pose(x: Array) -> tuple[Array, Array]:
            if free == 'pose':
                c = centre + scale_m * x[:3]
                a = axis + scale_m * (x[3] * across + x[4] * turn)
            elif free == 'depth':
                c = centre + scale_m * x[0] * sight
                a = axis + scale_m * x[1] * across
            else:
                c, a = centre + scale_m * x[0] * sight, axis
            return c, a / np.linalg.norm(a)

        def run(x0: Array, edge: Callable[[Array], tuple[float, float]], columns: int
                ) -> OptimizeResult:
            cache: dict[bytes, tuple[Array, Array]] = {}

            def evaluate(x: Array) -> tuple[Array, Array]:
                key = x.tobytes()
                if key not in cache:
                    c, a = pose(x)
                    step = 1e-2  # mm / mrad, for the rim pixels' derivatives
                    rim_jacobians = []
                    for view in (0, 1):
                        base = self.rim_pixels(view, c, a).reshape(-1, 2)
                        moved = []
                        for d in range(n):
                            e = np.zeros(len(x))
                            e[d] = step
                            moved.append((self.rim_pixels(view, *pose(x + e)).reshape(-1, 2)
                                          - base) / step)
                        rim_jacobians.append(np.stack(moved, axis=-1))
                    r, _, J = self._residuals(pixels, observed, c, a, edge(x), rim_jacobians)
                    cache.clear()
                    cache[key] = (r, J[:, :columns])
                return cache[key]

            return least_squares(lambda x: evaluate(x)[0], x0, jac=lambda x: evaluate(x)[1],
                                 method='lm', xtol=1e-4, ftol=1e-6,
                                 max_nfev=self.config.max_evaluations)

        if free == 'range':
            result = run(np.zeros(n + 1), lambda x: (float(x[n]), self._sigma), n + 1)
            evaluations = int(result.nfev)
            edge = (float(result.x[n]), self._sigma)
        elif self.config.fit_edge:
            # first with the smooth blurred-coverage edge width and only its shift (a sharp
            # edge makes the cost nearly piecewise constant far from the minimum), then the
            # width too
            first = run(np.zeros(n + 1), lambda x: (float(x[n]), self._sigma), n + 1)
            x0 = np.concatenate([first.x, [self._sigma]])
            result = run(x0, lambda x: (float(x[n]), float(x[n + 1])), n + 2)
            evaluations = int(first.nfev + result.nfev)
            edge = (float(result.x[n]), float(result.x[n + 1]))
        else:
            result = run(np.zeros(n), lambda x: (0.0, self._sigma), n)
            evaluations = int(result.nfev)
            edge = (0.0, self._sigma)
        c, a = pose(result.x)
        r, gains, _ = self._residuals(pixels, observed, c, a, edge)
        start = self._cost(pixels, observed, centre, axis)
        return SilhouetteFit(c, a, 0.5 * float(r @ r), start, evaluations,
                             (gains[0], gains[1]), edge)
