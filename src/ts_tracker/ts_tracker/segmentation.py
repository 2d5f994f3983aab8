"""Colour segmentation and blob measurement of one camera view (numpy/OpenCV, no ROS).

Per object a set of HSV ranges (OpenCV scale: H 0..179, S and V 0..255; red needs two ranges
around H = 0). Detection is coarse-to-fine for speed: the view is downscaled, converted to HSV and
thresholded once per object, opened/closed morphologically and split into connected components;
each component that passes the size check is then re-segmented at full resolution inside its
bounding box, and its sub-pixel centroid and principal axis come from the image moments of that
full-resolution mask.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np
from numpy.typing import NDArray

from ts_tracker.bottle_prior import BottleModel
from ts_tracker.errors import ConfigError, ImageError
from ts_tracker.matting import linear_coverages
from ts_tracker.shape_prior import ShapeModel

HsvRange = tuple[tuple[int, int, int], tuple[int, int, int]]


@dataclass(frozen=True)
class ObjectColour:
    """A tracked object: its name, HSV ranges, blob size limits (full-resolution pixels), the
    elongation (ratio of principal standard deviations) above which its axis is measured, and an
    optional shape prior: ``shape`` ``box`` or ``cylinder`` (``none`` = no prior) of extent
    ``size_m`` (x, y, z metres, z along the object's vertical axis) standing upright in world,
    or ``bottle``: a surface of revolution of diameter ``size_m[0]`` and height ``size_m[2]``
    in any pose whose ``profile`` is flat (radius fraction, height fraction) pairs from the
    bottom up (:mod:`ts_tracker.bottle_prior`)."""

    name: str
    hsv_ranges: tuple[HsvRange, ...]
    min_area_px: float = 40.0
    max_area_px: float = 80000.0
    min_elongation: float = 2.0
    rgba: tuple[float, float, float, float] = (0.5, 0.5, 0.5, 1.0)
    shape: str = 'none'
    size_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    profile: tuple[float, ...] = (1.0, 0.0, 1.0, 1.0)

    def __post_init__(self) -> None:
        if not self.name:
            raise ConfigError('an object colour needs a name')
        if self.shape != 'none':
            try:
                if self.shape == 'bottle':
                    BottleModel(float(self.size_m[0]), float(self.size_m[2]),
                                tuple(self.profile))
                else:
                    ShapeModel(self.shape, tuple(self.size_m))
            except ConfigError as err:
                raise ConfigError(f'object {self.name!r}: {err}') from err
        if not self.hsv_ranges:
            raise ConfigError(f'object {self.name!r} has no HSV range')
        for lo, hi in self.hsv_ranges:
            if len(lo) != 3 or len(hi) != 3:
                raise ConfigError(f'object {self.name!r}: an HSV range needs 3 lower, 3 upper')
            if not (0 <= lo[0] <= hi[0] <= 179) or any(
                not (0 <= a <= b <= 255) for a, b in zip(lo[1:], hi[1:], strict=True)
            ):
                raise ConfigError(
                    f'object {self.name!r}: HSV range {lo}..{hi} is outside H 0..179, S/V 0..255 '
                    'or has lower > upper'
                )
        if not (0.0 < self.min_area_px < self.max_area_px):
            raise ConfigError(
                f'object {self.name!r}: need 0 < min_area_px < max_area_px, got '
                f'{self.min_area_px}, {self.max_area_px}'
            )


@dataclass(frozen=True)
class SegmentationConfig:
    """How a view is segmented: downscale factor, morphology kernel (coarse pixels), ROI margin
    (full-resolution pixels), the number of candidate blobs kept per object and the half width of
    the saturation/value ramp of the soft full-resolution membership (0 = binary mask). Blobs
    reaching within ``border_margin_px`` of the image border are cut off and dropped (their
    centroid would be biased); -1 keeps them. ``fill_holes`` makes each fine mask solid (dark
    inner walls of a container or shaded faces are part of the silhouette). ``linear_edges``
    replaces the membership of the edge pixels by their matted coverage
    (:func:`ts_tracker.matting.linear_coverage`), linear in how much of the pixel the object
    covers whatever lies behind it, with the object and background colours averaged within
    ``matting_window_px`` and chroma differences weighted by ``chroma_weight`` against luma
    (JPEG keeps chroma at half resolution), and an edge pixel off the line between the two
    colours (residual above ``shade_residual``) matted against the object colour shaded by
    ``shade_min``-``shade_max`` (a face turned from the light; equal values: one colour);
    with ``matting_background_samples``, where the background varies within the window, an
    edge colour off the line is matted against the single nearby background pixel that
    explains it best (a thin dark stroke behind an edge)."""

    downscale: int = 2
    morphology_kernel: int = 3
    roi_margin_px: int = 4
    max_candidates: int = 3
    edge_ramp: float = 0.0
    hue_ramp: float = 0.0
    border_margin_px: int = 1
    fill_holes: bool = True
    linear_edges: bool = False
    matting_window_px: int = 3
    chroma_weight: float = 0.1
    shade_min: float = 0.4
    shade_max: float = 1.3
    shade_residual: float = 0.03
    matting_background_samples: bool = True

    def __post_init__(self) -> None:
        if self.downscale not in (1, 2, 4):
            raise ConfigError(f'downscale must be 1, 2 or 4, got {self.downscale}')
        if (self.morphology_kernel < 0 or self.roi_margin_px < 0 or self.max_candidates < 1
                or self.edge_ramp < 0.0 or self.hue_ramp < 0.0):
            raise ConfigError('morphology_kernel, roi_margin_px, edge_ramp and hue_ramp must be '
                              '>= 0, '
                              'max_candidates >= 1')
        if self.matting_window_px < 1 or not (0.0 < self.chroma_weight <= 1.0):
            raise ConfigError(f'need matting_window_px >= 1 and 0 < chroma_weight <= 1, got '
                              f'{self.matting_window_px}, {self.chroma_weight}')
        if not (0.0 < self.shade_min <= self.shade_max) or self.shade_residual < 0.0:
            raise ConfigError(f'need 0 < shade_min <= shade_max and shade_residual >= 0, got '
                              f'{self.shade_min}, {self.shade_max}, {self.shade_residual}')


@dataclass(frozen=True)
class Blob:
    """One segmented region of a view, in raw (distorted) full-resolution pixels.

    ``centroid`` (2,) is (u, v); ``covariance`` (2, 2) the second central moments divided by the
    area; ``axis`` (2,) the unit principal direction; ``elongation`` = sqrt(lambda1 / lambda2)
    with ``major_std`` = sqrt(lambda1), ``minor_std`` = sqrt(lambda2) (px);
    ``bbox`` = (u0, v0, width, height); ``extent`` = (lowest, highest) offset (px) of the mask
    along ``axis`` from the centroid, i.e. where the blob ends.
    """

    centroid: NDArray[np.float64]
    area: float
    covariance: NDArray[np.float64]
    axis: NDArray[np.float64]
    elongation: float
    bbox: tuple[int, int, int, int]
    extent: tuple[float, float] = (0.0, 0.0)
    major_std: float = 0.0
    minor_std: float = 0.0
    # the mask or coverage the moments came from, and its first pixel (for shape cues)
    coverage: NDArray | None = field(default=None, compare=False, repr=False)
    coverage_origin: tuple[int, int] = (0, 0)
    # the view's BGR pixels under ``coverage`` (a view of the image, not a copy), when refined
    image: NDArray[np.uint8] | None = field(default=None, compare=False, repr=False)


@dataclass
class ViewDetections:
    """Blobs per object name of one view (best candidate first), plus pixels matched per object
    before the size check (to tell "colour matches nothing" from "blob too small")."""

    blobs: dict[str, list[Blob]] = field(default_factory=dict)
    matched_px: dict[str, int] = field(default_factory=dict)
    cut_by_border: dict[str, int] = field(default_factory=dict)
    cut_by_window: dict[str, int] = field(default_factory=dict)


def to_hsv(image_bgr: NDArray[np.uint8]) -> NDArray[np.uint8]:
    """``cv2.cvtColor(image_bgr, COLOR_BGR2HSV)`` of an (H, W, 3) image or box of one, converted
    as one long row (the conversion is per pixel; OpenCV's costs about 0.3 us per row of a
    narrow box, more than its pixels)."""
    box = np.ascontiguousarray(image_bgr)
    return cv2.cvtColor(box.reshape(1, -1, 3), cv2.COLOR_BGR2HSV).reshape(box.shape)


def threshold(hsv: NDArray[np.uint8], ranges: Sequence[HsvRange]) -> NDArray[np.uint8]:
    """Binary mask (0/255) of the pixels of ``hsv`` inside any of ``ranges``."""
    mask = cv2.inRange(hsv, np.array(ranges[0][0], np.uint8), np.array(ranges[0][1], np.uint8))
    for lo, hi in ranges[1:]:
        mask |= cv2.inRange(hsv, np.array(lo, np.uint8), np.array(hi, np.uint8))
    return mask


class PlaneThresholds:
    """The masks of :func:`threshold` for several objects' ranges in one HSV image, from its
    H, S and V planes: each channel's bounds are tested once per image (the objects share most
    of their S and V limits) and a range's mask is the AND of its three channels' masks. The
    same masks as ``cv2.inRange`` of the 3-channel image, about 20 % faster for five ranges."""

    def __init__(self, hsv: NDArray[np.uint8]) -> None:
        self._planes = cv2.split(hsv)
        self._tested: dict[tuple[int, int, int], NDArray[np.uint8]] = {}

    def _channel(self, channel: int, lo: int, hi: int) -> NDArray[np.uint8]:
        mask = self._tested.get((channel, lo, hi))
        if mask is None:
            plane = self._planes[channel]
            if hi >= 255 and lo > 0:  # lo <= x: x > lo - 1
                mask = cv2.threshold(plane, lo - 1, 255, cv2.THRESH_BINARY)[1]
            else:
                mask = cv2.inRange(plane, lo, hi)
            self._tested[(channel, lo, hi)] = mask
        return mask

    def mask(self, ranges: Sequence[HsvRange]) -> NDArray[np.uint8]:
        """Binary mask (0/255) of the pixels inside any of ``ranges``."""
        out = None
        for lo, hi in ranges:
            inside = cv2.bitwise_and(self._channel(0, lo[0], hi[0]), self._channel(1, lo[1], hi[1]))
            cv2.bitwise_and(inside, self._channel(2, lo[2], hi[2]), dst=inside)
            out = inside if out is None else cv2.bitwise_or(out, inside, dst=out)
        return out


@functools.lru_cache(maxsize=64)
def _membership_tables(
    ranges: tuple[HsvRange, ...], ramp: float, hue_ramp: float,
) -> tuple[tuple[NDArray[np.float32], NDArray[np.float32], NDArray[np.float32]], ...]:
    """Per range the (1, 256) weight tables of hue, saturation and value for ``cv2.LUT``: hue in
    (or within ``hue_ramp`` of) the range, S and V ramps around their lower limits."""
    levels = np.arange(256, dtype=np.float32)
    tables = []
    for lo, hi in ranges:
        if hue_ramp > 0.0:
            outside = np.minimum(np.mod(lo[0] - levels, 180.0), np.mod(levels - hi[0], 180.0))
            outside[lo[0]:hi[0] + 1] = 0.0
            w_h = np.clip(1.0 - outside / hue_ramp, 0.0, 1.0)
        else:
            w_h = ((levels >= lo[0]) & (levels <= hi[0])).astype(np.float32)
        w_s = np.clip((levels - (lo[1] - ramp)) * (0.5 / ramp), 0.0, 1.0) * (levels <= hi[1])
        w_v = np.clip((levels - (lo[2] - ramp)) * (0.5 / ramp), 0.0, 1.0) * (levels <= hi[2])
        tables.append(tuple(t.astype(np.float32).reshape(1, 256) for t in (w_h, w_s, w_v)))
    return tuple(tables)


def soft_membership(
    hsv: NDArray[np.uint8], ranges: Sequence[HsvRange], ramp: float, hue_ramp: float = 0.0,
) -> NDArray[np.float32]:
    """Per-pixel membership in [0, 1]: hue inside a range, saturation and value ramping from 0 at
    ``lower - ramp`` to 1 at ``lower + ramp``. Edge pixels that mix object and background get a
    fractional weight, so the centroid does not jump with the threshold (sub-pixel edges). With
    ``hue_ramp`` > 0 the hue falls off linearly to 0 at ``hue_ramp`` outside the range (circular
    hue): a pixel mixing the object with a saturated background of another hue (a red box seen
    against a blue container) keeps a partial weight instead of none."""
    h, sat, val = cv2.split(hsv)
    out = None
    for w_h, w_s, w_v in _membership_tables(tuple(ranges), float(ramp), float(hue_ramp)):
        weight = cv2.LUT(h, w_h)
        weight *= cv2.LUT(sat, w_s)
        weight *= cv2.LUT(val, w_v)
        out = weight if out is None else np.maximum(out, weight, out=out)
    return out


def blob_from_mask(mask: NDArray, offset: tuple[int, int],
                   image: NDArray[np.uint8] | None = None) -> Blob | None:
    """Centroid, area and principal axis of a mask whose top-left pixel is ``offset``: a 0/255
    uint8 mask, or float32 weights in [0, 1] (weighted moments); ``image``: the view's pixels
    under the mask, kept with the blob."""
    binary = mask.dtype == np.uint8
    m = cv2.moments(mask, binaryImage=binary)
    area = m['m00']
    if area <= 0.0:
        return None
    cu = m['m10'] / area + offset[0]
    cv = m['m01'] / area + offset[1]
    a, b, c = m['mu20'] / area, m['mu11'] / area, m['mu02'] / area
    cov = np.array([[a, b], [b, c]])
    # closed-form eigen-decomposition of the symmetric 2x2 covariance
    half_trace, root = 0.5 * (a + c), math.hypot(0.5 * (a - c), b)
    lam_major, lam_minor = max(half_trace + root, 1e-12), max(half_trace - root, 1e-12)
    theta = 0.5 * math.atan2(2.0 * b, a - c)
    a0, a1 = math.cos(theta), math.sin(theta)
    if a1 > 0 or (a1 == 0 and a0 < 0):  # canonical sign: pointing up in the image
        a0, a1 = -a0, -a1
    # the extent along the axis and the bounding box of the mask's pixels (weight >= 0.5)
    inside = (mask != 0 if binary else mask >= 0.5).view(np.uint8)
    pixels = cv2.findNonZero(inside)
    if pixels is None:
        return None
    u_min, v_min, width, height = cv2.boundingRect(pixels)
    along = pixels.reshape(-1, 2) @ np.array([a0, a1])
    shift = (offset[0] - cu) * a0 + (offset[1] - cv) * a1
    return Blob(
        centroid=np.array([cu, cv]),
        area=float(area),
        covariance=cov,
        axis=np.array([a0, a1]),
        elongation=float(math.sqrt(lam_major / lam_minor)),
        major_std=float(math.sqrt(lam_major)),
        minor_std=float(math.sqrt(lam_minor)),
        bbox=(u_min + offset[0], v_min + offset[1], width, height),
        extent=(float(along.min()) + shift - 0.5, float(along.max()) + shift + 0.5),
        coverage=mask,
        coverage_origin=(int(offset[0]), int(offset[1])),
        image=image,
    )


def _reaches(contour: NDArray[np.int32], edges: tuple[int | None, ...]) -> bool:
    """Whether ``contour``'s bounding box reaches any of the edges (first column, first row,
    end column, end row; None: no such edge)."""
    u, v, w, h = cv2.boundingRect(contour)
    first_col, first_row, end_col, end_row = edges
    return ((first_col is not None and u <= first_col)
            or (first_row is not None and v <= first_row)
            or (end_col is not None and u + w >= end_col)
            or (end_row is not None and v + h >= end_row))


class ViewSegmenter:
    """Detects the configured objects' blobs in one BGR view; reuses its buffers between calls."""

    def __init__(self, objects: Sequence[ObjectColour], config: SegmentationConfig) -> None:
        names = [o.name for o in objects]
        if len(set(names)) != len(names):
            raise ConfigError(f'object names must be unique, got {names}')
        if not objects:
            raise ConfigError('at least one object colour must be configured')
        self.objects = tuple(objects)
        self.config = config
        k = config.morphology_kernel
        self._kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (k, k)) if k > 1 else None

    def detect(self, image_bgr: NDArray[np.uint8],
               window: tuple[int, int, int, int] | None = None) -> ViewDetections:
        """Blobs of every configured object in ``image_bgr`` (H, W, 3) uint8; with ``window``
        (first row, end row, first column, end column) only the blobs inside it are searched
        (and its pixels counted)."""
        if image_bgr.ndim != 3 or image_bgr.shape[2] != 3 or image_bgr.size == 0:
            raise ImageError(f'expected an (H, W, 3) colour image, got shape {image_bgr.shape}')
        s = self.config.downscale
        height, width = image_bgr.shape[:2]
        # the window in whole coarse pixels, the same coarse pixels as the whole view's (so only
        # when the view's size is a multiple of the downscale)
        band, first_row, first_col = image_bgr, 0, 0
        if window is not None and height % s == 0 and width % s == 0:
            first_row, first_col = max(window[0] // s, 0), max(window[2] // s, 0)
            end_row = max(min(-(-window[1] // s), height // s), first_row)
            end_col = max(min(-(-window[3] // s), width // s), first_col)
            band = image_bgr[first_row * s:end_row * s, first_col * s:end_col * s]
        out = ViewDetections()
        if band.size == 0:
            out.matched_px = {o.name: 0 for o in self.objects}
            out.blobs = {o.name: [] for o in self.objects}
            return out
        if s > 1:
            small = cv2.resize(band, (band.shape[1] // s, band.shape[0] // s),
                               interpolation=cv2.INTER_AREA)
        else:
            small = band
        thresholds = PlaneThresholds(cv2.cvtColor(small, cv2.COLOR_BGR2HSV))
        # the window's edges inside the view (coarse pixels): a component that reaches one is
        # cut by the window, its centroid is not the blob's, so it is not a candidate
        inner_edges = (first_col if first_col > 0 else None, first_row if first_row > 0 else None,
                       first_col + small.shape[1] if band.shape[1] < width else None,
                       first_row + small.shape[0] if band.shape[0] < height else None)
        margin = self.config.roi_margin_px
        # every object's candidates first: their edges are matted in one pass
        candidates: list[tuple[ObjectColour, _Region]] = []
        for obj in self.objects:
            mask = thresholds.mask(obj.hsv_ranges)
            out.matched_px[obj.name] = int(cv2.countNonZero(mask)) * s * s
            out.blobs[obj.name] = []
            contours = self._components(mask, (first_col, first_row))
            if contours:
                # area of the coarse component (contour polygon plus its boundary pixels)
                areas = np.array([cv2.contourArea(c) + 0.5 * len(c) + 1.0 for c in contours])
                areas *= s * s
                for i in np.argsort(-areas)[: self.config.max_candidates]:
                    if not (obj.min_area_px <= areas[i] <= obj.max_area_px):
                        continue
                    if band is not image_bgr and _reaches(contours[i], inner_edges):
                        out.cut_by_window[obj.name] = out.cut_by_window.get(obj.name, 0) + 1
                        continue
                    candidates.append((obj, self._region(image_bgr, obj, contours[i], margin)))
        for (obj, _), blob in zip(candidates, self._blobs(image_bgr, candidates),
                                       strict=True):
            if blob is None or not (obj.min_area_px <= blob.area <= obj.max_area_px):
                continue
            if self._cut_by_border(blob, width, height):
                out.cut_by_border[obj.name] = out.cut_by_border.get(obj.name, 0) + 1
                continue
            out.blobs[obj.name].append(blob)
        for blobs in out.blobs.values():
            blobs.sort(key=lambda b: -b.area)
        return out

    def _components(self, mask: NDArray[np.uint8], origin: tuple[int, int] = (0, 0)
                     ) -> Sequence[NDArray[np.int32]]:
        """External contours (coarse pixels of the view, whose pixel ``origin`` (u, v) is the
        mask's first) of ``mask`` after opening and closing. Both are
        done in the bounding box of the mask's pixels grown by more than they reach (three
        kernel radii: the box's border then only meets zeros), which gives the contours of the
        whole mask in a fraction of the time when the colour covers a small part of the view."""
        x, y, w, h = cv2.boundingRect(mask)
        if w == 0:
            return ()
        reach = 3 * (self.config.morphology_kernel // 2) + 1
        u0, v0 = max(x - reach, 0), max(y - reach, 0)
        box = mask[v0:min(y + h + reach, mask.shape[0]), u0:min(x + w + reach, mask.shape[1])]
        if self._kernel is not None:
            box = cv2.morphologyEx(box, cv2.MORPH_OPEN, self._kernel)
            box = cv2.morphologyEx(box, cv2.MORPH_CLOSE, self._kernel)
        contours, _ = cv2.findContours(box, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE,
                                       offset=(u0 + origin[0], v0 + origin[1]))
        return contours

    def _cut_by_border(self, blob: Blob, width: int, height: int) -> bool:
        b = self.config.border_margin_px
        if b < 0:
            return False
        u0, v0, w, h = blob.bbox
        return u0 <= b or v0 <= b or u0 + w >= width - b or v0 + h >= height - b

    def _region(
        self, image_bgr: NDArray[np.uint8], obj: ObjectColour, contour: NDArray[np.int32],
        margin: int,
    ) -> _Region:
        """The full-resolution membership of one coarse component: its bounding box thresholded
        at full resolution, the pixels inside the (slightly dilated) coarse component."""
        s = self.config.downscale
        height, width = image_bgr.shape[:2]
        x, y, w, h = cv2.boundingRect(contour)
        u0, v0 = max(x * s - margin, 0), max(y * s - margin, 0)
        u1, v1 = min((x + w) * s + margin, width), min((y + h) * s + margin, height)
        hsv = to_hsv(image_bgr[v0:v1, u0:u1])
        # other pixels of the same colour in the box belong to another blob: mask them out
        support = np.zeros(hsv.shape[:2], np.uint8)
        scaled = (contour * s + (s // 2 - u0, s // 2 - v0)).astype(np.int32)
        cv2.drawContours(support, [scaled], 0, 255, thickness=cv2.FILLED)
        cv2.drawContours(support, [scaled], 0, 255, thickness=2 * (s + margin) + 1)
        ramp = self.config.edge_ramp
        if ramp > 0.0:
            weights = soft_membership(hsv, obj.hsv_ranges, ramp, self.config.hue_ramp)
            # zero outside the support (a masked AND: faster than numpy's masked assignment)
            weights = cv2.bitwise_and(weights, weights, mask=support)
        else:
            weights = cv2.bitwise_and(threshold(hsv, obj.hsv_ranges), support)
            if self.config.fill_holes:
                outlines, _ = cv2.findContours(weights, cv2.RETR_EXTERNAL,
                                               cv2.CHAIN_APPROX_NONE)
                cv2.drawContours(weights, outlines, -1, 255, thickness=cv2.FILLED)
            if self.config.linear_edges:
                weights = weights.astype(np.float32) / 255.0
        return _Region((u0, v0), support, weights, image_bgr[v0:v1, u0:u1])

    def _blobs(self, image_bgr: NDArray[np.uint8],
               candidates: Sequence[tuple[ObjectColour, _Region]]) -> list[Blob | None]:
        """The blob of each candidate region; with ``linear_edges`` all their edges matted in
        one :func:`~ts_tracker.matting.linear_coverages` call."""
        regions = [region for _, region in candidates]
        if self.config.linear_edges and regions:
            coverages = linear_coverages(
                [(r.image, r.weights) for r in regions],
                window_px=self.config.matting_window_px,
                chroma_weight=self.config.chroma_weight, shade_min=self.config.shade_min,
                shade_max=self.config.shade_max, shade_residual=self.config.shade_residual,
                background_samples=self.config.matting_background_samples)
            weights = [cv2.bitwise_and(c, c, mask=r.support)
                       for c, r in zip(coverages, regions, strict=True)]
        else:
            weights = [r.weights for r in regions]
        # the pixels too, for cues inside the silhouette (a bottle's end cap face)
        return [blob_from_mask(w, r.origin, r.image)
                for w, r in zip(weights, regions, strict=True)]


@dataclass
class _Region:
    """One candidate blob's box of the view: its first pixel (u, v), the coarse component's
    support there, the full-resolution membership (0/255 mask or float32 weights) and the
    view's pixels."""

    origin: tuple[int, int]
    support: NDArray[np.uint8]
    weights: NDArray
    image: NDArray[np.uint8]
