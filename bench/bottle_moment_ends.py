"""Experiment: the bottle's axis from model-corrected MOMENT ends (prints; never asserts).

    .venv/bin/python bench/bottle_moment_ends.py --renders {plain,noise,jpeg} [--poses 40]
    .venv/bin/python bench/bottle_moment_ends.py BAG [--params PARAMS]

The tracker's moment ends (centroid -+ sqrt(3) major standard deviations) are the ends of a
uniform bar. A bottle's silhouette is not one, and its caps' rim ellipses differ between the two
views. Here the bottle model (hull union, as in ``bottle_prior``) predicts each view's silhouette
moments at a pose, hence its moment ends; their offsets from the projected cap centres are
subtracted from the observed moment ends, the corrected cap centres are triangulated and
combined with the plane cue, and that is iterated from the tracker's estimate ("est"), also with
the correction averaged over the elevation ("avg4", "avg8": Gaussian of 4 or 8 deg), or taken at
the true pose ("truth", "...t"). It also prints, left minus right, how far the observed
silhouette moments are from the model's at the true pose (centroid along the image axis, major
standard deviation): what limits any moment-based axis.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from bottle_budget import (
    _bag_rig,
    bag_frames,
    combine_cues,
    observed_pair,
    plane_normal,
    render_frames,
)

from ts_tracker.bottle_prior import BottleModel, BottlePrior
from ts_tracker.camera_model import StereoRig
from ts_tracker.config import load_parameters, pipeline_config_from_parameters
from ts_tracker.segmentation import ViewSegmenter
from ts_tracker.stereo import StereoMatcher

SQRT3 = math.sqrt(3.0)


def predicted_moments(prior: BottlePrior, centre: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """(2 views, K, 6): m00, m10, m01, m20, m11, m02 of the hull-union silhouette."""
    uv = prior.rim_pixels(centre, axes)  # (2, K, n, P, 2)
    rim = _poly_moments(uv)
    pairs = np.concatenate([uv[:, :, :-1], uv[:, :, 1:]], axis=3).astype(np.float32)
    flat = pairs.reshape(-1, pairs.shape[3], 2)
    hulls = np.array([_poly_moments(cv2.convexHull(p)[:, 0].astype(float)) for p in flat])
    hull = hulls.reshape(*pairs.shape[:3], 6)
    return hull.sum(axis=2) - rim[:, :, 1:-1].sum(axis=2)


def _poly_moments(poly: np.ndarray) -> np.ndarray:
    x, y = poly[..., 0], poly[..., 1]
    xn = np.roll(x, -1, axis=-1)
    yn = np.roll(y, -1, axis=-1)
    c = x * yn - xn * y
    out = np.stack([c.sum(-1) / 2.0, ((x + xn) * c).sum(-1) / 6.0, ((y + yn) * c).sum(-1) / 6.0,
                    ((x * x + x * xn + xn * xn) * c).sum(-1) / 12.0,
                    ((x * yn + 2 * x * y + 2 * xn * yn + xn * y) * c).sum(-1) / 24.0,
                    ((y * y + y * yn + yn * yn) * c).sum(-1) / 12.0], axis=-1)
    return out * np.where(out[..., :1] < 0.0, -1.0, 1.0)


def moment_ends(m: np.ndarray, towards: np.ndarray) -> np.ndarray:
    """(2, 2) moment ends (first towards -towards, second towards +towards) of moments (6,)."""
    a = m[0]
    c = m[1:3] / a
    cov = np.array([[m[3] / a - c[0] ** 2, m[4] / a - c[0] * c[1]],
                    [m[4] / a - c[0] * c[1], m[5] / a - c[1] ** 2]])
    w, V = np.linalg.eigh(cov)
    d = V[:, 1]
    if float(d @ towards) < 0.0:
        d = -d
    half = SQRT3 * math.sqrt(max(w[1], 0.0))
    return np.array([c - half * d, c + half * d])


class Experiment:
    def __init__(self, rig: StereoRig, config, params_flat: dict) -> None:
        self.rig = rig
        self.config = config
        green = next(o for o in config.objects if o.name == 'green')
        self.green = green
        self.segmenter = ViewSegmenter([green], config.segmentation)
        self.matcher = StereoMatcher(rig, config.stereo)
        self.model = BottleModel(green.size_m[0], green.size_m[2], tuple(green.profile))
        self.prior = BottlePrior(self.model, rig, config.stereo.axis_elevation_std_deg)
        self.frac = self.model.reference_fraction
        self.rows: list[dict[str, float]] = []

    def caps(self, centre: np.ndarray, axis: np.ndarray) -> np.ndarray:
        h = self.model.height
        return np.array([centre - self.frac * h * axis, centre + (1.0 - self.frac) * h * axis])

    def end_offsets(self, centre: np.ndarray, axes: np.ndarray) -> np.ndarray:
        """(2 views, K, 2 ends, 2): predicted moment ends minus projected cap centres."""
        m = predicted_moments(self.prior, centre, axes)
        out = np.empty((2, len(axes), 2, 2))
        for k, a in enumerate(axes):
            caps = self.caps(centre, a)
            for view, cam in ((0, self.rig.left), (1, self.rig.right)):
                pc = cam.project_rectified(caps)
                out[view, k] = moment_ends(m[view, k], pc[1] - pc[0]) - pc
        return out

    def corrected_axis(self, rect, centre: np.ndarray, axis: np.ndarray, normals,
                       iterations: int, end_px: float, line_px: float = 0.05,
                       std_deg: float = 0.0) -> np.ndarray:
        rig = self.rig
        from ts_tracker.bottle_prior import _NODES, _WEIGHTS
        for _ in range(iterations):
            caps = self.caps(centre, axis)
            if std_deg > 0.0:
                sight = centre / np.linalg.norm(centre)
                across = axis - float(axis @ sight) * sight
                across /= np.linalg.norm(across)
                el = math.atan2(float(axis @ sight), float(axis @ across))
                phi = el + math.radians(std_deg) * _NODES
                axes = np.cos(phi)[:, None] * across + np.sin(phi)[:, None] * sight
                offsets = np.einsum('k,vkec->vec', _WEIGHTS, self.end_offsets(centre, axes))
            else:
                offsets = self.end_offsets(centre, axis[None])[:, 0]
            fixed = []
            for view, cam, r in zip((0, 1), (rig.left, rig.right), rect, strict=True):
                pc = cam.project_rectified(caps)
                towards = pc[1] - pc[0]
                obs = r.ends if float((r.ends[1] - r.ends[0]) @ towards) > 0 else r.ends[::-1]
                fixed.append(obs - offsets[view])
            pts = rig.points_from_rectified(fixed[0], fixed[1])
            v_e = pts[1] - pts[0]
            axis = combine_cues(rig, normals, v_e, centre, end_px, line_px)
            if float(axis @ (caps[1] - caps[0])) < 0.0:
                axis = -axis
        return axis

    def frame(self, left, right, pan, tilt, position, axis_world) -> None:
        rig = self.rig
        observed = observed_pair(rig, self.segmenter, self.config.geometry, left, right, pan,
                                 tilt, position, axis_world)
        if observed is None:
            return
        R, centre, axis, _, rect = observed
        m = self.matcher.match(rect[:1], rect[1:], 2.0, self.prior)
        if m is None or m.axis is None:
            return
        up = R[2]
        normals = [plane_normal(cam, r.centroid, r.direction)
                   for cam, r in zip((rig.left, rig.right), rect, strict=True)]
        # observed minus predicted (at the true pose) silhouette moments, per view: centroid
        # along the image axis and the major standard deviation
        pred = predicted_moments(self.prior, centre, axis[None])[:, 0]
        moments = []
        for view in (0, 1):
            mv = pred[view]
            c_pred = mv[1:3] / mv[0]
            cov = np.array([[mv[3], mv[4]], [mv[4], mv[5]]]) / mv[0] - np.outer(c_pred, c_pred)
            d = rect[view].direction
            moments.append((float((rect[view].centroid - c_pred) @ d),
                            math.sqrt(float(d @ rect[view].covariance @ d))
                            - math.sqrt(float(d @ cov @ d))))
        est = self.matcher._towards_top(rect[0], rect[1], m.axis, m.position, self.frac)
        row = {'tilt': math.degrees(math.acos(min(1.0, abs(float(axis @ up))))),
               'tracker': _angle(m.axis, axis),
               'm_centroid_lr': moments[0][0] - moments[1][0],
               'm_sigma_lr': moments[0][1] - moments[1][1]}
        for end_px in (0.3,):
            row[f'truth{end_px}'] = _angle(self.corrected_axis(rect, centre, axis, normals, 1,
                                                               end_px), axis)
            row[f'est{end_px}'] = _angle(self.corrected_axis(rect, m.position, est, normals, 3,
                                                             end_px), axis)
            for std in (4.0, 8.0):
                row[f'avg{std:.0f}'] = _angle(self.corrected_axis(
                    rect, m.position, est, normals, 3, end_px, std_deg=std), axis)
                row[f'avg{std:.0f}t'] = _angle(self.corrected_axis(
                    rect, centre, axis, normals, 1, end_px, std_deg=std), axis)
        self.rows.append(row)

    def report(self) -> None:
        for lo, hi in ((0.0, 60.0), (60.0, 75.0), (75.0, 90.1), (0.0, 90.1)):
            sel = [r for r in self.rows if lo <= r['tilt'] < hi]
            if not sel:
                continue
            print(f'tilt {lo:.0f}-{hi:.0f}: {len(sel)} frames; axis error med / p95 / max deg')
            for key in ('m_centroid_lr', 'm_sigma_lr'):
                v = np.array([r[key] for r in sel])
                print(f'  left - right of (observed - predicted at the true pose), '
                      f'{"centroid along the axis" if key == "m_centroid_lr" else "major std"}: '
                      f'{v.mean():+.3f} +- {v.std():.3f} px')
            for key in sel[0]:
                if key in ('tilt', 'm_centroid_lr', 'm_sigma_lr'):
                    continue
                v = np.array([r[key] for r in sel])
                print(f'  {key:10s} {np.median(v):6.2f} / {np.percentile(v, 95):6.2f} / '
                      f'{v.max():6.2f}')


def _angle(u, v) -> float:
    c = abs(float(u @ v)) / float(np.linalg.norm(u) * np.linalg.norm(v))
    return math.degrees(math.acos(min(1.0, c)))


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument('bag', nargs='?', type=Path)
    parser.add_argument('--params', type=Path,
                        default=Path('src/ts_tracker/config/objects/pour.yaml'))
    parser.add_argument('--renders', choices=('plain', 'noise', 'jpeg'))
    parser.add_argument('--poses', type=int, default=40)
    args = parser.parse_args()
    flat = load_parameters(args.params)
    config = pipeline_config_from_parameters(flat).tracker
    if args.bag is not None:
        rig = _bag_rig(args.bag)
        frames = bag_frames(args.bag, args.params)
    else:
        rig = StereoRig.default()
        frames = render_frames(args.renders, args.poses)
    exp = Experiment(rig, config, flat)
    for f in frames:
        exp.frame(*f)
    exp.report()
    return 0


if __name__ == '__main__':
    sys.exit(main())
