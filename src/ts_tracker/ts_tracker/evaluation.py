"""Accuracy of tracked bags against ``/sim/ground_truth`` (no ROS).

Measures what issue 3 asks: 3D position RMSE for objects 0.8-1.5 m from the cameras (also while
the head moves), axis error of elongated objects, detection rate of objects that are fully in
both views and not occluded, and how fast the shaken object becomes salient. Occlusion and
visibility are decided geometrically from the ground truth: each object is its bounding sphere,
projected (26 points of it) with the calibration and the head pose of the frame, and must stay
2 px from the image border; two upright objects whose bounding cylinders intersect (an object
inside a container) occlude each other.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ts_tracker.camera_model import StereoRig, invert_transform, transform_points
from ts_tracker.geometry import axis_angle_deg, quaternion_to_axis
from ts_tracker.head_kinematics import HeadGeometry, camera_poses
from ts_tracker.offline import TrackedBag

Array = NDArray[np.float64]


@dataclass
class ObjectAccuracy:
    name: str
    position_errors_m: list[float] = field(default_factory=list)
    moving_head_errors_m: list[float] = field(default_factory=list)
    axis_errors_deg: list[float] = field(default_factory=list)
    visible_frames: int = 0
    detected_visible: int = 0
    occluded_frames: int = 0
    detected_occluded: int = 0

    @staticmethod
    def _rmse(values: list[float]) -> float:
        return float(math.sqrt(np.mean(np.square(values)))) if values else math.nan

    @property
    def position_rmse_m(self) -> float:
        return self._rmse(self.position_errors_m)

    @property
    def moving_head_rmse_m(self) -> float:
        return self._rmse(self.moving_head_errors_m)

    @property
    def detection_rate(self) -> float:
        return self.detected_visible / self.visible_frames if self.visible_frames else math.nan


@dataclass(frozen=True)
class SalienceLatency:
    """Per demonstration: the moving object, when it starts being shaken and how long after that
    it became salient (NaN if never), and how often the salient object changed in the demo."""

    index: int
    moved: str
    shake_start_s: float
    latency_s: float
    flips_during_demo: int


@dataclass
class BagAccuracy:
    objects: dict[str, ObjectAccuracy]
    salience: list[SalienceLatency]
    frames: int


def _sphere_directions() -> Array:
    """Unit vectors (26, 3) to the corners, edge and face centres of a cube, scaled by 1.08 so
    that the projected points bound the projected sphere between them."""
    d = np.array([v for v in itertools.product((-1.0, 0.0, 1.0), repeat=3) if any(v)])
    return 1.08 * d / np.linalg.norm(d, axis=1, keepdims=True)


_SPHERE_DIRECTIONS = _sphere_directions()
_BORDER_MARGIN_PX = 2.0  # the tracker drops blobs that reach its border margin (1 px)


def _upright_cylinder(scale: Array, quaternion: Array) -> tuple[float, float] | None:
    """Radius and half height (m) of the vertical cylinder around an upright object of extent
    ``scale``, or None when its axis is tilted more than 10 degrees."""
    if axis_angle_deg(quaternion_to_axis(quaternion), (0.0, 0.0, 1.0)) > 10.0:
        return None
    return 0.5 * float(math.hypot(scale[0], scale[1])), 0.5 * float(scale[2])


def _nested(truth: dict[str, tuple[Array, Array]], scales: dict[str, Array]) -> set[str]:
    """Objects whose upright bounding cylinders intersect another's (an object inside or
    touching a container): the container's walls hide part of the one inside, which hides part
    of the container, whatever their centres' depths."""
    out: set[str] = set()
    for a, b in itertools.combinations(truth, 2):
        if a not in scales or b not in scales:
            continue
        ca = _upright_cylinder(scales[a], truth[a][1])
        cb = _upright_cylinder(scales[b], truth[b][1])
        if ca is None or cb is None:
            continue
        pa, pb = truth[a][0], truth[b][0]
        if (float(np.linalg.norm(pa[:2] - pb[:2])) < ca[0] + cb[0]
                and abs(float(pa[2] - pb[2])) < ca[1] + cb[1]):
            out |= {a, b}
    return out


def _visibility(
    rig: StereoRig, poses: dict[str, Array], truth: dict[str, tuple[Array, Array]],
    radii: dict[str, float], scales: dict[str, Array] | None = None,
) -> tuple[dict[str, bool], dict[str, bool], dict[str, float]]:
    """Per object: fully inside both images, occluded (discs overlap a nearer object in a view,
    or nested with another object, see :func:`_nested`), and depth in the left camera."""
    inside = {n: True for n in truth}
    occluded = {n: n in _nested(truth, scales) if scales else False for n in truth}
    depth = {}
    for camera, frame in ((rig.left, 'camera_left'), (rig.right, 'camera_right')):
        T = invert_transform(poses[frame])
        discs = {}
        for name, (p, _) in truth.items():
            pc = transform_points(T, p[None])[0]
            if frame == 'camera_left':
                depth[name] = float(pc[2])
            if pc[2] <= 0.05:
                inside[name] = False
                continue
            uv = camera.project_raw(pc[None])[0]
            # the bounding sphere's image: off the optical axis and through the lens distortion
            # it is larger than f r / z, so project points of the sphere itself
            rim = camera.project_raw(pc + radii[name] * _SPHERE_DIRECTIONS)
            r = float(np.linalg.norm(rim - uv, axis=1).max())
            discs[name] = (uv, r, pc[2])
            if (pc[2] - radii[name] <= 0.05
                    or not camera.in_image(rim, margin=_BORDER_MARGIN_PX).all()):
                inside[name] = False
        for a, (ua, ra, za) in discs.items():
            for b, (ub, rb, zb) in discs.items():
                if a != b and zb < za and np.linalg.norm(ua - ub) < ra + rb:
                    occluded[a] = True
    return inside, occluded, depth


def evaluate(bag: TrackedBag, rig: StereoRig, geometry: HeadGeometry,
             min_depth_m: float = 0.8, max_depth_m: float = 1.5,
             moving_head_rad_s: float = 0.05, elongated_ratio: float = 1.8) -> BagAccuracy:
    """Compare a bag tracked with ``keep_outputs=True`` with its ground truth."""
    truth_at = {round(t, 6): obs for t, obs in bag.ground_truth}
    scales = bag.ground_truth_scales
    radii = {n: 0.5 * float(np.linalg.norm(s)) for n, s in scales.items()}  # bounding sphere
    elongated = {n for n, s in scales.items() if s[2] >= elongated_ratio * max(s[0], s[1])}
    objects: dict[str, ObjectAccuracy] = {}
    previous: tuple[float, float, float] | None = None
    for out in bag.outputs:
        truth = truth_at.get(round(out.frame.stamp, 6))
        if truth is None:
            continue
        head_rate = 0.0
        if previous is not None and out.frame.stamp > previous[0]:
            dt = out.frame.stamp - previous[0]
            head_rate = max(abs(out.pan - previous[1]), abs(out.tilt - previous[2])) / dt
        previous = (out.frame.stamp, out.pan, out.tilt)
        poses = camera_poses(out.pan, out.tilt, geometry)
        inside, occluded, depth = _visibility(rig, poses, truth,
                                              {n: radii.get(n, 0.05) for n in truth}, scales)
        for name, (position, quaternion) in truth.items():
            acc = objects.setdefault(name, ObjectAccuracy(name))
            pose = out.frame.objects.get(name)
            if inside[name] and not occluded[name]:
                acc.visible_frames += 1
                acc.detected_visible += pose is not None
            elif inside[name]:
                acc.occluded_frames += 1
                acc.detected_occluded += pose is not None
            if pose is None or not inside[name] or occluded[name]:
                continue
            if not (min_depth_m <= depth[name] <= max_depth_m):
                continue
            error = float(np.linalg.norm(pose.position - position))
            acc.position_errors_m.append(error)
            if head_rate >= moving_head_rad_s:
                acc.moving_head_errors_m.append(error)
            if name in elongated and pose.axis_measured:
                acc.axis_errors_deg.append(axis_angle_deg(pose.axis,
                                                          quaternion_to_axis(quaternion)))
    return BagAccuracy(objects, salience_latencies(bag), len(bag.outputs))


def salience_latencies(bag: TrackedBag, rest_tolerance_m: float = 0.004) -> list[SalienceLatency]:
    """For each demonstration: the object that moves most in it, the ground-truth time its
    shaking starts (it leaves its rest position within the 2 s before the demonstration) and the
    delay until the tracker calls it salient."""
    out = []
    for seg in bag.segments:
        frames = [(t, o) for t, o in bag.ground_truth if seg.start_s <= t <= seg.end_s]
        if len(frames) < 2:
            continue
        names = list(frames[0][1])
        path = {n: sum(float(np.linalg.norm(frames[i + 1][1][n][0] - frames[i][1][n][0]))
                       for i in range(len(frames) - 1) if n in frames[i][1] and
                       n in frames[i + 1][1]) for n in names}
        moved = max(path, key=lambda n: path[n])
        before = [(t, o[moved][0]) for t, o in bag.ground_truth
                  if seg.start_s - 2.0 <= t < seg.start_s and moved in o]
        shake_start = math.nan
        for k in range(1, len(before)):
            if np.linalg.norm(before[k][1] - before[k - 1][1]) > 1e-6 and (
                    k < 2 or np.linalg.norm(before[k - 1][1] - before[k - 2][1]) <= 1e-6):
                shake_start = before[k - 1][0]  # last frame at rest before this motion
        latency = math.nan
        if math.isfinite(shake_start):
            became = [t for t, s in bag.salient if t >= shake_start and s == moved]
            if became:
                latency = became[0] - shake_start
        in_demo = [s for t, s in bag.salient if seg.start_s <= t <= seg.end_s]
        flips = sum(1 for a, b in itertools.pairwise(in_demo) if a != b)
        out.append(SalienceLatency(seg.index, moved, shake_start, latency, flips))
    return out


def format_report(name: str, accuracy: BagAccuracy) -> str:
    """Plain-text table of one bag's figures."""
    lines = [f'{name}: {accuracy.frames} stereo pairs']
    lines.append('  object  frames(0.8-1.5m)  rmse_mm  rmse_head_moving_mm'
                 '  axis_err_deg(med/p95/max)  detection(unoccluded)  detection(occluded)')
    for acc in accuracy.objects.values():
        errors = acc.axis_errors_deg
        axis = (f'{np.median(errors):.2f}/{np.percentile(errors, 95):.2f}/{np.max(errors):.2f}'
                if errors else '-')
        occl = (f'{acc.detected_occluded}/{acc.occluded_frames}' if acc.occluded_frames else '-')
        lines.append(
            f'  {acc.name:7s} {len(acc.position_errors_m):6d}  {1000 * acc.position_rmse_m:8.2f}'
            f'  {1000 * acc.moving_head_rmse_m:10.2f} (n={len(acc.moving_head_errors_m)})'
            f'  {axis:>12s}  {acc.detected_visible}/{acc.visible_frames}'
            f' = {100 * acc.detection_rate:.2f} %  {occl}'
        )
    for s in accuracy.salience:
        lines.append(f'  demo {s.index}: moved {s.moved}, salient {s.latency_s:.2f} s after the '
                     f'shake started, {s.flips_during_demo} salient changes during the demo')
    return '\n'.join(lines)
