"""Error budget of the bottle's axis and centre (issue 3), per tilt bin (measures and prints).

    .venv/bin/python bench/bottle_budget.py BAG [--params src/ts_tracker/config/objects/pour.yaml]
    .venv/bin/python bench/bottle_budget.py --renders {plain,noise,jpeg} [--poses 40]

BAG: a ts_sim pour bag with ``/sim/ground_truth`` (frames with the bottle 0.8-1.5 m from the left
camera). ``--renders``: isolated bottles tipped 60-88 deg about world x rendered by ts_sim
(``plain``: uniform room, no sensor noise, no JPEG; ``noise``: cluttered room and sensor noise;
``jpeg``: also JPEG quality 80, as in the bags).

With a BAG it first prints what the tracker itself reaches (``track_bag`` with PARAMS, and the
same with ``green.shape: none``, i.e. without the bottle prior): the bottle's position RMSE and
axis error per tilt bin, frames counted as by ``ts_track --evaluate`` (0.8-1.5 m, fully in both
images, not occluded). Then, per frame, in the left rectified frame, against the ground truth:

- the tracker's axis (two cues, ``StereoMatcher``) and the plane cue alone (intersection of the
  two back-projected image axis lines), and the angle between the two planes;
- per view and end (B = bottom cap centre, T = top cap centre): the AREA END, s0 + (membership
  beyond s0) / (width of the band just inside s0), along the true image axis, minus the true
  projected cap centre. For a band ending in a half ellipse (the projected rim circle, semi-axis
  e along the image axis) it is the cap centre + (pi / 4) e; "corrected" subtracts that model
  offset with e from the rim circle projected at the TRUE pose, "raw" does not;
- the disparity error of each corrected end and of the silhouette centroid, and the centroid
  triangulation's error split into lateral (x, y) and depth (z);
- the end-point axis (corrected cap centres triangulated) with the correction taken at the true
  pose ("ends@truth") and at the tracker's own estimate, iterated twice and combined with the
  plane cue ("ends@estimate"): what a model-based end correction can reach and what it reaches.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Iterator
from pathlib import Path

import cv2
import numpy as np
import yaml

from ts_sim.shapes import BOTTLE_CENTROID, BOTTLE_PROFILE
from ts_tracker import tracker as tracker_module
from ts_tracker.camera_model import PinholeCamera, StereoRig
from ts_tracker.config import load_parameters, pipeline_config_from_parameters
from ts_tracker.geometry import quaternion_to_axis
from ts_tracker.head_kinematics import camera_poses
from ts_tracker.segmentation import (
    Blob,
    ObjectColour,
    SegmentationConfig,
    ViewSegmenter,
    soft_membership,
)
from ts_tracker.stereo import StereoConfig, StereoMatcher, rectify_blobs, rectify_points

Frame = tuple[np.ndarray, np.ndarray, float, float, np.ndarray, np.ndarray]
BINS = ((0.0, 60.0), (60.0, 75.0), (75.0, 90.1))


def bag_frames(bag: Path, params: Path | None) -> Iterator[Frame]:
    """(left, right, pan, tilt, position, axis) of every tracked pair of ``bag`` (world)."""
    from ts_tracker.offline import track_bag

    inputs: list[tuple[float, np.ndarray, np.ndarray, float, float]] = []
    process = tracker_module.StereoTracker.process

    def recording(self, stamp, left, right, pan, tilt):
        inputs.append((stamp, left, right, pan, tilt))
        return process(self, stamp, left, right, pan, tilt)

    tracker_module.StereoTracker.process = recording  # the images that track_bag decodes
    try:
        flat = load_parameters(params) if params else {}
        result = track_bag(bag, pipeline_config_from_parameters(flat))
    finally:
        tracker_module.StereoTracker.process = process
    truth = {round(t, 6): o for t, o in result.ground_truth}
    for stamp, left, right, pan, tilt in inputs:
        frame = truth.get(round(stamp, 6))
        if frame is not None and 'green' in frame:
            p, q = frame['green']
            yield left, right, pan, tilt, p, quaternion_to_axis(q)


def tracker_bins(bag: Path, flat: dict, label: str) -> None:
    """Position RMSE and axis error of the tracked bottle per tilt bin (as ts_track counts)."""
    from ts_tracker.evaluation import _visibility
    from ts_tracker.geometry import axis_angle_deg
    from ts_tracker.offline import track_bag

    config = pipeline_config_from_parameters(flat)
    result = track_bag(bag, config, keep_outputs=True)
    truth = {round(t, 6): o for t, o in result.ground_truth}
    scales = result.ground_truth_scales
    radii = {n: 0.5 * float(np.linalg.norm(s)) for n, s in scales.items()}
    rows = []
    for out in result.outputs:
        frame = truth.get(round(out.frame.stamp, 6))
        pose = out.frame.objects.get('green')
        if frame is None or pose is None or 'green' not in frame:
            continue
        poses = camera_poses(out.pan, out.tilt, config.tracker.geometry)
        inside, occluded, depth = _visibility(result.rig, poses, frame,
                                              {n: radii.get(n, 0.05) for n in frame}, scales)
        if not inside['green'] or occluded['green'] or not 0.8 <= depth['green'] <= 1.5:
            continue
        p, q = frame['green']
        axis = quaternion_to_axis(q)
        tilt = math.degrees(math.acos(min(1.0, abs(float(axis[2])))))
        error = axis_angle_deg(pose.axis, axis) if pose.axis_measured else math.nan
        sight = p - poses['camera_left'][:3, 3]
        sight = sight / float(np.linalg.norm(sight))
        along = float((pose.position - p) @ sight)
        # elevation: the axis' tilt towards the camera (the component the baseline hides when
        # the axis lies along it)
        measured = pose.axis if float(pose.axis @ axis) >= 0.0 else -pose.axis
        elevation = (math.degrees(math.asin(float(np.clip(axis @ sight, -1.0, 1.0)))),
                     math.degrees(math.asin(float(np.clip(measured @ sight, -1.0, 1.0)))))
        rows.append((tilt, float(np.linalg.norm(pose.position - p)), error, along, *elevation))
    table = np.array(rows)
    print(f'tracker, {label}:')
    for lo, hi in ((0.0, 60.0), (60.0, 90.1), (0.0, 90.1)):
        sel = table[(table[:, 0] >= lo) & (table[:, 0] < hi)]
        if not len(sel):
            continue
        axes = sel[np.isfinite(sel[:, 2]), 2]
        print(f'  tilt {lo:.0f}-{hi:.0f} deg: {len(sel)} frames, RMSE '
              f'{1e3 * math.sqrt(float(np.mean(sel[:, 1] ** 2))):.2f} mm (along the line of '
              f'sight {1e3 * sel[:, 3].mean():+.1f} +- {1e3 * sel[:, 3].std():.1f} mm), axis error '
              f'med / p95 / max {np.median(axes):.2f} / {np.percentile(axes, 95):.2f} / '
              f'{axes.max():.2f} deg')
    tipped = table[(table[:, 0] >= 60.0) & np.isfinite(table[:, 2])]
    if len(tipped) > 2:
        true_el, measured_el = tipped[:, 4], tipped[:, 5]
        el_error = measured_el - true_el
        off_elevation = np.sqrt(np.maximum(tipped[:, 2] ** 2 - el_error ** 2, 0.0))
        wrong = tipped[:, 2] > 3.0
        flipped = wrong & (np.sign(true_el) != np.sign(measured_el))
        slope = np.polyfit(el_error, 1e3 * tipped[:, 3], 1)[0]
        print(f'  tipped, elevation (true {true_el.min():+.1f} to {true_el.max():+.1f} deg): '
              f'error {el_error.mean():+.2f} +- {el_error.std():.2f} deg, the rest of the axis '
              f'error p95 {np.percentile(off_elevation, 95):.2f} deg; of {int(wrong.sum())} '
              f'frames with an axis error > 3 deg {int(flipped.sum())} have the elevation\'s '
              f'sign flipped; error along the line of sight {slope:+.2f} mm per deg of '
              f'elevation error (correlation '
              f'{np.corrcoef(el_error, tipped[:, 3])[0, 1]:+.2f})')


def render_frames(mode: str, poses: int, seed: int = 3) -> Iterator[Frame]:
    """Isolated green bottles tipped 60-88 deg about world x, rendered by ts_sim."""
    from ts_sim.render import (
        COLOURS_BGR,
        Renderer,
        SceneObject,
        TexturedPlane,
        default_room,
        object_faces,
        render_stereo_pair,
    )
    from ts_tracker.head_kinematics import DEFAULT_GEOMETRY, look_at

    rig = StereoRig.default()
    rng = np.random.default_rng(seed)
    room = default_room(rng, 0.75)
    if mode == 'plain':
        room = [TexturedPlane(p.origin, p.axis_u, p.axis_v, p.length_u, p.length_v,
                              np.full_like(p.texture, 140)) for p in room]
    noise = 0.0 if mode == 'plain' else 2.0
    renderers = (Renderer(rig.left, room, noise_sigma=noise, seed=seed + 1),
                 Renderer(rig.right, room, noise_sigma=noise, seed=seed + 2))
    faces = tuple(object_faces('bottle', (0.065, 0.065, 0.2)))
    for _ in range(poses):
        angle = math.radians(rng.uniform(60.0, 88.0)) * rng.choice([-1.0, 1.0])
        c, s = math.cos(angle), math.sin(angle)
        rotation = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
        position = np.array([rng.uniform(-0.15, 0.25), rng.uniform(-0.35, 0.1),
                             0.75 + rng.uniform(0.1, 0.2)])
        scene = [SceneObject('green', faces, COLOURS_BGR['green'], rotation, position)]
        pan, tilt = look_at(position + rng.normal(0.0, 0.05, 3), DEFAULT_GEOMETRY)
        cams = camera_poses(pan, tilt, DEFAULT_GEOMETRY)
        images = render_stereo_pair(renderers, scene, cams, rng,
                                    jpeg_quality=80 if mode == 'jpeg' else None)
        yield images[0], images[1], pan, tilt, position, rotation[:, 2]


def combine_cues(rig: StereoRig, normals: list[np.ndarray], v_e: np.ndarray, centre: np.ndarray,
                 end_px: float = 0.3, line_px: float = 0.05) -> np.ndarray:
    """Planes and end vector weighted as in ``StereoMatcher._axis`` (end error ``end_px``)."""
    f, depth = rig.left.fx, float(centre[2])
    s_n2 = 2.0 * (depth * line_px / f) ** 2
    s_lat2 = (depth * end_px / f) ** 2
    s_dep2 = 4.0 * (depth * depth * end_px / (f * rig.baseline)) ** 2
    r = centre / np.linalg.norm(centre)
    rr = np.outer(r, r)
    c_inv = (np.eye(3) - rr) / s_lat2 + rr / s_dep2
    M = sum(np.outer(n, n) for n in normals) / s_n2 + c_inv
    v = np.linalg.solve(M, c_inv @ v_e)
    return v / np.linalg.norm(v)


def _angle(u: np.ndarray, v: np.ndarray) -> float:
    cos = abs(float(u @ v)) / float(np.linalg.norm(u) * np.linalg.norm(v))
    return math.degrees(math.acos(min(1.0, cos)))


def observed_pair(rig: StereoRig, segmenter: ViewSegmenter, geometry, left: np.ndarray,
                  right: np.ndarray, pan: float, tilt: float, position: np.ndarray,
                  axis_world: np.ndarray):
    """The frame's truth in the left rectified frame and the green bottle's blobs: (R world <-
    rectified, centre, axis, blobs per view, rectified first blobs), or None when the bottle is
    not 0.8-1.5 m away or not seen in both views."""
    T = camera_poses(pan, tilt, geometry)['camera_left']
    R_world_rect = T[:3, :3] @ rig.left.R.T
    centre = R_world_rect.T @ (position - T[:3, 3])
    axis = R_world_rect.T @ axis_world
    if not 0.8 <= centre[2] <= 1.5:
        return None
    blobs = [segmenter.detect(image).blobs.get('green', []) for image in (left, right)]
    if not blobs[0] or not blobs[1]:
        return None
    rect = [rectify_blobs(cam, b[:1])[0] for cam, b in zip((rig.left, rig.right), blobs,
                                                               strict=True)]
    return R_world_rect, centre, axis, blobs, rect


def plane_normal(camera: PinholeCamera, uv: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """Unit normal of the plane through the camera centre and the image line (rectified)."""
    def ray(p: np.ndarray) -> np.ndarray:
        return np.array([(p[0] - camera.cx) / camera.fx, (p[1] - camera.cy) / camera.fy, 1.0])

    n = np.cross(ray(uv), ray(uv + direction))
    return n / np.linalg.norm(n)


def _rim_offset(camera: PinholeCamera, centre: np.ndarray, radius: float, axis: np.ndarray,
                direction: np.ndarray) -> float:
    """How far (px) the projected rim circle of a cap reaches past its projected centre along
    the image direction ``direction``."""
    e1 = np.cross(axis, [1.0, 0.0, 0.0] if abs(axis[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    t = np.linspace(0.0, 2.0 * math.pi, 72, endpoint=False)
    rim = centre + radius * (np.cos(t)[:, None] * e1 + np.sin(t)[:, None] * e2)
    uv = camera.project_rectified(rim)
    return float(((uv - camera.project_rectified(centre[None])[0]) @ direction).max())


def _area_end(weights: np.ndarray, s: np.ndarray, cut_px: float, slab_px: float) -> float:
    """s0 + (membership beyond s0) / (band width inside s0), s0 = extreme - cut (along +s)."""
    s0 = float(s[weights >= 0.5].max()) - cut_px
    slab = (s > s0 - slab_px) & (s <= s0)
    width = float(weights[slab].sum()) / slab_px
    return s0 + float(weights[s > s0].sum()) / width


class Budget:
    def __init__(self, rig: StereoRig, objects: tuple[ObjectColour, ...],
                 segmentation: SegmentationConfig, stereo: StereoConfig,
                 radius: float, height: float) -> None:
        self.rig = rig
        self.green = next(o for o in objects if o.name == 'green')
        self.seg_config = segmentation
        self.segmenter = ViewSegmenter([self.green], segmentation)
        self.matcher = StereoMatcher(rig, stereo)
        self.radius, self.height = radius, height
        profile = np.array(BOTTLE_PROFILE)
        self.end_radius = (profile[0, 0] * radius, profile[-1, 0] * radius)  # bottom, top
        self.end_length = ((profile[1, 1] - profile[0, 1]) * height,
                           (profile[-1, 1] - profile[-2, 1]) * height)
        self.rows: list[dict[str, float]] = []

    def _weights(self, image: np.ndarray, blob: Blob) -> tuple[np.ndarray, np.ndarray]:
        u0, v0, w, h = blob.bbox
        a0, b0 = max(u0 - 3, 0), max(v0 - 3, 0)
        a1, b1 = min(u0 + w + 3, image.shape[1]), min(v0 + h + 3, image.shape[0])
        hsv = cv2.cvtColor(image[b0:b1, a0:a1], cv2.COLOR_BGR2HSV)
        weights = soft_membership(hsv, self.green.hsv_ranges, self.seg_config.edge_ramp,
                                  self.seg_config.hue_ramp)
        ys, xs = np.nonzero(weights > 0.0)
        return weights[ys, xs].astype(float), np.column_stack([xs + a0, ys + b0]).astype(float)

    def _ends(self, camera: PinholeCamera, weights: np.ndarray, raw_uv: np.ndarray,
              blob: Blob, bottom: np.ndarray, top: np.ndarray, axis: np.ndarray,
              correct: bool) -> tuple[np.ndarray, np.ndarray, float, float]:
        """Rectified cap centres (bottom, top) from the area ends of one view with the model at
        the pose (bottom, top, axis); also the raw area-end errors' model offsets."""
        pb, pt = camera.project_rectified(np.array([bottom, top]))
        direction = (pt - pb) / np.linalg.norm(pt - pb)
        px_per_m = float(np.linalg.norm(pt - pb)) / self.height
        sign = 1.0 if float(blob.axis @ direction) > 0.0 else -1.0
        t_raw = sign * blob.axis  # raw image direction towards the top
        s = (raw_uv - blob.centroid) @ t_raw
        out = []
        offsets = []
        for k, s_dir in ((0, -1.0), (1, 1.0)):
            length = self.end_length[k] * px_per_m
            end = s_dir * _area_end(weights, s_dir * s, 0.5 * length, 0.3 * length)
            out.append(blob.centroid + end * t_raw)
            cap = bottom if k == 0 else top
            e = _rim_offset(camera, cap, self.end_radius[k], axis, s_dir * direction)
            offsets.append(0.25 * math.pi * e)
        ends = rectify_points(camera, np.array(out))
        if correct:
            ends[0] += offsets[0] * direction
            ends[1] -= offsets[1] * direction
        return ends[0], ends[1], offsets[0], offsets[1]

    def frame(self, left: np.ndarray, right: np.ndarray, pan: float, tilt: float,
              position: np.ndarray, axis_world: np.ndarray, geometry) -> None:
        rig = self.rig
        observed = observed_pair(rig, self.segmenter, geometry, left, right, pan, tilt, position,
                                 axis_world)
        if observed is None:
            return
        R_world_rect, centre, axis, blobs, rect = observed
        m = self.matcher.match(rect[:1], rect[1:], 2.0)
        if m is None or m.axis is None:
            return
        bottom = centre - BOTTLE_CENTROID * self.height * axis
        top = centre + (1.0 - BOTTLE_CENTROID) * self.height * axis
        normals = [plane_normal(cam, r.centroid, r.direction)
                   for cam, r in zip((rig.left, rig.right), rect, strict=True)]
        true_normals = [np.cross(bottom - o, top - o)
                        for o in (np.zeros(3), np.array([rig.baseline, 0.0, 0.0]))]
        up = R_world_rect[2]
        row = {'tilt': math.degrees(math.acos(min(1.0, abs(float(axis @ up))))),
               'axis_tracker': _angle(m.axis, axis),
               'axis_planes': _angle(np.cross(normals[0], normals[1]), axis),
               'plane_angle': _angle(true_normals[0], true_normals[1])}
        measured = [self._weights(image, b[0]) for image, b in zip((left, right), blobs,
                                                                   strict=True)]
        corrected, raw = [], []
        for side, cam, (w, uv), b in zip('LR', (rig.left, rig.right), measured,
                                         (blobs[0][0], blobs[1][0]), strict=True):
            eb, et, ob, ot = self._ends(cam, w, uv, b, bottom, top, axis, correct=True)
            pb, pt = cam.project_rectified(np.array([bottom, top]))
            direction = (pt - pb) / np.linalg.norm(pt - pb)
            row[f'B{side}'] = float((pb - eb) @ direction)  # + = reaches past the cap centre
            row[f'T{side}'] = float((et - pt) @ direction)
            row[f'B{side}_raw'] = row[f'B{side}'] + ob
            row[f'T{side}_raw'] = row[f'T{side}'] + ot
            row[f'B{side}_model'] = ob
            row[f'T{side}_model'] = ot
            corrected.append((eb, et))
            raw.append((pb, pt))
        for k, end in ((0, 'B'), (1, 'T')):
            truth_disparity = raw[0][k][0] - raw[1][k][0]
            row[f'disp{end}'] = float(corrected[0][k][0] - corrected[1][k][0] - truth_disparity)
        ends = rig.points_from_rectified(np.array([c[0] for c in corrected[:1]] +
                                                  [c[1] for c in corrected[:1]]),
                                         np.array([c[0] for c in corrected[1:]] +
                                                  [c[1] for c in corrected[1:]]))
        row['axis_ends_truth'] = _angle(ends[1] - ends[0], axis)
        # the same correction taken at the tracker's estimate, twice, combined with the planes
        estimate, c_est = m.axis.copy(), m.position.copy()
        for _ in range(2):
            b_est = c_est - BOTTLE_CENTROID * self.height * estimate
            t_est = c_est + (1.0 - BOTTLE_CENTROID) * self.height * estimate
            views = [self._ends(cam, w, uv, b, b_est, t_est, estimate, correct=True)
                     for cam, (w, uv), b in zip((rig.left, rig.right), measured,
                                                (blobs[0][0], blobs[1][0]), strict=True)]
            pts = rig.points_from_rectified(np.array(views[0][:2]), np.array(views[1][:2]))
            v_e = pts[1] - pts[0]
            estimate = self._combine(normals, v_e, c_est)
        row['axis_ends_estimate'] = _angle(estimate, axis)
        scanned = self._scan(m.axis, m.position, measured, (blobs[0][0], blobs[1][0]), normals)
        row['axis_ends_scan'] = _angle(scanned, axis)
        c_uv = [r.centroid for r in rect]
        projected = [cam.project_rectified(centre[None])[0] for cam in (rig.left, rig.right)]
        row['disp_centroid'] = float((c_uv[0][0] - c_uv[1][0])
                                     - (projected[0][0] - projected[1][0]))
        error = m.position - centre
        row['cx'], row['cy'], row['cz'] = (1e3 * float(v) for v in error)
        self.rows.append(row)

    def _scan(self, estimate: np.ndarray, centre: np.ndarray, measured: list, blobs: tuple,
              normals: list[np.ndarray]) -> np.ndarray:
        """The end correction solved as a fixed point in the axis elevation phi (towards the
        camera) instead of iterated: for phi on a 1 deg grid, correct the ends with the model
        at that elevation, triangulate, and take the root of phi'(phi) - phi nearest to the
        tracker's elevation; then combine that end vector with the planes."""
        r = centre / np.linalg.norm(centre)
        flat = estimate - float(estimate @ r) * r
        flat /= np.linalg.norm(flat)
        phi0 = math.atan2(float(estimate @ r), float(estimate @ flat))
        grid = np.radians(np.arange(-45.0, 45.5, 1.0))
        g, vectors = [], []
        for phi in grid:
            a = math.cos(phi) * flat + math.sin(phi) * r
            b = centre - BOTTLE_CENTROID * self.height * a
            t = centre + (1.0 - BOTTLE_CENTROID) * self.height * a
            views = [self._ends(cam, w, uv, blob, b, t, a, correct=True)
                     for cam, (w, uv), blob in zip((self.rig.left, self.rig.right), measured,
                                                   blobs, strict=True)]
            pts = self.rig.points_from_rectified(np.array(views[0][:2]), np.array(views[1][:2]))
            v = pts[1] - pts[0]
            if float(v @ a) < 0.0:
                v = -v
            g.append(math.atan2(float(v @ r), float(v @ flat)) - phi)
            vectors.append(v)
        g = np.array(g)
        roots = [k for k in range(len(g) - 1) if g[k] == 0.0 or g[k] * g[k + 1] < 0.0]
        if not roots:
            return estimate
        k = min(roots, key=lambda k: abs(grid[k] - phi0))
        return self._combine(normals, vectors[k], centre)

    def _combine(self, normals: list[np.ndarray], v_e: np.ndarray, centre: np.ndarray
                 ) -> np.ndarray:
        return combine_cues(self.rig, normals, v_e, centre)

    def report(self) -> None:
        def stats(values: np.ndarray) -> str:
            return f'{values.mean():+.2f} +- {values.std():.2f}'

        def angles(values: np.ndarray) -> str:
            return (f'{np.median(values):.2f} / {np.percentile(values, 95):.2f} / '
                    f'{values.max():.2f}')

        for lo, hi in BINS:
            sel = [r for r in self.rows if lo <= r['tilt'] < hi]
            if not sel:
                continue
            col = {k: np.array([r[k] for r in sel]) for k in sel[0]}
            print(f'tilt {lo:.0f}-{hi:.0f} deg: {len(sel)} frames; axis error deg med / p95 / max')
            for key in ('axis_tracker', 'axis_planes', 'axis_ends_truth', 'axis_ends_estimate',
                        'axis_ends_scan'):
                print(f'  {key:19s} {angles(col[key])}')
            print(f'  angle between the two planes (truth) {angles(col["plane_angle"])} deg')
            print('  area end past the cap centre, px (mean +- std): raw | model (pi/4) e | '
                  'corrected')
            for end in ('B', 'T'):
                for side in 'LR':
                    k = f'{end}{side}'
                    print(f'    {k}: {stats(col[k + "_raw"])} | {stats(col[k + "_model"])} | '
                          f'{stats(col[k])}')
            print(f'  disparity error px: corrected bottom {stats(col["dispB"])}, top '
                  f'{stats(col["dispT"])}, silhouette centroid {stats(col["disp_centroid"])}')
            print(f'  centroid triangulation error mm: lateral x {stats(col["cx"])}, y '
                  f'{stats(col["cy"])}, depth z {stats(col["cz"])}')


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('bag', nargs='?', type=Path)
    parser.add_argument('--params', type=Path, default=None)
    parser.add_argument('--renders', choices=('plain', 'noise', 'jpeg'), default=None)
    parser.add_argument('--poses', type=int, default=40)
    args = parser.parse_args()
    if (args.bag is None) == (args.renders is None):
        sys.stderr.write('bottle_budget: give a BAG or --renders MODE\n')
        return 2
    params = args.params or Path('src/ts_tracker/config/objects/pour.yaml')
    config = pipeline_config_from_parameters(load_parameters(params)).tracker
    if args.bag is not None:
        flat = load_parameters(params)
        tracker_bins(args.bag, flat, f'{params}')
        tracker_bins(args.bag, {**flat, 'green.shape': 'none'}, 'the same without the bottle prior')
        rig = _bag_rig(args.bag)
        scenario = yaml.safe_load((args.bag / 'scenario.yaml').read_text())
        size = scenario['objects']['green']['size']
        frames = bag_frames(args.bag, params)
    else:
        rig, size = StereoRig.default(), (0.065, 0.065, 0.2)
        frames = render_frames(args.renders, args.poses)
    budget = Budget(rig, config.objects, config.segmentation, config.stereo,
                    0.5 * float(size[0]), float(size[2]))
    for frame in frames:
        budget.frame(*frame, config.geometry)
    if not budget.rows:
        sys.stderr.write('bottle_budget: no frame with the bottle 0.8-1.5 m away\n')
        return 2
    budget.report()
    return 0


def add_source_arguments(parser: argparse.ArgumentParser, poses: int) -> None:
    """The experiment scripts' frame source: a pour BAG or ``--renders MODE``."""
    parser.add_argument('bag', nargs='?', type=Path)
    parser.add_argument('--renders', choices=('plain', 'noise', 'jpeg'), default=None)
    parser.add_argument('--poses', type=int, default=poses)


def open_source(args: argparse.Namespace, script: str,
                params: Path) -> tuple[StereoRig, Iterator[Frame]] | None:
    """The rig and frames of ``args`` (:func:`add_source_arguments`); None after a one-line
    error on stderr naming ``script`` and the problem."""
    if (args.bag is None) == (args.renders is None):
        sys.stderr.write(f'{script}: give a BAG or --renders MODE\n')
        return None
    if args.renders is not None:
        return StereoRig.default(), render_frames(args.renders, args.poses)
    if not (args.bag / 'metadata.yaml').is_file():
        sys.stderr.write(f'{script}: {args.bag} is not a rosbag2 folder\n')
        return None
    return _bag_rig(args.bag), bag_frames(args.bag, params)


def tracked_tipped_frames(source: Iterator[Frame], rig: StereoRig, params: Path,
                          ) -> Iterator[tuple[np.ndarray, np.ndarray, dict, np.ndarray,
                                              np.ndarray, float]]:
    """(left, right, camera poses, position, axis, the tracker's elevation error in deg) of the
    frames of ``source`` with the bottle tipped 60 deg or more that the tracker (``params``)
    tracked; the error is against the line of sight from the cameras' midpoint."""
    config = pipeline_config_from_parameters(load_parameters(params)).tracker
    tracker = tracker_module.StereoTracker(rig, config)
    for left, right, pan, tilt, position, axis in source:
        if math.degrees(math.acos(min(1.0, abs(float(axis[2]))))) < 60.0:
            continue
        pose = tracker.process(0.0, left, right, pan, tilt).objects.get('green')
        if pose is None:
            continue
        poses = camera_poses(pan, tilt, config.geometry)
        cyclops = 0.5 * (poses['camera_left'][:3, 3] + poses['camera_right'][:3, 3])
        sight = (position - cyclops) / np.linalg.norm(position - cyclops)
        measured = pose.axis if float(pose.axis @ axis) >= 0.0 else -pose.axis
        error = math.degrees(math.asin(float(np.clip(measured @ sight, -1.0, 1.0)))
                             - math.asin(float(np.clip(axis @ sight, -1.0, 1.0))))
        yield left, right, poses, position, axis, error


def tipped_experiment(script: str, description: str, params: Path, measure, report) -> int:
    """The command line of an experiment on tipped frames: BAG or ``--renders``, then
    ``report(measure(source, rig))``; exit 2 with a one-line error when nothing is measured."""
    parser = argparse.ArgumentParser(description=description)
    add_source_arguments(parser, poses=60)
    opened = open_source(parser.parse_args(), script, params)
    if opened is None:
        return 2
    rig, source = opened
    rows = measure(source, rig)
    if not len(rows):
        sys.stderr.write(f'{script}: no tipped frame with the bottle in both views\n')
        return 2
    report(rows)
    return 0


def _bag_rig(bag: Path) -> StereoRig:
    from ts_rosbag import open_bag
    from ts_tracker import conversions as conv

    cameras = {}
    with open_bag(bag) as reader:
        for topic, _, msg in reader.messages(['/stereo/left/camera_info',
                                              '/stereo/right/camera_info']):
            cameras[topic.split('/')[2]] = conv.camera_info_to_camera(msg)
            if len(cameras) == 2:
                break
    return StereoRig(cameras['left'], cameras['right'])


if __name__ == '__main__':
    sys.exit(main())
