"""Is the simulated bottle's silhouette where the camera model says it is? (ts_sim, issue 3)

    .venv/bin/python bench/sim_silhouette_check.py [--poses 10] [--sub 16] [--opencv-fill]

For bottles tilted 0-88 deg about world x (axis towards the 0.1 m baseline) and about world y
(axis in depth), 0.8-1.5 m from the cameras, it compares per view the renderer's coverage
(fraction of its subpixels that the bottle owns: its own object pass over a black and a white
image; no room, blur, noise or JPEG) with an independent REFERENCE: the exact coverage of the
smooth surface of revolution (the same profile, ``ts_sim.shapes.BOTTLE_PROFILE``, no mesh) by
ray casting ``--sub`` x ``--sub`` samples per pixel, each sample's ray from the camera's own K and
D (``raw_to_normalized``) and the published camera poses (``camera_poses``). Printed per tilt bin
and direction, rendered minus reference, px: the centroid (u, v), the two ends along the image
axis (area ends: coverage beyond a cut / band width), the worst per-pixel coverage difference,
and the left-minus-right difference of the errors (what a disparity sees).
"""

from __future__ import annotations

import argparse
import itertools
import math

import cv2
import numpy as np

from ts_sim import render as render_module
from ts_sim.render import Face, Renderer, SceneObject, TexturedPlane, default_room, object_faces
from ts_sim.silhouette import bottle_profile, coverage
from ts_tracker.camera_model import StereoRig, invert_transform
from ts_tracker.head_kinematics import DEFAULT_GEOMETRY, camera_poses, look_at

DIAMETER, HEIGHT = 0.065, 0.2
BINS = ((0.0, 30.0), (30.0, 60.0), (60.0, 75.0), (75.0, 88.1))


def first_surface(origin: np.ndarray, dirs: np.ndarray, profile: np.ndarray) -> np.ndarray:
    """Per ray, which surface of the smooth solid it meets first: -1 none, 0 bottom cap,
    1 side, 2 top cap (entry into each frustum: slab entry if inside there, else the smaller
    root of f(t) = 0 in the slab; the earliest over the frusta)."""
    ox, oy, oz = origin
    dx, dy, dz = dirs[:, 0], dirs[:, 1], dirs[:, 2]
    best = np.full(len(dirs), np.inf)
    for (ra, za), (rb, zb) in itertools.pairwise(profile):
        k = (rb - ra) / (zb - za)
        p, q = ra + k * (oz - za), k * dz
        a = dx * dx + dy * dy - q * q
        b = 2.0 * (ox * dx + oy * dy - p * q)
        c = ox * ox + oy * oy - p * p
        safe = np.where(np.abs(dz) < 1e-12, 1e-12, dz)
        t1, t2 = (za - oz) / safe, (zb - oz) / safe
        lo, hi = np.maximum(np.minimum(t1, t2), 0.0), np.maximum(t1, t2)
        f_lo = a * lo * lo + b * lo + c
        disc = b * b - 4.0 * a * c
        with np.errstate(invalid='ignore', divide='ignore'):
            root = (-b - np.sqrt(np.maximum(disc, 0.0))) / (2.0 * a)
        entry = np.where(f_lo <= 0.0, lo, np.where((disc >= 0.0) & (root >= lo) & (root <= hi),
                                                   root, np.inf))
        best = np.minimum(best, np.where(hi >= lo, entry, np.inf))
    z = oz + best * dz
    out = np.where(np.isfinite(best), 1, -1)
    out[np.isfinite(best) & (np.abs(z - profile[0, 1]) < 1e-9)] = 0
    out[np.isfinite(best) & (np.abs(z - profile[-1, 1]) < 1e-9)] = 2
    return out


def rendered_parts(renderer: Renderer, obj: SceneObject, T_world_camera: np.ndarray
                   ) -> tuple[np.ndarray, tuple[int, int]]:
    """Per subpixel of the renderer's grid, which face wins the depth test: -1 none, 0 bottom
    cap, 1 side, 2 top cap (the caps tagged by their shade), and the grid's pixel origin."""
    T_cw = invert_transform(T_world_camera)
    R_cw, t_cw = T_cw[:3, :3], T_cw[:3, 3]
    faces = list(obj.faces)
    faces[-2] = Face(faces[-2].vertices, faces[-2].normal, 1e6)  # bottom cap (lathe_faces)
    faces[-1] = Face(faces[-1].vertices, faces[-1].normal, 1e3)  # top cap
    tagged = SceneObject(obj.name, tuple(faces), (1, 1, 1), obj.rotation, obj.position)
    (_, (x0, y0, x1, y1)), = renderer._object_groups([tagged], R_cw, t_cw)
    s = renderer.supersample
    hs, ws = s * (y1 - y0), s * (x1 - x0)
    colour = np.zeros((hs, ws, 3), np.float32)
    rays = cv2.resize(renderer._rays[y0:y1, x0:x1].astype(np.float32), (ws, hs),
                      interpolation=cv2.INTER_LINEAR)
    zbuf = np.full((hs, ws), np.inf, np.float32)
    owner = np.full((hs, ws), -1, np.int16)
    renderer._draw_object(colour, zbuf, owner, np.zeros((hs, ws), bool), rays, 0, tagged, R_cw,
                          t_cw, (x0, y0))
    value = colour[..., 0]
    parts = np.where(owner < 0, -1, np.where(value > 1e5, 0, np.where(value > 100.0, 2, 1)))
    return parts, (x0, y0)


def _opencv_fill(points: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    mask = np.zeros(shape, np.uint8)
    cv2.fillConvexPoly(mask, np.round(np.asarray(points) * 16.0).astype(np.int32), 1,
                       lineType=cv2.LINE_8, shift=4)
    return mask.astype(bool)


def _uniform_room(value: int) -> list[TexturedPlane]:
    room = default_room(np.random.default_rng(0), 0.75)
    return [TexturedPlane(p.origin, p.axis_u, p.axis_v, p.length_u, p.length_v,
                          np.full_like(p.texture, value)) for p in room]


def silhouette_measures(cover: np.ndarray, box: tuple[int, int, int, int], axis_uv: np.ndarray,
                        centre_uv: np.ndarray, cut: float) -> dict[str, float]:
    """Centroid and the two area ends along ``axis_uv`` (from ``centre_uv``) of a coverage."""
    u0, v0, _, _ = box
    vs, us = np.nonzero(cover > 0.0)
    w = cover[vs, us]
    uv = np.column_stack([us + u0, vs + v0]).astype(float)
    s = (uv - centre_uv) @ axis_uv
    out = {'area': float(w.sum()), 'cu': float((w * uv[:, 0]).sum() / w.sum()),
           'cv': float((w * uv[:, 1]).sum() / w.sum())}
    for name, sign, s_cut in (('end_top', 1.0, cut[1]), ('end_bottom', -1.0, cut[0])):
        ss = sign * s
        band = (ss > s_cut - 3.0) & (ss <= s_cut)
        width = float(w[band].sum()) / 3.0
        out[name] = s_cut + float(w[ss > s_cut].sum()) / width
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--poses', type=int, default=10, help='poses per tilt bin and direction')
    parser.add_argument('--sub', type=int, default=16, help='reference samples per pixel side')
    parser.add_argument('--seed', type=int, default=5)
    parser.add_argument('--supersample', type=int, default=4, help="the renderer's subpixels")
    parser.add_argument('--opencv-fill', action='store_true',
                        help='fill faces with cv2.fillConvexPoly as the renderer did before '
                             '2026-12-15 02:40 (LINE_8, 4 fractional bits)')
    args = parser.parse_args()
    if args.opencv_fill:
        render_module.fill_convex = _opencv_fill
    rig = StereoRig.default()
    room = _uniform_room(140)
    renderers = {side: Renderer(cam, room, noise_sigma=0.0, blur_sigma=0.0,
                                supersample=args.supersample)
                 for side, cam in (('left', rig.left), ('right', rig.right))}
    profile = bottle_profile(DIAMETER, HEIGHT)
    faces = tuple(object_faces('bottle', (DIAMETER, DIAMETER, HEIGHT)))
    rng = np.random.default_rng(args.seed)
    rows = []
    for direction in ('baseline', 'depth'):
        for lo, hi in BINS:
            for _ in range(args.poses):
                tilt = math.radians(rng.uniform(lo, hi)) * rng.choice([-1.0, 1.0])
                c, s = math.cos(tilt), math.sin(tilt)
                if direction == 'baseline':  # about world x: the axis tips towards +-y
                    rot = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
                else:  # about world y: the axis tips towards +-x (in depth)
                    rot = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
                yaw = rng.uniform(0.0, 2.0 * math.pi)
                rz = np.array([[math.cos(yaw), -math.sin(yaw), 0.0],
                               [math.sin(yaw), math.cos(yaw), 0.0], [0.0, 0.0, 1.0]])
                rotation = rot @ rz
                distance = rng.uniform(0.8, 1.5)
                position = np.array([-0.94 + distance, rng.uniform(-0.25, 0.25),
                                     0.75 + rng.uniform(0.08, 0.2)])
                pan, tilt_head = look_at(position + rng.normal(0.0, 0.03, 3), DEFAULT_GEOMETRY)
                cams = camera_poses(pan, tilt_head, DEFAULT_GEOMETRY)
                obj = SceneObject('green', faces, (60, 165, 40), rotation, position)
                row = {'direction': direction, 'tilt': abs(math.degrees(tilt))}
                bottom = position + rotation @ np.array([0.0, 0.0, profile[0, 1]])
                top = position + rotation @ np.array([0.0, 0.0, profile[-1, 1]])
                for side in ('left', 'right'):
                    cam = rig.left if side == 'left' else rig.right
                    T = cams[f'camera_{side}']
                    T_cw = invert_transform(T)
                    ends = np.array([T_cw[:3, :3] @ p + T_cw[:3, 3] for p in (bottom, top)])
                    pb, pt = cam.project_raw(ends)
                    length = float(np.linalg.norm(pt - pb))
                    axis_uv = (pt - pb) / max(length, 1e-9)
                    centre_uv = 0.5 * (pb + pt)
                    rendered = renderers[side].object_coverage(obj, T)
                    vs, us = np.nonzero(rendered > 0.0)
                    box = (int(us.min()) - 3, int(vs.min()) - 3, int(us.max()) + 4,
                           int(vs.max()) + 4)
                    ref = coverage(cam, T, rotation, position, profile, box, args.sub)
                    crop = rendered[box[1]:box[3], box[0]:box[2]]
                    # cut: the ends' last 4 px along the axis (or the middle when foreshortened)
                    half = 0.5 * length
                    cut = (max(half - 4.0, 0.0), max(half - 4.0, 0.0))
                    m_r = silhouette_measures(crop, box, axis_uv, centre_uv, cut)
                    m_f = silhouette_measures(ref, box, axis_uv, centre_uv, cut)
                    for key in ('cu', 'cv', 'end_top', 'end_bottom'):
                        row[f'{side}_{key}'] = m_r[key] - m_f[key]
                    row[f'{side}_area'] = m_r['area'] / m_f['area'] - 1.0
                    row[f'{side}_maxdiff'] = float(np.abs(crop - ref).max())
                    row[f'{side}_len'] = length
                    parts, (x0, y0) = rendered_parts(renderers[side], obj, T)
                    sub = renderers[side].supersample
                    jj, ii = np.mgrid[0:parts.shape[0], 0:parts.shape[1]]
                    uv_sub = np.column_stack([x0 + (ii.ravel() + 0.5) / sub - 0.5,
                                              y0 + (jj.ravel() + 0.5) / sub - 0.5])
                    xy = cam.raw_to_normalized(uv_sub)
                    R_co = T_cw[:3, :3] @ rotation
                    t_co = T_cw[:3, :3] @ position + T_cw[:3, 3]
                    truth = first_surface(-R_co.T @ t_co,
                                          np.column_stack([xy, np.ones(len(xy))]) @ R_co,
                                          profile).reshape(parts.shape)
                    for k, cap in ((0, 'capB'), (2, 'capT')):
                        row[f'{side}_{cap}_ref'] = float((truth == k).sum()) / sub ** 2
                        row[f'{side}_{cap}_ren'] = float((parts == k).sum()) / sub ** 2
                        row[f'{side}_{cap}_xor'] = float(((truth == k) ^ (parts == k)).sum()
                                                         ) / sub ** 2
                    row[f'{side}_wrong'] = float(((parts == 0) & (truth == 2)).sum()
                                                 + ((parts == 2) & (truth == 0)).sum())
                rows.append(row)
    print(f'rendered minus reference (renderer supersample {args.supersample}, reference '
          f'{args.sub}x{args.sub} rays per pixel), mean +- std [max |.|] px; ends along the '
          'image axis, + = longer')
    for direction in ('baseline', 'depth'):
        for lo, hi in BINS:
            sel = [r for r in rows if r['direction'] == direction and lo <= r['tilt'] < hi]
            if not sel:
                continue
            print(f'{direction:8s} tilt {lo:2.0f}-{hi:2.0f} deg ({len(sel)} poses):')
            for key in ('cu', 'cv', 'end_top', 'end_bottom', 'area', 'maxdiff'):
                parts = []
                for side in ('left', 'right'):
                    a = np.array([r[f'{side}_{key}'] for r in sel])
                    parts.append(f'{side} {a.mean():+.3f} +- {a.std():.3f} [{np.abs(a).max():.3f}]')
                line = f'  {key:10s} ' + '  '.join(parts)
                if key in ('cu', 'end_top', 'end_bottom'):
                    d = np.array([r[f'left_{key}'] - r[f'right_{key}'] for r in sel])
                    line += f'  L-R {d.mean():+.3f} +- {d.std():.3f} [{np.abs(d).max():.3f}]'
                print(line)
            for cap in ('capB', 'capT'):
                parts = []
                for side in ('left', 'right'):
                    ref = np.array([r[f'{side}_{cap}_ref'] for r in sel])
                    ren = np.array([r[f'{side}_{cap}_ren'] for r in sel])
                    xor = np.array([r[f'{side}_{cap}_xor'] for r in sel])
                    parts.append(f'{side} visible {ren.mean():6.1f} vs {ref.mean():6.1f} px^2, '
                                 f'differing {xor.mean():.2f} [{xor.max():.2f}]')
                print(f'  {cap:10s} ' + '  '.join(parts))
            wrong = sum(r[f'{side}_wrong'] for r in sel for side in ('left', 'right'))
            print(f'  subpixels showing the cap that faces away: {wrong:.0f}')


if __name__ == '__main__':
    main()
