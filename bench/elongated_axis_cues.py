"""What limits the axis of a thin elongated object (issue 3; measures and prints, never asserts).

    .venv/bin/python bench/elongated_axis_cues.py BAG [BAG ...] [--params PARAMS]
        [--object green] [--radius-m 0.02] [--length-m 0.2]

BAG: a ts_sim bag with ``/sim/ground_truth`` of an elongated object (e.g. ``make_bags
--scenario bench/scenarios/stick_cylinder.yaml``). Each bag is tracked as ``ts_track`` does
(with PARAMS); per frame in which the object is seen in both views, against the ground truth:

1. The tracker's own image axis: the angle (deg) of each view's blob axis (``Blob.axis``, raw
   pixels) from the image of the true 3D axis, and left minus right. The planes through the two
   image axes meet at a few degrees only (the baseline seen from a metre), so the left-right
   difference, not either view's error, is what the 3D axis' component in depth is made of: its
   scatter is the noise floor of any axis built from the two image axes.
2. The perspective taper: the silhouette's width across the true image axis (the soft
   membership summed along 0.25 px samples) at 29 points over the middle 70 % of the true
   length; a cylinder's width falls as 1 / distance, so the slope of log(width) along the axis
   is -sin(elevation) / distance. Printed: the elevation (deg) that the measured slope gives
   minus the one the true pose gives, per view, for frames tilted 75-90 deg (lying along the
   baseline, where the two image axes say nothing about the elevation). Measured at the TRUE
   image axis, so it is the best such a cue can do.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import cv2
import numpy as np

from ts_tracker import tracker as tracker_module
from ts_tracker.config import load_parameters, pipeline_config_from_parameters
from ts_tracker.geometry import quaternion_to_axis
from ts_tracker.head_kinematics import camera_poses
from ts_tracker.offline import track_bag
from ts_tracker.segmentation import ViewSegmenter, soft_membership

BINS = ((0.0, 40.0), (40.0, 75.0), (75.0, 90.1))
SIDES = ('camera_left', 'camera_right')


def _signed_deg(a: np.ndarray, b: np.ndarray) -> float:
    """Signed angle from image direction ``b`` to ``a`` (deg, modulo 180, in -90..90)."""
    angle = math.degrees(math.atan2(a[0] * b[1] - a[1] * b[0], float(a @ b)))
    return (angle + 90.0) % 180.0 - 90.0


def measure(bag: Path, flat: dict, name: str, radius_m: float, length_m: float
            ) -> tuple[np.ndarray, np.ndarray]:
    """Rows (tilt, left error, right error) of the image axes, and rows (tilt, left, right
    elevation error of the taper) of ``bag``."""
    config = pipeline_config_from_parameters(flat)
    truth = {round(t, 6): frame for t, frame in track_bag(bag, config).ground_truth}
    obj = next((o for o in config.tracker.objects if o.name == name), None)
    if obj is None:
        raise SystemExit(f'elongated_axis_cues: no object {name!r} in the tracker configuration')
    blobs: list[list] = []
    axis_rows: list[tuple[float, float, float]] = []
    taper_rows: list[tuple[float, float, float]] = []
    detect, process = ViewSegmenter.detect, tracker_module.StereoTracker.process

    def detecting(self, image, window=None):
        views = detect(self, image, window)
        blobs.append(views.blobs.get(name, []))
        return views

    def processing(self, stamp, left, right, pan, tilt):
        first = len(blobs)
        out = process(self, stamp, left, right, pan, tilt)
        frame = truth.get(round(stamp, 6))
        seen = blobs[first:first + 2]
        if frame is None or name not in frame or len(seen) < 2 or not all(seen):
            return out
        position, q = frame[name]
        axis = quaternion_to_axis(q)
        tilt_deg = math.degrees(math.acos(min(1.0, abs(float(axis[2])))))
        poses = camera_poses(pan, tilt, config.tracker.geometry)
        axis_errors, taper_errors = [], []
        for side, image, view_blobs in zip(SIDES, (left, right), seen, strict=True):
            camera = self.rig.left if side == 'camera_left' else self.rig.right
            T = poses[side]
            centre = T[:3, 3]
            s = np.linspace(-0.35 * length_m, 0.35 * length_m, 29)
            points = ((position[None] + s[:, None] * axis[None]) - centre) @ T[:3, :3]
            pixels = camera.project_raw(points)
            direction = pixels[-1] - pixels[0]
            direction /= np.linalg.norm(direction)
            axis_errors.append(_signed_deg(view_blobs[0].axis, direction))
            across = np.array([-direction[1], direction[0]])
            offsets = np.arange(-25.0, 25.01, 0.25)
            samples = pixels[:, None, :] + offsets[None, :, None] * across
            membership = soft_membership(cv2.cvtColor(image, cv2.COLOR_BGR2HSV), obj.hsv_ranges,
                                         config.tracker.segmentation.edge_ramp,
                                         config.tracker.segmentation.hue_ramp)
            widths = cv2.remap(membership, samples[..., 0].astype(np.float32),
                               samples[..., 1].astype(np.float32), cv2.INTER_LINEAR).sum(1) * 0.25
            distance = float(np.linalg.norm(position - centre))
            sight = (position - centre) / distance
            elevation = math.asin(float(np.clip(axis @ sight, -1.0, 1.0)))
            measured = np.polyfit(s, np.log(np.maximum(widths, 1e-3)), 1)[0]
            predicted = np.polyfit(s, np.log(1.0 / np.linalg.norm(points, axis=1)), 1)[0]
            # d slope / d elevation = -cos(elevation) / distance
            per_rad = math.cos(elevation) / distance
            taper_errors.append(math.degrees((predicted - measured) / per_rad))
        axis_rows.append((tilt_deg, *axis_errors))
        if tilt_deg >= 75.0 and radius_m > 0.0:
            taper_rows.append((tilt_deg, *taper_errors))
        return out

    ViewSegmenter.detect, tracker_module.StereoTracker.process = detecting, processing
    try:
        track_bag(bag, config)
    finally:
        ViewSegmenter.detect, tracker_module.StereoTracker.process = detect, process
    return np.array(axis_rows).reshape(-1, 3), np.array(taper_rows).reshape(-1, 3)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('bags', nargs='+', type=Path)
    parser.add_argument('--params', type=Path, default=None)
    parser.add_argument('--object', default='green')
    parser.add_argument('--radius-m', type=float, default=0.02)
    parser.add_argument('--length-m', type=float, default=0.2)
    args = parser.parse_args()
    flat = load_parameters(args.params) if args.params else {}
    for bag in args.bags:
        axes, taper = measure(bag, flat, args.object, args.radius_m, args.length_m)
        print(f'{bag}: {len(axes)} pairs with {args.object} in both views')
        for lo, hi in BINS:
            sel = axes[(axes[:, 0] >= lo) & (axes[:, 0] < hi)]
            if len(sel) < 3:
                continue
            diff = sel[:, 1] - sel[:, 2]
            print(f'  image axis, tilt {lo:.0f}-{hi:.0f} deg ({len(sel)}): left '
                  f'{sel[:, 1].mean():+.3f} +- {sel[:, 1].std():.3f}, right {sel[:, 2].mean():+.3f}'
                  f' +- {sel[:, 2].std():.3f}, left - right {diff.mean():+.3f} +- '
                  f'{diff.std():.3f} deg')
        if len(taper) >= 3:
            both = taper[:, 1:].mean(1)
            print(f'  taper at the true axis, tilt 75-90 deg ({len(taper)}): elevation error '
                  f'left {taper[:, 1].mean():+.2f} +- {taper[:, 1].std():.2f}, right '
                  f'{taper[:, 2].mean():+.2f} +- {taper[:, 2].std():.2f}, both views averaged '
                  f'{both.mean():+.2f} +- {both.std():.2f} deg')


if __name__ == '__main__':
    main()
