"""The bottle's ends in both views: the elevation of its axis from end ellipses, cap face, tips.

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
The elevation is then the one whose predicted bottom-end ellipses fit both views' e best (a
Cauchy loss: the fitted e errs by 0.5-0.7 px typically, ``bench/bottle_end_ellipses.py``, but
by 1.5-2.8 px where JPEG's blocks move the matted edge of an end seen nearly edge-on), weighted
against the two-cue elevation.

A third cue is inside the silhouette: the bottom's cap face. A view that faces it (the eye on
the outer side of the cap's plane) sees the whole rim ellipse, 2 e wide along the axis, and a
flat face turned from the light is darker than the body beside it. :func:`cap_darkness`
integrates the luma it takes from what the coverage, the body's and the background's lumas
predict; that is dY e for a face dY darker than the body, about 0 for a view that sees the
body's side instead. Which views see a
dark face gives the elevation's sign per view, and the two views' amounts, with dY common to
both and fitted per candidate elevation, its size (on seed 11's pour dY was 41-55 luma levels,
and a within 0.2 px x dY of the true e, against 0.7 px for the silhouette's e). Where neither
view sees a face darker than the body (a face turned away from both, or lit like the body) the
cue abstains, unless the face has been seen dark before: its remembered contrast then makes the
elevations at which a view would see it unlikely.

A fourth cue is the tips: where the silhouette's centre line leaves each end, s_c + e of that
end's fit. The fit's s_c and e are nearly collinear (sqrt(1 - (t / R)^2) spans only 0.6-1 over
the lines), so an error of the outer lines' ends, by JPEG's chroma or a colour behind one corner,
moves e by 2.5 times its size, and e errs by 0.6-0.9 px std while s_c + e errs by 0.2 px (seeds
11, 79, 89 and 101 of the pour bags, against ts_sim's exact coverage). The tips of both ends in
both views, measured from the silhouette centroid, are predicted per candidate elevation from the
bottle model: how far the end's projected rim circle reaches along the image axis (its support:
the end point's projection plus the rim ellipse's e, plus what the perspective adds, the rim's
near half reaching further than its far half), minus the silhouette centroid that
:class:`~ts_tracker.bottle_prior.BottlePrior` predicts. Everything in that prediction
scales with 1 / depth, and the centre's depth errs by 0.3-1.2 % (a tip of 36 px by 0.1-0.4 px,
as much as 1.5 deg of elevation), so the four tips share one scale, fitted per candidate with
a prior of ``tip_scale_std`` about 1 (a silhouette matted a fraction of a pixel too wide
lengthens all four alike, and the scale takes that too). Without both ends in both views the
cue abstains. That scale is also a measurement of the depth: lengths go as 1 / depth, and on
the pour bags it followed the centre's depth error with 0.2-0.4 % std, against 0.8-1.1 % for
the centroids' disparity, once ``tip_bias_px`` (the matted edge's 0.2 px outside the true one)
is taken off; :class:`~ts_tracker.stereo.StereoMatcher` weighs the two.

Away from the epipolar plane (a bottle standing, held or tilting) the two back-projected planes
give the elevation, to a degree or two (they meet at the angle the baseline subtends), and only
the tips refine it (:meth:`BottleEnds.refine_with_tips`): their cost plus a Gaussian of the
planes' elevation error, over candidates about it. There the tips carry less (a standing
bottle's bottom tip foreshortens as much as its rim's e grows; the neck's tip carries the
elevation), so they move the elevation by a fraction of that error. No ROS, numpy and OpenCV
only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from ts_tracker.bottle_prior import MAX_ELEVATION, BottleModel, BottlePrior
from ts_tracker.camera_model import PinholeCamera, StereoRig
from ts_tracker.segmentation import Blob
from ts_tracker.stereo import rectify_points

Array = NDArray[np.float64]

# the lines across the end reach 0.8 R either side (nearer the rim's ends the body's sides meet
# it), 1 px apart; 4 samples per px along them
_ACROSS = 0.8
_STEP = 0.25
# the fit's rms residual (px) beyond which an end is not used (occluded, cut, merged)
_MAX_RESIDUAL_PX = 0.6
_ELEVATIONS = np.radians(np.arange(-40.0, 40.001, 0.2))
# the cap face: lines within 0.6 R of the axis (nearer the rim the body's sides shade it); the
# body's luma 1.2-2.2 R inside the end (the face reaches 2 e <= R in for elevations <= 30 deg),
# the background's 3-6 px beyond it
_CAP_ACROSS = 0.6
_CAP_STEP = 0.5  # px along the lines (a bilinear sampling's integral)
_CAP_BODY = (-2.2, -1.2)
_CAP_BACKGROUND_PX = (3.0, 6.0)
# a face is seen darker than the body when some line dips this much (8-bit luma) where the
# silhouette covers the pixel (coverage >= 0.9)
_CAP_MIN_DEPTH = 10.0
# a face's contrast is remembered from a view that sees it at least this wide (px) and this
# much darker than the body (luma), where its dip reaches the face's own luma
_CAP_MEMORY_WIDTH_PX = 1.5
_CAP_MEMORY_DEPTH = 20.0
# the candidates at which the tips' silhouette centroid is predicted, interpolated between (each
# prediction is a convex hull per profile frustum and view, 0.12 ms): every 2 deg within 12 deg
# of the line of sight's normal, where the end caps turn towards or away from a view and the
# centroid moves most, every 4 deg beyond (on the pour bags as good as every 1 deg, and every
# 4 deg throughout was worse)
_TIP_CENTROID_NODES = np.searchsorted(_ELEVATIONS, np.radians(np.concatenate([
    np.arange(-40.0, -13.0, 4.0), np.arange(-12.0, 12.5, 2.0), np.arange(16.0, 40.5, 4.0)])) - 1e-9)
# the tips' rim circles, points per circle (their support refined by a parabola)
_TIP_RIM_POINTS = 48
# away from the epipolar plane (refine_with_tips): candidates 0.1 deg apart about the measured
# elevation, the silhouette centroid predicted about every 4 deg of them (no end cap turns
# there, the centroid moves smoothly)
_TILT_STEP = math.radians(0.1)
_TILT_NODE_STEP = math.radians(4.0)


def end_bulge(coverage: NDArray, origin: tuple[int, int], start: Array, outward: Array,
              radius_px: float, reach_px: float) -> tuple[float, float, float] | None:
    """(s_c, e, rms residual) (px) of the silhouette end reached from ``start`` (raw pixel,
    inside the silhouette) along the unit image direction ``outward``: the ends of lines parallel
    to it, |t| <= 0.8 ``radius_px`` across, fitted with s_c + e sqrt(1 - (t / R)^2) + k t.
    ``coverage`` is the silhouette's coverage (float in [0, 1], or a 0/255 mask) whose first
    pixel is ``origin``; None when fewer than 5 lines fit."""
    fit = _fit_end(coverage, origin, start, outward, radius_px, reach_px)
    return None if fit is None else (fit[0], fit[1], fit[3])


def _lines(image: NDArray, origin: tuple[int, int], start: Array, outward: Array,
           offsets: Array, along: Array, border: int) -> NDArray[np.float32]:
    """(lines, samples[, channels]): ``image`` sampled (bilinear) along lines parallel to
    ``outward`` at ``offsets`` across it, ``along`` it from ``start`` (raw pixels; ``image``'s
    first pixel is ``origin``), in one remap."""
    normal = np.array([-outward[1], outward[0]])
    u = start[0] - origin[0] + along[None, :] * outward[0] + offsets[:, None] * normal[0]
    v = start[1] - origin[1] + along[None, :] * outward[1] + offsets[:, None] * normal[1]
    return cv2.remap(np.ascontiguousarray(image, dtype=np.float32), u.astype(np.float32),
                     v.astype(np.float32), cv2.INTER_LINEAR, borderMode=border, borderValue=0)


def _support(along: Array) -> Array:
    """How far a rim circle reaches along an image direction, from its evenly spaced points'
    projections onto it ``along`` (..., P): the largest, refined by the parabola through it and
    its neighbours (a projected circle's support: its perspective makes the near half of the
    ellipse reach further than the far one, 0.15-0.3 px of a standing bottle's end seen from
    above)."""
    points = along.shape[-1]
    k = np.argmax(along, axis=-1)[..., None]
    before, peak, after = (np.take_along_axis(along, i, axis=-1)[..., 0]
                           for i in ((k - 1) % points, k, (k + 1) % points))
    curvature = before - 2.0 * peak + after
    curved = curvature < -1e-12
    vertex = (before - after) ** 2 / (8.0 * np.where(curved, curvature, -1.0))
    return peak - np.where(curved, vertex, 0.0)


def _interpolation(elevations: Array, nodes: Array) -> Array:
    """(K, N): the weights that interpolate values at the candidates ``nodes`` (indices into
    the rising ``elevations``, K) linearly at every candidate, as ``np.interp`` (constant beyond
    the first and last node), for several quantities in one product."""
    x, xp = elevations, elevations[nodes]
    weights = np.zeros((len(x), len(xp)))
    if len(xp) == 1:
        weights[:] = 1.0
        return weights
    j = np.clip(np.searchsorted(xp, x, side='right') - 1, 0, len(xp) - 2)
    t = np.clip((x - xp[j]) / (xp[j + 1] - xp[j]), 0.0, 1.0)
    rows = np.arange(len(x))
    weights[rows, j] = 1.0 - t
    weights[rows, j + 1] += t
    return weights


def _fit_end(coverage: NDArray, origin: tuple[int, int], start: Array, outward: Array,
             radius_px: float, reach_px: float) -> tuple[float, float, float, float] | None:
    """(s_c, e, k, rms residual) of :func:`end_bulge`'s fit."""
    if radius_px < 2.0:
        return None
    scale = 1.0 / 255.0 if coverage.dtype == np.uint8 else 1.0
    offsets = np.arange(-_ACROSS * radius_px, _ACROSS * radius_px + 1e-9, 1.0)
    if len(offsets) < 5:
        return None
    along = np.arange(0.5 * _STEP, reach_px, _STEP)  # midpoints: the sum is the integral
    samples = _lines(coverage, origin, start, outward, offsets, along, cv2.BORDER_CONSTANT)
    ends = samples.sum(axis=1) * (_STEP * scale)
    basis = np.empty((len(offsets), 3))
    basis[:, 0] = 1.0
    basis[:, 1] = np.sqrt(np.clip(1.0 - (offsets / radius_px) ** 2, 0.0, 1.0))
    basis[:, 2] = offsets
    # least squares by the normal equations (3 unknowns, well conditioned enough: 1e-12 px
    # from lstsq's SVD, at a third of its time)
    coefficients = np.linalg.solve(basis.T @ basis, basis.T @ ends)
    misfit = basis @ coefficients - ends
    residual = math.sqrt(float(misfit @ misfit) / len(misfit))
    return (float(coefficients[0]), float(coefficients[1]), float(coefficients[2]), residual)


def cap_darkness(image_bgr: NDArray[np.uint8], coverage: NDArray, origin: tuple[int, int],
                 start: Array, outward: Array, radius_px: float,
                 end: tuple[float, float, float]) -> tuple[float, float, float] | None:
    """(a, depth, body luma) of the end cap face seen at the silhouette end ``end`` = (s_c, e,
    k) (:func:`end_bulge`'s fit along ``outward`` from ``start``; ``image_bgr`` and
    ``coverage`` share the first pixel ``origin``).

    A face that the light leaves darker than the body by dY (8-bit luma) is the full rim
    ellipse, its width along a line at t across the axis 2 e sqrt(1 - (t / R)^2); the luma it
    takes from what the coverage and the body and background lumas predict (alpha Y_body +
    (1 - alpha) Y_background - Y, linear in the pixel mixing, so blur does not change it),
    integrated along lines |t| <= 0.6 R and divided by the lines' sum of 2 sqrt(1 - (t / R)^2),
    is a = dY e; 0 where the view sees the body's side instead (the face turned away). depth:
    the median over the central lines of the deepest dip where the silhouette covers a pixel,
    a lower bound of dY (equal to it once the face is wider than the blur). None when the lines
    do not reach inside the body."""
    s_c, e, k = end
    offsets = np.arange(-_CAP_ACROSS * radius_px, _CAP_ACROSS * radius_px + 1e-9, 1.0)
    width = 2.0 * np.sqrt(np.clip(1.0 - (offsets / radius_px) ** 2, 0.0, 1.0))
    line_end = s_c + 0.5 * e * width + k * offsets  # each line's end (px from start)
    first = float(line_end.min()) + _CAP_BODY[0] * radius_px
    along = np.arange(max(first, 0.5 * _CAP_STEP),
                      float(line_end.max()) + _CAP_BACKGROUND_PX[1], _CAP_STEP)
    if len(offsets) < 3 or len(along) < 8:
        return None
    # luma and coverage sampled together (one remap of a 2-channel image)
    scale = np.float32(1.0 / 255.0) if coverage.dtype == np.uint8 else np.float32(1.0)
    planes = cv2.merge([cv2.cvtColor(image_bgr, cv2.COLOR_BGR2GRAY).astype(np.float32),
                        coverage.astype(np.float32) * scale])
    samples = _lines(planes, origin, start, outward, offsets, along, cv2.BORDER_REPLICATE)
    y, alpha = samples[..., 0], np.clip(samples[..., 1], 0.0, 1.0)
    rel = along[None, :] - line_end[:, None]
    body = (rel >= _CAP_BODY[0] * radius_px) & (rel <= _CAP_BODY[1] * radius_px)
    background = (rel >= _CAP_BACKGROUND_PX[0]) & (rel <= _CAP_BACKGROUND_PX[1])
    counts = body.sum(axis=1), background.sum(axis=1)
    if counts[0].min() < 2 or counts[1].min() < 2:
        return None
    y_body = (y * body).sum(axis=1) / counts[0]
    y_background = (y * background).sum(axis=1) / counts[1]
    region = (rel > _CAP_BODY[1] * radius_px) & (rel < _CAP_BACKGROUND_PX[0])
    below_body = y_body[:, None] - y
    # missing luma: alpha Y_body + (1 - alpha) Y_background - Y
    missing = below_body - (1.0 - alpha) * (y_body - y_background)[:, None]
    a = float((missing * region).sum() * _CAP_STEP / width.sum())
    central = np.abs(offsets) <= 0.5 * _CAP_ACROSS * radius_px
    dips = np.sort(np.where(region & (alpha >= 0.9), below_body, -np.inf)[central].max(axis=1))
    depth = float(dips[len(dips) // 2]) if len(dips) else 0.0
    return a, max(depth, 0.0), float(y_body.mean())


@dataclass(frozen=True)
class EndRefinement:
    """What :meth:`BottleEnds.refine` found: the unit axis (3,) (bottom to top, left
    rectified frame) and, where the tips were measured, the depth (m, left rectified z) of the
    reference point they give with its relative standard deviation."""

    axis: Array
    depth_m: float | None = None
    depth_std: float | None = None


class BottleEnds:
    """Refines the elevation of a bottle's measured axis from both views' bottom-end ellipses,
    cap faces and tips, and measures its depth from the tips' scale."""

    def __init__(self, model: BottleModel, rig: StereoRig, bulge_px: float = 0.7,
                 elevation_std_deg: float = 20.0, cap_face: bool = True,
                 cap_noise: tuple[float, float] = (3.0, 0.15),
                 cap_min_contrast: float = 0.0, tip_px: float = 0.35,
                 tip_scale_std: float = 0.01, tip_bias_px: float = 0.2) -> None:
        self.model = model
        self.rig = rig
        # the tips' error (px) and the prior of their common scale (relative std); tip_px 0: the
        # tips are not used. tip_bias_px: how far the matted edge lies outside the true one (the
        # pour bags' scale came out 0.43-0.56 % high, 0.16-0.21 px of a 38 px tip)
        self.tip_px = float(tip_px)
        self.tip_scale_std = float(tip_scale_std)
        self.tip_bias_px = float(tip_bias_px)
        self._silhouette = BottlePrior(model, rig)
        self.bulge_px = bulge_px
        self.elevation_std = math.radians(elevation_std_deg)
        self.cap_face = cap_face
        # the cap face's a: noise (8-bit luma x px) and relative error (its thin faces come out
        # up to a third short, where the coverage of an edge-on end errs; seed 11's pour)
        self.cap_noise = cap_noise
        # dY of the last face seen clearly: where no view sees a dark face, the candidates that
        # would show one (at half that contrast or more) are unlikely
        self._seen_contrast: float | None = None
        # before any: the least contrast of a face in view (0: none assumed)
        self.cap_min_contrast = float(cap_min_contrast)
        self._bottom_radius = float(model.rings[0, 0])
        self._top_radius = float(model.rings[-1, 0])
        self._below_reference = model.reference_fraction * model.height
        self._above_reference = model.height - self._below_reference
        # the views' centres in the left rectified frame
        self._eyes = (np.zeros(3), np.array([rig.baseline, 0.0, 0.0]))

    def reset(self) -> None:
        """Forget the face's contrast (a new scene or light)."""
        self._seen_contrast = None

    def refine(self, left: Blob, right: Blob, upwards: Array, centre: Array
               ) -> EndRefinement | None:
        """The axis (:class:`EndRefinement`) with the elevation that fits the bottom-end
        ellipses of the raw blobs ``left`` and ``right`` (with coverage) best, for the measured
        axis ``upwards`` and reference point ``centre``, and the tips' depth where both ends fit
        in both views; None when a bottom end does not fit (then the measured axis stands)."""
        frame = self._elevation_frame(left, right, upwards, centre)
        if frame is None:
            return None
        sight, across, measured = frame
        views = self._view_ends(left, right, upwards, centre)
        if views is None:
            return None
        bulges = []
        for blob, eye, (fit, outward, radius_px, _) in zip((left, right), self._eyes, views,
                                                           strict=True):
            cap = None
            if self.cap_face and blob.image is not None:
                cap = cap_darkness(blob.image, blob.coverage, blob.coverage_origin,
                                   blob.centroid, outward, radius_px, fit[:3])
            bulges.append((fit[1], eye, cap))
        tips = [tip for *_, tip in views]  # all None when the tips are off
        # Predicted bulges for every candidate elevation: the bottom point moves with it.
        axes = (np.cos(_ELEVATIONS)[:, None] * across + np.sin(_ELEVATIONS)[:, None] * sight)
        bottoms = centre - self._below_reference * axes
        cost = ((_ELEVATIONS - measured) / self.elevation_std) ** 2
        depths = None  # per candidate: the tips' depth of the reference point and its std
        if all(tip is not None for tip in tips):
            tip_cost, scale, scale_std = self._tip_cost(centre, axes, tips)
            cost = cost + tip_cost
            # lengths go as 1 / depth
            depths = float(centre[2]) / scale, scale_std / scale
        faces = []  # per view: the cap face's semi-axis e if the view faces it, else 0
        for e, eye, _ in bulges:
            semi_axis = self._rim_semi_axes(axes, bottoms, eye, self._bottom_radius)
            # a Cauchy loss: the fitted e errs with heavy tails (by 1.5-2.8 px where JPEG's
            # blocks move the matted edge of an end seen nearly edge-on)
            cost = cost + np.log1p(((e - np.abs(semi_axis)) / self.bulge_px) ** 2)
            faces.append(np.maximum(semi_axis, 0.0))
        caps = [cap for _, _, cap in bulges]
        if any(cap is None for cap in caps):
            return self._refinement(axes, int(np.argmin(cost)), depths)
        best = int(np.argmin(cost + self._cap_cost(caps, faces)))
        widths = [float(face[best]) for face in faces]
        view = int(np.argmax(widths))
        if widths[view] >= _CAP_MEMORY_WIDTH_PX and caps[view][1] >= _CAP_MEMORY_DEPTH:
            self._seen_contrast = caps[view][0] / widths[view]
        return self._refinement(axes, best, depths)

    def refine_with_tips(self, left: Blob, right: Blob, upwards: Array, centre: Array,
                         elevation_std: float) -> EndRefinement | None:
        """The axis (:class:`EndRefinement`, no depth) with the elevation that the tips of the
        raw blobs ``left`` and ``right`` fit best, weighed against the elevation of the measured
        axis ``upwards`` (reference point ``centre``) with its standard deviation
        ``elevation_std`` (rad): for a bottle away from the epipolar plane, where the two-cue
        axis already has the elevation to a degree or two and the tips refine it (module
        docstring). The candidates span 4 standard deviations either side. None when the tips
        are off, an end does not fit, or a candidate would come within 50 deg of the line of
        sight (where the predicted centroid is not exact)."""
        if self.tip_px <= 0.0 or not elevation_std > 0.0:
            return None
        frame = self._elevation_frame(left, right, upwards, centre)
        if frame is None:
            return None
        sight, across, measured = frame
        span = max(4.0 * elevation_std, math.radians(1.0))
        if abs(measured) + span > MAX_ELEVATION:
            return None
        views = self._view_ends(left, right, upwards, centre)
        if views is None or any(tip is None for *_, tip in views):
            return None
        tips = [tip for *_, tip in views]
        elevations = measured + np.arange(-span, span + 1e-9, _TILT_STEP)
        # the tips' silhouette centroid about every 4 deg, interpolated between
        nodes = np.unique(np.linspace(0, len(elevations) - 1,
                                      math.ceil(2.0 * span / _TILT_NODE_STEP) + 1
                                      ).round().astype(int))
        axes = np.cos(elevations)[:, None] * across + np.sin(elevations)[:, None] * sight
        cost, _, _ = self._tip_cost(centre, axes, tips, elevations, nodes)
        cost = cost + ((elevations - measured) / elevation_std) ** 2
        return EndRefinement(axes[int(np.argmin(cost))])

    def _view_ends(self, left: Blob, right: Blob, upwards: Array, centre: Array
                   ) -> list[tuple[tuple[float, float, float, float], Array, float,
                                   tuple[Array, Array] | None]] | None:
        """Per view (left, right): the bottom end's fit (:func:`_fit_end`), its outward image
        direction and rim radius (px), and the tips (None where the top end does not fit or the
        tips are off) for the measured axis ``upwards`` and reference point ``centre``; None
        when a bottom end does not fit."""
        ends = [(centre - self._below_reference * upwards, self._bottom_radius)]
        if self.tip_px > 0.0:
            ends.append((centre + self._above_reference * upwards, self._top_radius))
        views = []
        for blob, camera, eye in zip((left, right), (self.rig.left, self.rig.right), self._eyes,
                                     strict=True):
            fits = self._end_fits(blob, camera, eye, ends)
            if fits[0] is None:
                return None
            fit, outward, radius_px = fits[0]
            tip = (self._measured_tips(blob, camera, outward, fit, fits[1])
                   if len(fits) > 1 and fits[1] is not None else None)
            views.append((fit, outward, radius_px, tip))
        return views

    @staticmethod
    def _elevation_frame(left: Blob, right: Blob, upwards: Array, centre: Array
                         ) -> tuple[Array, Array, float] | None:
        """The line of sight to ``centre``, the unit direction across it in the plane of it
        and ``upwards``, and the elevation (rad) of ``upwards`` in that plane; None when a blob
        has no coverage or the axis lies along the line of sight."""
        if left.coverage is None or right.coverage is None:
            return None
        sight = centre / np.linalg.norm(centre)
        across = upwards - float(upwards @ sight) * sight
        norm = float(np.linalg.norm(across))
        if norm < 1e-6:
            return None
        across /= norm
        return sight, across, math.atan2(float(upwards @ sight), float(upwards @ across))

    @staticmethod
    def _refinement(axes: Array, best: int, depths: tuple[Array, Array] | None
                    ) -> EndRefinement:
        if depths is None:
            return EndRefinement(axes[best])
        return EndRefinement(axes[best], float(depths[0][best]), float(depths[1][best]))

    def _rim_semi_axes(self, axes: Array, points: Array, eye: Array, radius_m: float | Array
                       ) -> Array:
        """Per candidate axis (K, 3): the semi-axis along the image axis (rectified px) of the
        rim of radius ``radius_m`` about ``points`` (..., K, 3) seen from ``eye`` (all three
        broadcast), R sin(the view's elevation); positive where the view sees the rim's outer
        face."""
        rays = points - eye
        sine = (rays * axes).sum(-1) / np.linalg.norm(rays, axis=-1)
        return radius_m * self.rig.left.fx / rays[..., 2] * sine

    def _end_fits(self, blob: Blob, camera: PinholeCamera, eye: Array,
                  ends: list[tuple[Array, float]]
                  ) -> list[tuple[tuple[float, float, float, float], Array, float] | None]:
        """Per end point (left rectified frame) and rim radius (m) of ``ends``: the fit
        (:func:`_fit_end`) of the raw ``blob``'s end nearest that point, its outward image
        direction and the rim's radius (px); None where it does not fit (occluded, cut,
        merged)."""
        # the end points in the raw view: through the view's rectified frame and R (R^T applied)
        points = (np.array([end for end, _ in ends]) - eye) @ camera.R
        pixels = camera.project_raw(points)
        fits = []
        for (_, radius_m), point, pixel in zip(ends, points, pixels, strict=True):
            if point[2] <= 0.0:
                fits.append(None)
                continue
            offset = pixel - blob.centroid
            outward = blob.axis if float(offset @ blob.axis) >= 0.0 else -blob.axis
            radius_px = radius_m * camera.fx / float(point[2])
            fit = _fit_end(blob.coverage, blob.coverage_origin, blob.centroid, outward,
                           radius_px, float(offset @ outward) + 3.0 * radius_px + 6.0)
            fits.append(None if fit is None or fit[3] > _MAX_RESIDUAL_PX
                        else (fit, outward, radius_px))
        return fits

    @staticmethod
    def _measured_tips(blob: Blob, camera: PinholeCamera, outward: Array,
                       bottom_fit: tuple[float, float, float, float],
                       top_end: tuple[tuple[float, float, float, float], Array, float]
                       ) -> tuple[Array, Array]:
        """The bottom and top tips (rectified px, from the rectified silhouette centroid) of the
        raw ``blob`` whose bottom end fitted ``bottom_fit`` along ``outward`` and whose top end
        is ``top_end`` (:meth:`_end_fits`)."""
        top_fit, inward, _ = top_end
        raw = np.vstack([blob.centroid, blob.centroid + (bottom_fit[0] + bottom_fit[1]) * outward,
                         blob.centroid + (top_fit[0] + top_fit[1]) * inward])
        rectified = rectify_points(camera, raw)
        return rectified[1] - rectified[0], rectified[2] - rectified[0]

    def predicted_tips(self, centre: Array, axes: Array, directions: list[tuple[Array, Array]],
                       elevations: Array = _ELEVATIONS, nodes: Array = _TIP_CENTROID_NODES
                       ) -> Array:
        """The tip lengths (4, K) (rectified px; bottom and top end of the left view, then of the
        right) the model predicts along the unit image ``directions`` (per view: towards the
        bottom, towards the top) for the reference point ``centre`` and each candidate axis
        (K, 3) of the rising ``elevations`` (module docstring); the silhouette centroid is
        predicted at the candidates ``nodes`` and interpolated between."""
        offsets = self._silhouette.offsets(centre, axes[nodes])  # (views, nodes, 2)
        rims = self.model.rim_points(centre, axes[nodes], _TIP_RIM_POINTS)[:, [0, -1]]
        ends = np.stack([centre - self._below_reference * axes,
                         centre + self._above_reference * axes])  # (ends, K, 3)
        d = np.array(directions, float)  # (views, ends, 2)
        weights = _interpolation(elevations, nodes)  # (K, nodes)
        count = ends.shape[1]
        # both views' pixels of the end points, the rims and the centre in one projection
        pixels = self.rig.rectified_pixels(np.concatenate(
            [ends.reshape(-1, 3), rims.reshape(-1, 3), centre[None]]))
        end_px = pixels[:, :2 * count].reshape(2, 2, count, 2)
        rim_px = pixels[:, 2 * count:-1].reshape(2, *rims.shape[:3], 2)  # (v, nodes, ends, P)
        # the end point's projection plus the rim's semi-axis e, for every candidate
        reach = np.einsum('vekc,vec->vek', end_px, d) + np.abs(self._rim_semi_axes(
            axes, ends[None], np.stack(self._eyes)[:, None, None],
            np.array([[self._bottom_radius], [self._top_radius]])))
        # what the rim's support adds to that (its perspective, smooth in the elevation: only
        # at the nodes, interpolated)
        support = _support(np.einsum('vnepc,vec->venp', rim_px, d))
        perspective = (support - reach[..., nodes]) @ weights.T
        centroid = weights @ offsets + pixels[:, -1][:, None]  # (views, K, 2)
        return (reach + perspective - np.einsum('vkc,vec->vek', centroid, d)).reshape(4, count)

    def _tip_cost(self, centre: Array, axes: Array, tips: list[tuple[Array, Array]],
                  elevations: Array = _ELEVATIONS, nodes: Array = _TIP_CENTROID_NODES
                  ) -> tuple[Array, Array, Array]:
        """The tips' cost per candidate axis (K, 3): the four measured tip lengths (both ends,
        both views; ``tips`` per view the vectors from the centroid to the bottom and the top
        tip) against the model's, with one scale common to them fitted per candidate (module
        docstring); and per candidate the scale measured / predicted of the lengths less
        ``tip_bias_px`` (no prior) with its standard deviation."""
        lengths = [[float(np.linalg.norm(tip)) for tip in view] for view in tips]
        directions = [(view[0] / length[0], view[1] / length[1])
                      for view, length in zip(tips, lengths, strict=True)]
        m = np.array(lengths).reshape(-1, 1)
        p = self.predicted_tips(centre, axes, directions, elevations, nodes)
        weight, prior = 1.0 / self.tip_px ** 2, 1.0 / max(self.tip_scale_std, 1e-9) ** 2
        # the scale s minimising weight |m - s p|^2 + prior (s - 1)^2, per candidate
        scale = (weight * (m * p).sum(0) + prior) / (weight * (p * p).sum(0) + prior)
        cost = weight * ((m - scale * p) ** 2).sum(0) + prior * (scale - 1.0) ** 2
        # for the depth the scale without its prior, and the lengths less the matted edges' bias
        norm = (p * p).sum(0)
        return cost, ((m - self.tip_bias_px) * p).sum(0) / norm, self.tip_px / np.sqrt(norm)

    def _cap_cost(self, caps: list[tuple[float, float, float]], faces: list[Array]) -> Array:
        """The cap face's cost per candidate elevation: both views' a (:func:`cap_darkness`)
        against dY x the face width each view would see, dY (one face, the same luma in both
        views) fitted per candidate between the deepest dip and the body's luma. When neither
        view dips, dY is between half and all of the contrast of a face seen before, or, before
        any, ``cap_min_contrast``: the candidates that would show a face are unlikely; without
        either, zero (a face as light as the body shows nothing)."""
        a = np.array([cap[0] for cap in caps])
        deepest = max(cap[1] for cap in caps)
        if deepest >= _CAP_MIN_DEPTH:
            bounds = 0.9 * deepest, max(deepest, max(cap[2] for cap in caps))
        elif self._seen_contrast is not None:
            bounds = 0.5 * self._seen_contrast, self._seen_contrast
        elif self.cap_min_contrast > 0.0:
            # a scene lit from above: its bottom faces away from the light (seed 79's pour,
            # tipped away from both cameras, took the mirrored elevation without this)
            bounds = self.cap_min_contrast, self.cap_min_contrast
        else:
            return np.zeros_like(faces[0])
        g = np.stack(faces)  # (views, candidates)
        norm = (g * g).sum(axis=0)
        contrast = np.clip((a[:, None] * g).sum(axis=0) / np.maximum(norm, 1e-12), *bounds)
        sigma = self.cap_noise[0] + self.cap_noise[1] * np.abs(a)
        return (((a[:, None] - contrast * g) / sigma[:, None]) ** 2).sum(axis=0)
