"""Can a pixel-wise silhouette fit give the tipped bottle's axis to 3 deg? (issue 3; measures and
prints, never asserts)

    .venv/bin/python bench/bottle_silhouette_fit.py --renders {plain,noise,jpeg} [--poses 40]
    .venv/bin/python bench/bottle_silhouette_fit.py BAG [--params PARAMS]
    PARAMS: default src/ts_tracker/config/objects/pour.yaml
    options: --free {pose,depth} (5 DOF, or only the centre's depth and the axis' elevation),
    --mirror (also restart from the mirrored elevation), --no-scan (no restart from the
    elevation scan), --no-edge (edge profile fixed at the blurred coverage),
    --band PX (compare only pixels within PX of the start silhouette's boundary), --no-truth
    (BAG: skip the fit started from the truth), --observation matted (the soft membership's
    edge band matted into a coverage estimate, ts_tracker.matting.linear_coverage; default soft:
    the soft membership with the object file's edge_ramp and hue_ramp), --min-tilt DEG (fit
    only frames tilted at least DEG from upright)

``--renders``: 40 isolated green bottles tipped 60-88 deg about world x, rendered by ts_sim as in
``bench/bottle_budget.py`` (plain: uniform room, no noise, no JPEG; noise: cluttered room and
sensor noise; jpeg: also JPEG 80). BAG: a ts_sim pour bag; the frames counted as by
``ts_track --evaluate`` (bottle 0.8-1.5 m from the left camera, fully inside both images, not
occluded; the tracker's axis measured).

Per frame, against the ground truth, in tilt bins (< 60, 60-75, 75-90 deg from upright):
(a) the tracker (``StereoTracker`` with PARAMS: two-cue axis, bottle prior), (b) the silhouette
fit (:mod:`ts_tracker.bottle_silhouette`) started from the tracker's estimate, (c) the same fit
started from the truth (model / observation agreement). Axis error med / p95 / max (deg), centre
RMSE (mm), and the CPU time per fit (one thread, median).
"""

from __future__ import annotations

import os

for _name in ('OPENBLAS_NUM_THREADS', 'OMP_NUM_THREADS', 'MKL_NUM_THREADS'):
    os.environ.setdefault(_name, '1')  # CPU time of one core

import argparse  # noqa: E402
import math  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from ts_tracker import tracker as tracker_module  # noqa: E402
from ts_tracker.bottle_prior import BottleModel  # noqa: E402
from ts_tracker.bottle_silhouette import (  # noqa: E402
    BottleSilhouette,
    SilhouetteFitConfig,
    observe,
)
from ts_tracker.camera_model import StereoRig  # noqa: E402
from ts_tracker.config import load_parameters, pipeline_config_from_parameters  # noqa: E402
from ts_tracker.geometry import quaternion_to_axis  # noqa: E402
from ts_tracker.head_kinematics import camera_poses  # noqa: E402

BINS = ((0.0, 60.0), (60.0, 75.0), (75.0, 90.1))


def _angle(u: np.ndarray, v: np.ndarray) -> float:
    cos = abs(float(u @ v)) / float(np.linalg.norm(u) * np.linalg.norm(v))
    return math.degrees(math.acos(min(1.0, cos)))


class Harness:
    """The tracker's estimate and the silhouette fits of one frame, against the truth."""

    def __init__(self, rig: StereoRig, config, fit_config: SilhouetteFitConfig,
                 truth_start: bool, linear: bool = False) -> None:
        self.rig = rig
        self.config = config
        self.green = next(o for o in config.objects if o.name == 'green')
        model = BottleModel(self.green.size_m[0], self.green.size_m[2], self.green.profile)
        self.fitter = BottleSilhouette(model, rig, fit_config)
        self.truth_start = truth_start
        self.linear = linear
        self.min_tilt = 0.0
        self.rows: list[dict[str, float]] = []

    def frame(self, left: np.ndarray, right: np.ndarray, pan: float, tilt: float,
              estimate, position: np.ndarray, axis_world: np.ndarray) -> None:
        """``estimate``: the tracker's ObjectPose of the bottle (world); the truth in world."""
        if math.degrees(math.acos(min(1.0, abs(float(axis_world[2]))))) < self.min_tilt:
            return
        T = camera_poses(pan, tilt, self.config.geometry)['camera_left']
        R = T[:3, :3] @ self.rig.left.R.T  # left rectified -> world
        centre = R.T @ (position - T[:3, 3])
        axis = R.T @ axis_world
        start_c = R.T @ (estimate.position - T[:3, 3])
        start_a = R.T @ estimate.axis
        seg = self.config.segmentation
        row = {'tilt': math.degrees(math.acos(min(1.0, abs(float(axis_world[2]))))),
               'axis_tracker': _angle(start_a, axis),
               'centre_tracker': 1e3 * float(np.linalg.norm(start_c - centre))}
        starts = [('fit', start_c, start_a)]
        if self.truth_start:
            starts.append(('truth', centre, axis))
        for label, c0, a0 in starts:
            boxes = [self.fitter.box(view, c0, a0) for view in (0, 1)]
            obs = [observe(image, box, self.green.hsv_ranges, seg.edge_ramp, seg.hue_ramp,
                           self.linear)
                   for image, box in zip((left, right), boxes, strict=True)]
            t0 = time.process_time()
            fit = self.fitter.fit(obs, c0, a0)
            row[f'cpu_{label}'] = 1e3 * (time.process_time() - t0)
            row[f'axis_{label}'] = _angle(fit.axis, axis)
            row[f'centre_{label}'] = 1e3 * float(np.linalg.norm(fit.centre - centre))
            row[f'cost_{label}'] = fit.cost
            row[f'shift_{label}'], row[f'width_{label}'] = fit.edge
        self.rows.append(row)

    def report(self) -> None:
        def angles(values: np.ndarray) -> str:
            return (f'{np.median(values):5.2f} / {np.percentile(values, 95):5.2f} / '
                    f'{values.max():5.2f}')

        labels = [('tracker', '(a) tracker'), ('fit', '(b) fit from tracker')]
        if self.truth_start:
            labels.append(('truth', '(c) fit from truth'))
        for lo, hi in (*BINS, (60.0, 90.1), (0.0, 90.1)):
            sel = [r for r in self.rows if lo <= r['tilt'] < hi]
            if not sel:
                continue
            col = {k: np.array([r[k] for r in sel]) for k in sel[0]}
            print(f'tilt {lo:.0f}-{hi:.0f} deg: {len(sel)} frames; axis error deg med / p95 / '
                  f'max; centre RMSE mm')
            for key, name in labels:
                rmse = math.sqrt(float(np.mean(col[f'centre_{key}'] ** 2)))
                print(f'  {name:22s} {angles(col[f"axis_{key}"])}   {rmse:6.2f}')
            print(f'  fit edge shift {np.median(col["shift_fit"]):+.3f} px, width '
                  f'{np.median(col["width_fit"]):.3f} px (medians); cost med '
                  f'{np.median(col["cost_fit"]):.1f}' + (
                      f', from truth {np.median(col["cost_truth"]):.1f}'
                      if self.truth_start else ''))
        cpu = np.array([r['cpu_fit'] for r in self.rows])
        print(f'CPU per fit from the tracker (one thread): median {np.median(cpu):.0f} ms, p95 '
              f'{np.percentile(cpu, 95):.0f} ms ({len(cpu)} fits)')


def run_renders(mode: str, poses: int, harness: Harness) -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from bottle_budget import render_frames

    tracker = tracker_module.StereoTracker(harness.rig, harness.config)
    for k, (left, right, pan, tilt, position, axis) in enumerate(render_frames(mode, poses)):
        tracker.reset()
        pose = tracker.process(float(k), left, right, pan, tilt).objects.get('green')
        if pose is None or not pose.axis_measured:
            print(f'render {k}: the tracker did not measure the axis; left out')
            continue
        harness.frame(left, right, pan, tilt, pose, position, axis)


def run_bag(bag: Path, params: Path, harness: Harness) -> None:
    from ts_tracker.evaluation import _visibility
    from ts_tracker.offline import track_bag

    flat = load_parameters(params)
    pipeline = pipeline_config_from_parameters(flat)
    # pass 1: the truth and the frames that ts_track --evaluate counts
    result = track_bag(bag, pipeline, keep_outputs=True)
    truth = {round(t, 6): o for t, o in result.ground_truth}
    scales = result.ground_truth_scales
    radii = {n: 0.5 * float(np.linalg.norm(s)) for n, s in scales.items()}
    selected: dict[float, tuple[np.ndarray, np.ndarray]] = {}
    for out in result.outputs:
        key = round(out.frame.stamp, 6)
        frame = truth.get(key)
        pose = out.frame.objects.get('green')
        if frame is None or pose is None or 'green' not in frame or not pose.axis_measured:
            continue
        poses = camera_poses(out.pan, out.tilt, pipeline.tracker.geometry)
        inside, occluded, depth = _visibility(result.rig, poses, frame,
                                              {n: radii.get(n, 0.05) for n in frame}, scales)
        if inside['green'] and not occluded['green'] and 0.8 <= depth['green'] <= 1.5:
            p, q = frame['green']
            selected[key] = (p, quaternion_to_axis(q))
    harness.rig = result.rig
    harness.fitter = BottleSilhouette(harness.fitter.model, result.rig, harness.fitter.config)
    # pass 2: the same tracking; each counted frame's images and estimate go to the fits
    process = tracker_module.StereoTracker.process

    def fitting(self, stamp, left, right, pan, tilt):
        out = process(self, stamp, left, right, pan, tilt)
        key = round(stamp, 6)
        if key in selected and 'green' in out.objects:
            harness.frame(left, right, pan, tilt, out.objects['green'], *selected[key])
        return out

    tracker_module.StereoTracker.process = fitting
    try:
        track_bag(bag, pipeline)
    finally:
        tracker_module.StereoTracker.process = process
    print(f'{bag}: {len(selected)} frames counted, {len(harness.rows)} fitted')


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('bag', nargs='?', type=Path)
    parser.add_argument('--params', type=Path,
                        default=Path('src/ts_tracker/config/objects/pour.yaml'))
    parser.add_argument('--renders', choices=('plain', 'noise', 'jpeg'), default=None)
    parser.add_argument('--poses', type=int, default=40)
    parser.add_argument('--free', choices=('pose', 'depth'), default='pose')
    parser.add_argument('--mirror', action='store_true')
    parser.add_argument('--no-scan', action='store_true')
    parser.add_argument('--no-edge', action='store_true')
    parser.add_argument('--band', type=float, default=4.0)
    parser.add_argument('--no-truth', action='store_true')
    parser.add_argument('--observation', choices=('soft', 'matted'), default='soft')
    parser.add_argument('--min-tilt', type=float, default=0.0)
    args = parser.parse_args()
    if (args.bag is None) == (args.renders is None):
        sys.stderr.write('bottle_silhouette_fit: give a BAG or --renders MODE\n')
        return 2
    if not args.params.is_file():
        sys.stderr.write(f'bottle_silhouette_fit: no parameter file {args.params}\n')
        return 2
    config = pipeline_config_from_parameters(load_parameters(args.params)).tracker
    if not any(o.name == 'green' and o.shape == 'bottle' for o in config.objects):
        sys.stderr.write(f'bottle_silhouette_fit: {args.params} has no green bottle\n')
        return 2
    fit_config = SilhouetteFitConfig(free=args.free, mirrored=args.mirror,
                                     scan_step_deg=0.0 if args.no_scan else 3.0,
                                     fit_edge=not args.no_edge, band_px=args.band)
    harness = Harness(StereoRig.default(), config, fit_config,
                      truth_start=args.renders is not None or not args.no_truth,
                      linear=args.observation == 'matted')
    harness.min_tilt = args.min_tilt
    print(f'silhouette fit: {fit_config}; observation {args.observation}')
    if args.renders is not None:
        run_renders(args.renders, args.poses, harness)
    else:
        if not (args.bag / 'metadata.yaml').is_file():
            sys.stderr.write(f'bottle_silhouette_fit: {args.bag} is not a bag folder\n')
            return 2
        run_bag(args.bag, args.params, harness)
    if not harness.rows:
        sys.stderr.write('bottle_silhouette_fit: no frame to fit\n')
        return 2
    harness.report()
    return 0


if __name__ == '__main__':
    sys.exit(main())
