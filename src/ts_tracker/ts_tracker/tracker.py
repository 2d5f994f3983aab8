"""The stereo colour tracker core: a stereo pair and the head pose in, object poses in world out.

Used alike by the ``tracker`` node and by the offline :mod:`ts_tracker.offline` (``ts_track``,
the selector's ``ts_select`` on image bags). No ROS here.

Per frame: segment both views (:mod:`ts_tracker.segmentation`), pair and triangulate each
object's blobs (:mod:`ts_tracker.stereo`), transform the centre and the principal axis from the
left rectified frame to ``world`` with the head pose at the image stamp
(:mod:`ts_tracker.head_kinematics`). An object seen in one view only is not reported. The axis
sign follows docs/topics.md: upwards when first seen, then continuous over time; objects that are
not elongated keep their last axis (world z until one was measured).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ts_tracker.bottle_ends import BottleEnds
from ts_tracker.bottle_prior import BottleModel, BottlePrior
from ts_tracker.camera_model import PinholeCamera, StereoRig
from ts_tracker.errors import ConfigError, ImageError
from ts_tracker.geometry import axis_to_quaternion
from ts_tracker.head_kinematics import DEFAULT_GEOMETRY, HeadGeometry, camera_poses
from ts_tracker.segmentation import (
    ObjectColour,
    SegmentationConfig,
    ViewDetections,
    ViewSegmenter,
)
from ts_tracker.shape_prior import ShapeModel, ShapePrior
from ts_tracker.stereo import RectifiedBlob, StereoConfig, StereoMatcher, rectify_blobs

Array = NDArray[np.float64]

# Default colours of the bundled bags' objects (OpenCV HSV: H 0..179). Red wraps around H = 0.
DEFAULT_OBJECTS: tuple[ObjectColour, ...] = (
    ObjectColour('red', (((0, 120, 60), (8, 255, 255)), ((170, 120, 60), (179, 255, 255))),
                 rgba=(0.9, 0.1, 0.1, 1.0)),
    ObjectColour('green', (((45, 100, 50), (80, 255, 255)),), rgba=(0.1, 0.8, 0.2, 1.0)),
    ObjectColour('blue', (((100, 120, 50), (128, 255, 255)),), rgba=(0.1, 0.3, 0.9, 1.0)),
    ObjectColour('yellow', (((20, 120, 80), (35, 255, 255)),), rgba=(0.95, 0.85, 0.1, 1.0)),
)


@dataclass(frozen=True)
class TrackerConfig:
    """Everything the tracker core needs besides the calibration."""

    objects: tuple[ObjectColour, ...] = DEFAULT_OBJECTS
    segmentation: SegmentationConfig = field(default_factory=SegmentationConfig)
    stereo: StereoConfig = field(default_factory=StereoConfig)
    geometry: HeadGeometry = DEFAULT_GEOMETRY

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(o.name for o in self.objects)


def objects_from_mapping(spec: Mapping[str, Any]) -> tuple[ObjectColour, ...]:
    """Object colours from a mapping ``{name: {hsv_ranges: [[h,s,v,h,s,v], ...], min_area_px,
    max_area_px, min_elongation, rgba, shape, size_m, profile}}`` (as in config/tracker.yaml)."""
    objects = []
    for name, entry in spec.items():
        if not isinstance(entry, Mapping) or 'hsv_ranges' not in entry:
            raise ConfigError(f'object {name!r} needs an hsv_ranges list')
        ranges = []
        for r in entry['hsv_ranges']:
            values = [int(v) for v in r]
            if len(values) != 6:
                raise ConfigError(f'object {name!r}: an HSV range is 6 numbers h,s,v,h,s,v; '
                                  f'got {r}')
            ranges.append((tuple(values[:3]), tuple(values[3:])))
        kwargs = {k: float(entry[k]) for k in ('min_area_px', 'max_area_px', 'min_elongation')
                  if k in entry}
        if 'rgba' in entry:
            kwargs['rgba'] = tuple(float(v) for v in entry['rgba'])
        if 'shape' in entry:
            kwargs['shape'] = str(entry['shape'])
        if 'size_m' in entry:
            kwargs['size_m'] = tuple(float(v) for v in entry['size_m'])
        if 'profile' in entry:
            kwargs['profile'] = tuple(float(v) for v in entry['profile'])
        objects.append(ObjectColour(str(name), tuple(ranges), **kwargs))
    return tuple(objects)


def objects_to_mapping(objects: Sequence[ObjectColour]) -> dict[str, dict[str, Any]]:
    """Inverse of :func:`objects_from_mapping`."""
    return {
        o.name: {
            'hsv_ranges': [[*lo, *hi] for lo, hi in o.hsv_ranges],
            'min_area_px': o.min_area_px,
            'max_area_px': o.max_area_px,
            'min_elongation': o.min_elongation,
            'rgba': list(o.rgba),
            'shape': o.shape,
            'size_m': list(o.size_m),
            'profile': list(o.profile),
        }
        for o in objects
    }


@dataclass(frozen=True)
class ObjectPose:
    """One tracked object in world: centre (3,) m, unit principal axis (3,), quaternion (x, y,
    z, w) whose local z is that axis, and whether the axis was measured in this frame."""

    position: Array
    axis: Array
    quaternion: Array
    axis_measured: bool


@dataclass
class FrameResult:
    """What one stereo pair gave: poses per seen object, and per object why it was not seen."""

    stamp: float
    objects: dict[str, ObjectPose]
    missing: dict[str, str]

    def observations(self) -> dict[str, tuple[Array, Array]]:
        """{name: (position, quaternion)}, the layout of conversions.observations_to_markers."""
        return {n: (p.position, p.quaternion) for n, p in self.objects.items()}


class StereoTracker:
    """Tracks the configured coloured objects in rectified stereo pairs (keeps axis continuity)."""

    def __init__(self, rig: StereoRig, config: TrackerConfig | None = None) -> None:
        self.config = config or TrackerConfig()
        self.rig = rig
        self._segmenter = ViewSegmenter(self.config.objects, self.config.segmentation)
        self._matcher = StereoMatcher(rig, self.config.stereo)
        self._priors: dict[str, ShapePrior | BottlePrior] = {}
        self._bottle_ends: dict[str, BottleEnds] = {}
        for o in self.config.objects:
            if o.shape == 'bottle':
                model = BottleModel(o.size_m[0], o.size_m[2], tuple(o.profile))
                self._priors[o.name] = BottlePrior(
                    model, rig, self.config.stereo.axis_elevation_std_deg)
                self._bottle_ends[o.name] = BottleEnds(
                    model, rig, cap_face=self.config.stereo.end_cap_face,
                    cap_min_contrast=self.config.stereo.end_cap_min_contrast,
                    tip_px=self.config.stereo.end_tip_px,
                    tip_scale_std=self.config.stereo.end_tip_scale_std,
                    tip_bias_px=self.config.stereo.end_tip_bias_px)
            elif o.shape != 'none':
                self._priors[o.name] = ShapePrior(ShapeModel(o.shape, tuple(o.size_m)), rig)
        self._last_axis: dict[str, Array] = {}
        # left rectified -> left optical frame
        self._R_optical_rect = rig.left.R.T
        (rows_left, cols_left), (rows_right, cols_right) = _shift(rig.left), _shift(rig.right)
        self._shift = (rows_left + rows_right, cols_left + cols_right)

    def with_rig(self, rig: StereoRig) -> StereoTracker:
        """A tracker with the same configuration and axis history for a new calibration."""
        other = StereoTracker(rig, self.config)
        other._last_axis = dict(self._last_axis)
        return other

    def reset(self) -> None:
        self._last_axis.clear()
        for prior in self._priors.values():
            prior.reset()
        for ends in self._bottle_ends.values():
            ends.reset()

    def process(
        self, stamp: float, left_bgr: NDArray[np.uint8], right_bgr: NDArray[np.uint8],
        pan: float, tilt: float,
    ) -> FrameResult:
        """Track one stereo pair taken at ``stamp`` with the head at ``pan``, ``tilt`` (rad)."""
        for side, image in (('left', left_bgr), ('right', right_bgr)):
            if image.shape[:2] != (self.rig.left.height, self.rig.left.width):
                raise ImageError(
                    f'{side} image is {image.shape[1]}x{image.shape[0]} but the calibration is '
                    f'{self.rig.left.width}x{self.rig.left.height}'
                )
        views_left = self._segmenter.detect(left_bgr)
        window = self._right_window(views_left)
        views_right = self._segmenter.detect(right_bgr, window)
        T_world_left = camera_poses(pan, tilt, self.config.geometry)['camera_left']
        R_world_rect = T_world_left[:3, :3] @ self._R_optical_rect
        objects: dict[str, ObjectPose] = {}
        missing: dict[str, str] = {}
        # the blobs of the objects seen in both views, each view rectified in one call
        seen = [o.name for o in self.config.objects
                if views_left.blobs.get(o.name) and views_right.blobs.get(o.name)]
        rectified_left = _rectified(self.rig.left, views_left, seen)
        rectified_right = _rectified(self.rig.right, views_right, seen)
        for obj in self.config.objects:
            bl = views_left.blobs.get(obj.name, [])
            br = views_right.blobs.get(obj.name, [])
            if not bl or not br:
                side = 'both views' if not bl and not br else ('left' if not bl else 'right')
                matched = views_left.matched_px[obj.name] + views_right.matched_px[obj.name]
                cut = (views_left.cut_by_border.get(obj.name, 0)
                       + views_right.cut_by_border.get(obj.name, 0))
                if bl and views_right.cut_by_window.get(obj.name):
                    # only a blob that crosses the right view's search window: off the rows
                    missing[obj.name] = 'no epipolar-consistent blob pair'
                    continue
                if bl and window is not None and views_right.matched_px[obj.name] == 0:
                    missing[obj.name] = "no blob in the right view's search window"
                    continue
                if matched == 0:
                    reason = 'colour matches nothing'
                elif cut:
                    reason = 'blob cut by the image border'
                else:
                    reason = 'no blob of valid size'
                missing[obj.name] = f'{reason} in {side}'
                continue
            others = tuple([b.bbox for name, found in views.blobs.items() if name != obj.name
                            for b in found] for views in (views_left, views_right))
            measurement = self._matcher.match(
                rectified_left[obj.name], rectified_right[obj.name],
                obj.min_elongation, self._priors.get(obj.name), R_world_rect[2],
                self._bottle_ends.get(obj.name), others,
            )
            if measurement is None:
                missing[obj.name] = 'no epipolar-consistent blob pair'
                continue
            position = R_world_rect @ measurement.position + T_world_left[:3, 3]
            previous = self._last_axis.get(obj.name)
            if measurement.axis is not None:
                axis = R_world_rect @ measurement.axis
                reference = previous if previous is not None else np.array([0.0, 0.0, 1.0])
                if float(np.dot(axis, reference)) < 0.0:
                    axis = -axis
                measured = True
            else:
                axis = previous if previous is not None else np.array([0.0, 0.0, 1.0])
                measured = False
            self._last_axis[obj.name] = axis
            objects[obj.name] = ObjectPose(position, axis, axis_to_quaternion(axis), measured)
        return FrameResult(stamp, objects, missing)

    def _right_window(self, views_left: ViewDetections) -> tuple[int, int, int, int] | None:
        """The raw rows and columns (first row, end row, first column, end column) of the right
        view that can hold a blob matching one of the left view's, or None (the whole view). A
        rectified rig images a point on the same rectified row in both views, and in the right
        view by its disparity (in the matcher's range, from the working depths) further left;
        raw pixels differ from rectified ones by at most ``_shift`` (rows, columns) summed over
        the views, and matched centroids' rows by the epipolar tolerance."""
        stereo = self.config.stereo
        blobs = [b for found in views_left.blobs.values() for b in found]
        if not stereo.right_search_window or not blobs:
            return None
        top = min(b.bbox[1] for b in blobs)
        bottom = max(b.bbox[1] + b.bbox[3] for b in blobs)
        left = min(b.bbox[0] for b in blobs)
        right = max(b.bbox[0] + b.bbox[2] for b in blobs)
        # plus two coarse pixels for the coarse components' rounding and morphology, and 4 px
        # for an object's points beyond its centroid's depth
        spare = 2.0 + 2 * self.config.segmentation.downscale
        rows = (self._shift[0] + stereo.epipolar_tolerance_px + spare
                + 2.0 * stereo.epipolar_fraction * max(b.minor_std for b in blobs))
        cols = self._shift[1] + spare + 4.0
        return (max(math.floor(top - rows), 0), math.ceil(bottom + rows),
                max(math.floor(left - self._matcher.disparity_range[1] - cols), 0),
                math.ceil(right - self._matcher.disparity_range[0] + cols))


def _shift(camera: PinholeCamera, step_px: int = 8) -> tuple[float, float]:
    """The most that rectification moves a raw pixel's row and column (px), over a grid of
    the image."""
    u, v = np.meshgrid(np.arange(0, camera.width + 1, step_px, dtype=float),
                       np.arange(0, camera.height + 1, step_px, dtype=float))
    raw = np.column_stack([u.ravel(), v.ravel()])
    moved = np.abs(camera.rectify_point(raw) - raw).max(axis=0)
    return float(moved[1]), float(moved[0])


def _rectified(camera: PinholeCamera, views: ViewDetections, names: Sequence[str]
               ) -> dict[str, list[RectifiedBlob]]:
    """:func:`~ts_tracker.stereo.rectify_blobs` of the blobs of the objects ``names`` of one
    view, in one call (each point is rectified on its own: the same as one call per object)."""
    blobs = [b for name in names for b in views.blobs[name]]
    rectified = iter(rectify_blobs(camera, blobs))
    return {name: [next(rectified) for _ in views.blobs[name]] for name in names}


def config_with_objects(config: TrackerConfig, objects: Sequence[ObjectColour]) -> TrackerConfig:
    """``config`` with another object list."""
    return replace(config, objects=tuple(objects))
