"""Exact coverage of a solid of revolution, independent of the renderer (numpy only).

A reference for the renderer's silhouettes: the solid is the smooth surface of revolution of a
piecewise linear profile (no polygon mesh), caps included; each pixel's coverage is the fraction
of ``sub`` x ``sub`` evenly spaced rays through it that meet the solid, every ray through the
camera's own K and D (``PinholeCamera.raw_to_normalized``, no interpolation) from the camera pose.
"""

from __future__ import annotations

import itertools

import numpy as np
from numpy.typing import NDArray

from ts_sim.shapes import BOTTLE_PROFILE, bottom_below_reference
from ts_tracker.camera_model import PinholeCamera, invert_transform

Array = NDArray[np.float64]


def bottle_profile(diameter: float, height: float) -> Array:
    """(radius, z) rows of the bottle's profile in its object frame, as ts_sim builds it (the
    reference point, the silhouette centroid, at z = 0)."""
    z0 = -bottom_below_reference('bottle', height)
    return np.array([(f * 0.5 * diameter, z0 + g * height) for f, g in BOTTLE_PROFILE])


def solid_hits(origin: Array, directions: Array, profile: Array) -> NDArray[np.bool_]:
    """Which rays origin + t d (t >= 0, object frame) meet the solid of revolution about z of
    ``profile`` (radius, z rising): per frustum z_a..z_b, the minimum of
    f(t) = x(t)^2 + y(t)^2 - r(z(t))^2 over the ray's stretch inside the slab is <= 0."""
    d = np.asarray(directions, dtype=float)
    ox, oy, oz = (float(v) for v in origin)
    dx, dy, dz = d[:, 0], d[:, 1], d[:, 2]
    hit = np.zeros(len(d), bool)
    for (ra, za), (rb, zb) in itertools.pairwise(np.asarray(profile, dtype=float)):
        k = (rb - ra) / (zb - za)
        p, q = ra + k * (oz - za), k * dz  # r(z(t)) = p + q t
        a = dx * dx + dy * dy - q * q
        b = 2.0 * (ox * dx + oy * dy - p * q)
        c = ox * ox + oy * oy - p * p
        flat = np.abs(dz) < 1e-12
        safe = np.where(flat, 1.0, dz)
        t1, t2 = (za - oz) / safe, (zb - oz) / safe
        lo = np.where(flat, 0.0, np.minimum(t1, t2))
        hi = np.where(flat, np.where((za <= oz) & (oz <= zb), 1e6, -1.0), np.maximum(t1, t2))
        lo = np.maximum(lo, 0.0)
        vertex = np.where(a > 0.0, -b / np.where(a > 0.0, 2.0 * a, 1.0), lo)
        candidates = (lo, hi, np.clip(vertex, lo, hi))
        f = np.minimum.reduce([a * t * t + b * t + c for t in candidates])
        hit |= (hi >= lo) & (f <= 0.0)
    return hit


def coverage(camera: PinholeCamera, T_world_camera: Array, rotation: Array, position: Array,
             profile: Array, box: tuple[int, int, int, int], sub: int = 16) -> Array:
    """Coverage (rows, cols) of the raw-image pixels ``box`` = (u0, v0, u1, v1), u1 and v1
    exclusive, by the solid of ``profile`` at pose (``rotation`` object -> world, ``position``)."""
    u0, v0, u1, v1 = box
    offsets = (np.arange(sub) + 0.5) / sub - 0.5
    us = (np.arange(u0, u1)[:, None] + offsets[None]).ravel()
    vs = (np.arange(v0, v1)[:, None] + offsets[None]).ravel()
    uu, vv = np.meshgrid(us, vs)
    xy = camera.raw_to_normalized(np.column_stack([uu.ravel(), vv.ravel()]))
    rays = np.column_stack([xy, np.ones(len(xy))])
    T_cw = invert_transform(T_world_camera)
    R_co = T_cw[:3, :3] @ np.asarray(rotation, dtype=float)
    t_co = T_cw[:3, :3] @ np.asarray(position, dtype=float) + T_cw[:3, 3]
    hit = solid_hits(-R_co.T @ t_co, rays @ R_co, profile)
    return hit.reshape(v1 - v0, sub, u1 - u0, sub).mean(axis=(1, 3))
