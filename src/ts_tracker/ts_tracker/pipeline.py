"""The tracking pipeline shared by the ``tracker`` node and the offline ``track_bag`` (no ROS).

It takes the inputs in arrival order - camera calibrations, head joint states, left and right
images with their stamps - pairs the views by stamp, waits until the head state at the image
stamp is known (interpolated between joint states; where the head moved, with the state after
them too, :meth:`HeadStateBuffer.settled`), runs :class:`StereoTracker` and feeds the
saliency estimator. Every refused input raises a :class:`~ts_tracker.errors.TrackerError` whose
message names the problem; the caller (node: throttled warning; offline: counted) drops it.
Problems found later, when a waiting pair is tracked, are collected by ``take_errors``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ts_tracker.camera_model import PinholeCamera, StereoRig
from ts_tracker.errors import (
    CameraInfoError,
    ConfigError,
    HeadStateError,
    ImageError,
    TrackerError,
    UnpairedImageError,
)
from ts_tracker.head_state import HeadStateBuffer
from ts_tracker.saliency import SaliencyConfig, SaliencyEstimator, SaliencyState
from ts_tracker.tracker import FrameResult, StereoTracker, TrackerConfig


def ns_to_seconds(ns: int) -> float:
    """Integer nanoseconds -> float seconds, computed exactly as ``stamp_to_seconds`` does for a
    builtin_interfaces/Time (so stamps of the same instant compare equal)."""
    return float(ns // 1_000_000_000) + 1e-9 * float(ns % 1_000_000_000)


@dataclass(frozen=True)
class PipelineConfig:
    tracker: TrackerConfig = field(default_factory=TrackerConfig)
    saliency: SaliencyConfig = field(default_factory=SaliencyConfig)
    head_horizon_s: float = 3.0
    max_head_extrapolation_s: float = 0.1
    max_head_error_rad: float = 0.002
    max_pending_pairs: int = 3
    pair_timeout_s: float = 1.0
    max_pair_skew_s: float = 0.0

    def __post_init__(self) -> None:
        for name in ('max_head_extrapolation_s', 'max_head_error_rad', 'max_pair_skew_s'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ConfigError(f'pipeline.{name} must be finite and >= 0, got {value}')
        if self.max_pending_pairs < 0:
            raise ConfigError(f'pipeline.max_pending_pairs must be >= 0, got '
                              f'{self.max_pending_pairs}')


@dataclass(frozen=True)
class PipelineOutput:
    """One tracked stereo pair: the frame result, the saliency after it and the head pose used."""

    frame: FrameResult
    saliency: SaliencyState
    pan: float
    tilt: float


class TrackingPipeline:
    """Stateful tracker front end: feed inputs, collect :class:`PipelineOutput` for each pair."""

    def __init__(self, config: PipelineConfig | None = None) -> None:
        self.config = config or PipelineConfig()
        self.head = self._head_buffer()
        self.saliency = SaliencyEstimator(self.config.saliency)
        self._cameras: dict[str, PinholeCamera] = {}
        self._tracker: StereoTracker | None = None
        # per camera the views waiting for the other camera's view of their instant
        self._views: dict[str, dict[int, NDArray[np.uint8]]] = {'left': {}, 'right': {}}
        self._pending: list[tuple[int, NDArray[np.uint8], NDArray[np.uint8]]] = []
        self._errors: list[TrackerError] = []
        # newest stamp (s) of the images and of the head states
        self._newest = {'image': -math.inf, 'head': -math.inf}
        self.restarts = 0  # times the stamps jumped back and the pipeline started over

    def _head_buffer(self) -> HeadStateBuffer:
        return HeadStateBuffer(self.config.head_horizon_s, self.config.max_head_extrapolation_s,
                               self.config.max_head_error_rad)

    def _restart_if_back(self, stream: str, stamp: float) -> None:
        """Start over (head states, waiting views and pairs, the tracker's and the saliency's
        memory) when ``stamp`` is more than ``pair_timeout_s`` older than the newest of its
        ``stream`` ('image' or 'head'; images lag head states by their latency, so the
        streams are not compared with each other): the stamps jumped back, a bag restarted
        (``bag_play --loop``). Kept, the last pass's head states would crowd out the new ones
        (the buffer keeps the newest ``head_horizon_s``) and every pair of the new pass but its
        last seconds would be dropped."""
        newest = self._newest[stream]
        if stamp >= newest - self.config.pair_timeout_s:
            self._newest[stream] = max(newest, stamp)
            return
        self.head = self._head_buffer()
        for waiting in self._views.values():
            waiting.clear()
        self._pending.clear()
        self.saliency.reset()
        if self._tracker is not None:
            self._tracker.reset()
        self._newest = {'image': -math.inf, 'head': -math.inf, stream: stamp}
        self.restarts += 1

    def reconfigure(self, config: PipelineConfig) -> None:
        """Take ``config`` while running (parameters set on a live node): the cameras, head
        states and waiting views and pairs stay; the tracker starts afresh with the new
        objects and settings; the saliency keeps its history unless its settings changed."""
        old, self.config = self.config, config
        self.head.horizon_s = config.head_horizon_s
        self.head.max_extrapolation_s = config.max_head_extrapolation_s
        self.head.max_error_rad = config.max_head_error_rad
        if config.saliency != old.saliency:
            self.saliency = SaliencyEstimator(config.saliency)
        if self._tracker is not None and config.tracker != old.tracker:
            self._tracker = StereoTracker(self._tracker.rig, config.tracker)

    def take_errors(self) -> list[TrackerError]:
        """Problems of pairs dropped while tracking since the last call (e.g. no head state)."""
        errors, self._errors = self._errors, []
        return errors

    @property
    def tracker(self) -> StereoTracker | None:
        return self._tracker

    def set_camera(self, side: str, camera: PinholeCamera) -> None:
        """Calibration of the ``left`` or ``right`` camera (from its CameraInfo)."""
        if side not in ('left', 'right'):
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        known = self._cameras.get(side)
        if known is not None and _same_camera(known, camera):
            return
        self._cameras[side] = camera
        if len(self._cameras) == 2:
            try:
                rig = StereoRig(self._cameras['left'], self._cameras['right'])
            except ValueError as err:
                self._tracker = None
                raise CameraInfoError(f'camera infos are not a rectified stereo pair: {err}') \
                    from err
            if self._tracker is None:
                self._tracker = StereoTracker(rig, self.config.tracker)
            else:
                self._tracker = self._tracker.with_rig(rig)

    def add_head_state(self, stamp: float, pan: float, tilt: float) -> list[PipelineOutput]:
        """A head joint state; returns the pairs that were waiting for it."""
        if not math.isfinite(stamp):
            raise HeadStateError(f'head state stamp {stamp} is not finite')
        if stamp <= 0.0:
            raise HeadStateError('head joint state has no stamp (header.stamp is 0): the head '
                                 'pose of a pair is found by the capture stamps')
        self._restart_if_back('head', stamp)
        self.head.add(stamp, pan, tilt)
        ready, waiting = [], []
        for p in self._pending:
            (ready if self.head.settled(ns_to_seconds(p[0])) else waiting).append(p)
        self._pending = waiting
        return [out for p in ready if (out := self._track(*p)) is not None]

    def add_image(
        self, side: str, stamp_ns: int, image: NDArray[np.uint8]
    ) -> list[PipelineOutput]:
        """One view at ``stamp_ns``; returns the pairs tracked as a result (0, 1 or more).

        Raises ImageError (size does not match the camera info) or CameraInfoError (no camera
        info yet); the image is dropped.
        """
        camera = self._cameras.get(side)
        if camera is None:
            raise CameraInfoError(f'no camera info for the {side} camera yet: image dropped')
        if image.ndim != 3 or image.shape[0] == 0 or image.shape[1] == 0:
            raise ImageError(f'{side} image is empty or not a colour image ({image.shape})')
        if image.shape[1] != camera.width or image.shape[0] != camera.height:
            raise ImageError(
                f'{side} image is {image.shape[1]}x{image.shape[0]} but its camera info says '
                f'{camera.width}x{camera.height}'
            )
        if stamp_ns <= 0:
            raise ImageError(f'{side} image has no stamp (header.stamp is 0): the views are '
                             'paired and their head pose found by the capture stamp')
        self._restart_if_back('image', ns_to_seconds(stamp_ns))
        stamp_ns = int(stamp_ns)
        other = 'right' if side == 'left' else 'left'
        self._drop_unpaired(stamp_ns - int(self.config.pair_timeout_s * 1e9))
        mate = self._mate(other, stamp_ns)
        if mate is None:
            self._views[side][stamp_ns] = image
            return []
        other_image = self._views[other].pop(mate)
        # the pair is the left camera's instant (its frame is the reference)
        left_stamp = stamp_ns if side == 'left' else mate
        views = {side: image, other: other_image}
        self._pending.append((left_stamp, views['left'], views['right']))
        self._pending.sort(key=lambda p: p[0])
        outputs = []
        while self._pending:
            stamp = ns_to_seconds(self._pending[0][0])
            waiting = not self.head.settled(stamp)
            if waiting and len(self._pending) <= self.config.max_pending_pairs:
                break
            out = self._track(*self._pending.pop(0))
            if out is not None:
                outputs.append(out)
        return outputs

    def _mate(self, side: str, stamp_ns: int) -> int | None:
        """The stamp of the waiting ``side`` view that pairs with a view at ``stamp_ns``: the
        same stamp, or with ``max_pair_skew_s`` the nearest within it (cameras that are not
        triggered together); None if none waits."""
        waiting = self._views[side]
        if stamp_ns in waiting:
            return stamp_ns
        skew = round(self.config.max_pair_skew_s * 1e9)
        if skew <= 0 or not waiting:
            return None
        nearest = min(waiting, key=lambda s: abs(s - stamp_ns))
        return nearest if abs(nearest - stamp_ns) <= skew else None

    def _drop_unpaired(self, horizon_ns: int) -> None:
        """Drop the views older than ``horizon_ns`` still waiting for their other view, each
        with an error that says how near the other camera's views came (views of two cameras
        that are not triggered together never share a stamp)."""
        for side, other in (('left', 'right'), ('right', 'left')):
            for old in [s for s in self._views[side] if s < horizon_ns]:
                del self._views[side][old]
                candidates = self._views[other]
                hint = ''
                if candidates:
                    nearest = min(abs(s - old) for s in candidates) * 1e-9
                    hint = (f' (the nearest {other} view is {1e3 * nearest:.1f} ms away; '
                            'pipeline.max_pair_skew_s pairs views up to that far apart)')
                self._errors.append(UnpairedImageError(
                    f'{side} image at t={ns_to_seconds(old):.3f} dropped: no {other} image at '
                    f'its stamp within {self.config.pair_timeout_s:g} s{hint}'))

    def flush(self) -> list[PipelineOutput]:
        """Track every waiting pair with the head states there are (end of a bag)."""
        pending, self._pending = self._pending, []
        return [out for p in pending if (out := self._track(*p)) is not None]

    def _track(self, stamp_ns: int, left: NDArray[np.uint8],
               right: NDArray[np.uint8]) -> PipelineOutput | None:
        stamp = ns_to_seconds(stamp_ns)
        if self._tracker is None:
            self._errors.append(CameraInfoError('no rectified stereo calibration yet: pair '
                                                'dropped'))
            return None
        try:
            pan, tilt = self.head.at(stamp)
            frame = self._tracker.process(stamp, left, right, pan, tilt)
        except HeadStateError as err:
            self._errors.append(HeadStateError(f'pair at t={stamp:.3f} dropped: {err}'))
            return None
        except TrackerError as err:
            self._errors.append(err)
            return None
        saliency = self.saliency.update(
            stamp, {n: (p.position, p.axis if p.axis_measured else None)
                    for n, p in frame.objects.items()}
        )
        return PipelineOutput(frame, saliency, pan, tilt)


def _same_camera(a: PinholeCamera, b: PinholeCamera) -> bool:
    return (a.width, a.height) == (b.width, b.height) and all(
        np.array_equal(getattr(a, k), getattr(b, k)) for k in ('K', 'D', 'R', 'P')
    )
