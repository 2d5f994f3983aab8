"""Experiment for issue 3: does the bottle body's perspective taper measure its elevation?

    .venv/bin/python bench/bottle_taper.py BAG
    .venv/bin/python bench/bottle_taper.py --renders {plain,noise,jpeg} [--poses 60]

A bottle lying along the baseline tilted towards the cameras by the elevation el has one end of
its cylindrical body nearer than the other, so its silhouette narrows towards the far end: the
width w is proportional to 1 / depth, and 1 / depth is affine in the image position along the
axis, so w(u) is affine in u with a relative slope of about -tan(el) / fx per pixel, with its
sign, in each view independently (0.17 px of width over the body's 50 px for 3 deg at 1 m).
Per tipped frame (tilt >= 60 deg) and view, from the tracker's matted coverage of the bottle
(``config/objects/pour.yaml``): the coverage integrated across the TRUE image axis at stations
along the body (12-88 % of its height), whose relative slope is compared with that of a cylinder
of the body's radius at elevations around the true one (exact contour generators, projected
through the raw camera model), so the figures are what the cue gives with the geometry known.
Printed: the elevation error of the taper per view (the grid's nearest slope) and of the two
views' mean against the tracker's own, and how far a linear reading of the slope is from the
grid's. An earlier form of the cue (membership slabs, bundled bag) is in docs/tracker.md.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import cv2
import numpy as np
from bottle_budget import tipped_experiment, tracked_tipped_frames

from ts_sim.shapes import BOTTLE_CENTROID
from ts_tracker import segmentation as segmentation_module
from ts_tracker.camera_model import PinholeCamera, StereoRig, invert_transform, transform_points
from ts_tracker.config import load_parameters, pipeline_config_from_parameters

PARAMS = Path(__file__).resolve().parents[1] / 'src/ts_tracker/config/objects/pour.yaml'
RADIUS, HEIGHT, BODY = 0.0325, 0.2, 0.62  # the bundled bottle (m; body height fraction)
GRID = np.radians(np.arange(-20.0, 20.001, 0.1))
STATIONS = np.linspace(0.12, 0.88, 24) * BODY * HEIGHT  # heights above the bottom (m)


def generator_widths(camera: PinholeCamera, bottom: np.ndarray, axes: np.ndarray,
                     points: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """(K, S): the width of a cylinder of RADIUS from ``bottom`` along each of ``axes`` (K, 3)
    (camera frame) across the raw image lines through ``points`` (S, 2) along ``normals``."""
    out = np.empty((len(axes), len(points)))
    for k, a in enumerate(axes):
        stations = bottom + STATIONS[:, None] * a  # (S, 3)
        d = stations - (stations @ a)[:, None] * a  # eye (origin) to axis, perpendicular
        dist = np.linalg.norm(d, axis=1, keepdims=True)
        n = d / dist
        b = np.cross(a, n)
        sideways = RADIUS * np.sqrt(1.0 - (RADIUS / dist) ** 2)
        ends = []
        for sign in (1.0, -1.0):
            q = stations - (RADIUS ** 2 / dist) * n + sign * sideways * b
            p0 = camera.project_raw(q - 0.01 * a)
            p1 = camera.project_raw(q + 0.01 * a)
            # where the generator's image (locally a line) crosses each measuring line
            direction = p1 - p0
            # solve p0 + lam direction = point + t normal for t
            det = direction[:, 0] * (-normals[:, 1]) - direction[:, 1] * (-normals[:, 0])
            rhs = points - p0
            t = (direction[:, 0] * rhs[:, 1] - direction[:, 1] * rhs[:, 0]) / det
            ends.append(t)
        out[k] = np.abs(ends[0] - ends[1])
    return out


def measured_widths(coverage: np.ndarray, origin: tuple[int, int], points: np.ndarray,
                    normals: np.ndarray, reach: float) -> np.ndarray:
    t = np.arange(-reach, reach, 0.25) + 0.125
    u = points[:, 0:1] - origin[0] + t[None, :] * normals[:, 0:1]
    v = points[:, 1:2] - origin[1] + t[None, :] * normals[:, 1:2]
    scale = 1.0 / 255.0 if coverage.dtype == np.uint8 else 1.0
    samples = cv2.remap(np.ascontiguousarray(coverage, dtype=np.float32), u.astype(np.float32),
                        v.astype(np.float32), cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                        borderValue=0)
    return samples.sum(axis=1) * 0.25 * scale


def relative_slope(widths: np.ndarray) -> np.ndarray:
    x = np.arange(widths.shape[-1], dtype=float)
    x -= x.mean()
    return (widths @ x) / (x @ x) / widths.mean(axis=-1)


def measure(source, rig: StereoRig) -> np.ndarray:
    config = pipeline_config_from_parameters(load_parameters(PARAMS)).tracker
    segmenter = segmentation_module.ViewSegmenter(config.objects, config.segmentation)
    rows = []
    for left, right, poses, position, axis, error in tracked_tipped_frames(source, rig, PARAMS):
        row = [error]
        for image, camera, frame in ((left, rig.left, 'camera_left'),
                                     (right, rig.right, 'camera_right')):
            row += _view(segmenter, image, camera, poses[frame], position, axis)
        if len(row) == 5:
            rows.append(row)
    return np.array(rows)


def _view(segmenter, image, camera: PinholeCamera, T_world_camera, position, axis):
    blobs = segmenter.detect(image).blobs.get('green')
    if not blobs:
        return []
    coverage, origin = blobs[0].coverage, blobs[0].coverage_origin
    T = invert_transform(T_world_camera)
    ref = transform_points(T, position[None])[0]
    a = T[:3, :3] @ axis
    bottom = ref - BOTTLE_CENTROID * HEIGHT * a
    stations = bottom + STATIONS[:, None] * a
    points = camera.project_raw(stations)
    ahead = camera.project_raw(stations + 0.005 * a)
    along = (ahead - points) / np.linalg.norm(ahead - points, axis=1, keepdims=True)
    normals = np.column_stack([-along[:, 1], along[:, 0]])
    radius_px = RADIUS * camera.fx / float(ref[2])
    widths = measured_widths(coverage, origin, points, normals, 1.6 * radius_px + 4.0)
    # candidate axes: the true one turned towards the line of sight by GRID about the reference
    sight = ref / np.linalg.norm(ref)
    across = a - float(a @ sight) * sight
    across /= np.linalg.norm(across)
    el = math.atan2(float(a @ sight), float(a @ across))
    axes = np.cos(el + GRID)[:, None] * across + np.sin(el + GRID)[:, None] * sight
    bottoms = ref - BOTTLE_CENTROID * HEIGHT * axes
    predicted = np.stack([generator_widths(camera, bottoms[k], axes[k:k + 1], points, normals)[0]
                          for k in range(len(GRID))])
    tau = relative_slope(widths)
    taus = relative_slope(predicted)
    best = int(np.argmin(np.abs(taus - tau)))
    zero = int(np.argmin(np.abs(GRID)))
    sensitivity = (taus[zero + 10] - taus[zero - 10]) / 2.0  # per deg (GRID steps of 0.1)
    return [math.degrees(GRID[best]), (tau - taus[zero]) / sensitivity]


def report(rows: np.ndarray) -> None:
    print(f'{len(rows)} tipped frames (tilt >= 60 deg)')
    errors = {'tracker': rows[:, 0], 'taper left': rows[:, 1], 'taper right': rows[:, 3],
              'taper, mean of the views': 0.5 * (rows[:, 1] + rows[:, 3])}
    for name, values in errors.items():
        a = np.abs(values)
        print(f'  elevation, {name}: mean {np.mean(values):+.2f}, |error| median '
              f'{np.median(a):.2f}, p95 {np.percentile(a, 95):.2f} deg, {int((a > 3.0).sum())} '
              f'frames > 3 deg')
    print(f'  correlation of the views\' taper errors: '
          f'{np.corrcoef(rows[:, 1], rows[:, 3])[0, 1]:.2f}; linear reading of the left slope '
          f'against the grid: median |difference| {np.median(np.abs(rows[:, 2] - rows[:, 1])):.2f}'
          f' deg')


def main() -> int:
    return tipped_experiment('bottle_taper', __doc__.splitlines()[0], PARAMS, measure, report)


if __name__ == '__main__':
    sys.exit(main())
