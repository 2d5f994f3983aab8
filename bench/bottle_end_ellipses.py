"""Experiment for issue 3: do the bottle's end ellipses measure its elevation? (measures, prints)

    .venv/bin/python bench/bottle_end_ellipses.py BAG
    .venv/bin/python bench/bottle_end_ellipses.py --renders {plain,noise,jpeg} [--poses 60]

The tipped bottle's axis error is all elevation (its tilt towards the cameras; the rest of the
error has p95 0.25-0.53 deg on the five pour bags, ``bench/bottle_budget.py``), and more than
half of its errors above 3 deg have the elevation's sign flipped. A cue that has the sign: each
end of the silhouette is the outer half of the projected rim circle, an ellipse whose semi-axis
along the image axis is e = R |sin(elevation of that view)| (R the rim radius in px), and the
two views' elevations differ by the angle the baseline subtends (about 5.7 deg at 1 m), so the
two views' e of one end give the elevation with its sign (|sin(el + d/2)| against |sin(el -
d/2)|), independently of the disparity.

Per tipped frame (tilt >= 60 deg) and view, from the tracker's matted coverage of the bottle
(``config/objects/pour.yaml``): ``ts_tracker.bottle_ends.end_bulge`` (the coverage integrated
along lines parallel to the image axis, |t| <= 0.8 R across, fitted with s_c + e sqrt(1 -
(t / R)^2) + k t) along the TRUE image axis from the middle of the true ends, with R from the
true depth. So the
figures are what the cue gives with the geometry known, an upper bound of what a tracker gets.
Printed: the fitted e against the true one per end and view; the elevation that fits the two
bottom-end e's alone (grid search, 0.1 deg), and that fit combined with the tracker's own
elevation (weights: e 0.7 px, tracker 5 deg), against the tracker's. The tracker itself uses the
cue since 5d0e055 (``ts_tracker.bottle_ends``, along its own estimate of the axis); for the
two-cue axis alone set ``stereo.end_ellipse_max_deg: 0`` in the parameter file.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from bottle_budget import tipped_experiment, tracked_tipped_frames

from ts_sim.shapes import BOTTLE_CENTROID
from ts_tracker import segmentation as segmentation_module
from ts_tracker.bottle_ends import end_bulge
from ts_tracker.camera_model import PinholeCamera, StereoRig, invert_transform, transform_points
from ts_tracker.config import load_parameters, pipeline_config_from_parameters

PARAMS = Path(__file__).resolve().parents[1] / 'src/ts_tracker/config/objects/pour.yaml'
RADIUS, HEIGHT, NECK = 0.0325, 0.2, 0.36  # the bundled bottle (m; neck radius fraction)
GRID = np.radians(np.arange(-25.0, 25.001, 0.1))


def measure(source, rig: StereoRig) -> np.ndarray:
    """Rows per tipped frame: the tracker's elevation error (deg), then per view (left, right)
    and end (bottom, top): fitted e, true e, R (px), true elevation of that view at that end
    (deg)."""
    config = pipeline_config_from_parameters(load_parameters(PARAMS)).tracker
    segmenter = segmentation_module.ViewSegmenter(config.objects, config.segmentation)
    rows = []
    for left, right, poses, position, axis, error in tracked_tipped_frames(source, rig, PARAMS):
        bottom = position - BOTTLE_CENTROID * HEIGHT * axis
        top = bottom + HEIGHT * axis
        row = [error]
        for image, camera, frame in ((left, rig.left, 'camera_left'),
                                     (right, rig.right, 'camera_right')):
            row += _view(segmenter, image, camera, poses[frame], bottom, top, axis)
        if len(row) == 17:
            rows.append(row)
    return np.array(rows)


def _view(segmenter, image: np.ndarray, camera: PinholeCamera, T_world_camera,
          bottom: np.ndarray, top: np.ndarray, axis: np.ndarray) -> list[float]:
    blobs = segmenter.detect(image).blobs.get('green')
    if not blobs:
        return []
    coverage, origin = blobs[0].coverage, blobs[0].coverage_origin
    ends_camera = transform_points(invert_transform(T_world_camera), np.array([bottom, top]))
    ends = camera.project_raw(ends_camera)
    image_axis = ends[1] - ends[0]
    length = float(np.linalg.norm(image_axis))
    image_axis /= length
    centre = 0.5 * (ends[0] + ends[1])
    eye = T_world_camera[:3, 3]
    out = []
    for k, (end, radius, outward) in enumerate(((bottom, RADIUS, -1.0),
                                                (top, NECK * RADIUS, 1.0))):
        radius_px = radius * camera.fx / float(ends_camera[k, 2])
        fit = end_bulge(coverage, origin, centre, outward * image_axis, radius_px,
                        0.5 * length + 3.0 * radius_px + 6.0)
        e = fit[1] if fit is not None else math.nan
        sight = (end - eye) / np.linalg.norm(end - eye)
        out += [e, radius_px * abs(float(axis @ sight)), radius_px,
                math.degrees(math.asin(float(axis @ sight)))]
    return out


def report(rows: np.ndarray) -> None:
    print(f'{len(rows)} tipped frames (tilt >= 60 deg)')
    for name, i in (('left bottom', 1), ('left top', 5), ('right bottom', 9), ('right top', 13)):
        error = rows[:, i] - rows[:, i + 1]
        print(f'  {name}: e fitted - true {error.mean():+.2f} +- {error.std():.2f} px '
              f'(true e {rows[:, i + 1].min():.2f}-{rows[:, i + 1].max():.2f} px), correlation '
              f'{np.corrcoef(rows[:, i], rows[:, i + 1])[0, 1]:.2f}')
    errors: dict[str, list[float]] = {'tracker': [], 'bottom-end e alone': [],
                                      'e combined with the tracker': []}
    for row in rows:
        e_left, radius_left, el_left = row[1], row[3], row[4]
        e_right, radius_right, el_right = row[9], row[11], row[12]
        el = 0.5 * (el_left + el_right)
        cost = ((e_left - radius_left * np.abs(np.sin(GRID + math.radians(el_left - el)))) ** 2
                + (e_right - radius_right * np.abs(np.sin(GRID + math.radians(el_right - el))))
                ** 2)
        errors['tracker'].append(row[0])
        errors['bottom-end e alone'].append(math.degrees(GRID[np.argmin(cost)]) - el)
        combined = cost / 0.7 ** 2 + (np.degrees(GRID) - (el + row[0])) ** 2 / 5.0 ** 2
        errors['e combined with the tracker'].append(math.degrees(GRID[np.argmin(combined)]) - el)
    for name, values in errors.items():
        a = np.abs(np.array(values))
        print(f'  elevation, {name}: |error| median {np.median(a):.2f}, p95 '
              f'{np.percentile(a, 95):.2f} deg, {int((a > 3.0).sum())} frames > 3 deg')


def main() -> int:
    return tipped_experiment('bottle_end_ellipses', __doc__.splitlines()[0], PARAMS, measure,
                             report)


if __name__ == '__main__':
    sys.exit(main())
