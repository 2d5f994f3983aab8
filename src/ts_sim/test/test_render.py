"""Renderer: colours, occlusion by depth order, the basket, noise and determinism (no ROS)."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from ts_sim.render import (
    COLOURS_BGR,
    Renderer,
    SceneObject,
    default_room,
    fill_convex,
    object_faces,
)
from ts_sim.silhouette import bottle_profile, coverage
from ts_tracker.camera_model import StereoRig, invert_transform, transform_points
from ts_tracker.head_kinematics import camera_poses, look_at

RIG = StereoRig.default()
ROOM = default_room(np.random.default_rng(0))
HUES = {'red': 0, 'green': 60, 'blue': 120, 'yellow': 30}  # OpenCV hue (0..180) of each colour


def _object(name: str, shape: str, size, position) -> SceneObject:
    return SceneObject(name, tuple(object_faces(shape, tuple(size))), COLOURS_BGR[name],
                       np.eye(3), np.asarray(position, dtype=float))


def _hue_distance(h: np.ndarray, target: int) -> np.ndarray:
    d = np.abs(h.astype(int) - target)
    return np.minimum(d, 180 - d)


@pytest.fixture(scope='module')
def renderer() -> Renderer:
    return Renderer(RIG.left, ROOM, noise_sigma=0.0)


def test_objects_visible_with_their_colours(renderer: Renderer) -> None:
    objects = [
        _object('red', 'box', (0.06, 0.06, 0.07), (0.0, 0.2, 0.785)),
        _object('green', 'cylinder', (0.065, 0.065, 0.07), (0.0, 0.05, 0.785)),
        _object('blue', 'basket', (0.16, 0.16, 0.09), (0.1, -0.12, 0.795)),
        _object('yellow', 'bottle', (0.065, 0.065, 0.2), (-0.1, -0.3, 0.85)),
    ]
    pan, tilt = look_at((0.0, -0.05, 0.8))
    pose = camera_poses(pan, tilt)['camera_left']
    result = renderer.render(objects, pose)
    hsv = cv2.cvtColor(result.image, cv2.COLOR_BGR2HSV)
    for obj in objects:
        assert result.visible_pixels[obj.name] > 300, obj.name
        assert result.visible_fraction(obj.name) > 0.95
        uv = RIG.left.project_raw(transform_points(invert_transform(pose), obj.position[None]))
        u, v = np.round(uv[0]).astype(int)
        patch = hsv[v - 2 : v + 3, u - 2 : u + 3].reshape(-1, 3)
        assert np.all(_hue_distance(patch[:, 0], HUES[obj.name]) < 12), obj.name
        assert patch[:, 1].min() > 120  # saturated toy colour
    # The background is not saturated anywhere.
    owner_free = np.ones(hsv.shape[:2], bool)
    for obj in objects:
        uv = RIG.left.project_raw(transform_points(invert_transform(pose), obj.position[None]))
        u, v = np.round(uv[0]).astype(int)
        owner_free[max(v - 70, 0) : v + 70, max(u - 70, 0) : u + 70] = False
    assert np.percentile(hsv[..., 1][owner_free], 99.5) < 100


def test_nearer_object_occludes_farther_one(renderer: Renderer) -> None:
    pose = camera_poses(0.0, 0.45)['camera_left']
    eye = pose[:3, 3]
    far = np.array([0.3, 0.05, 0.8])
    near = eye + 0.6 * (far - eye)  # on the same line of sight, nearer
    green = _object('green', 'box', (0.08, 0.08, 0.08), far)
    red = _object('red', 'box', (0.05, 0.05, 0.05), near)
    alone = renderer.render([green], pose)
    for order in ([green, red], [red, green]):  # the drawing order does not matter
        both = renderer.render(order, pose)
        assert both.visible_pixels['green'] < 0.6 * alone.visible_pixels['green']
        assert both.silhouette_pixels['green'] == alone.silhouette_pixels['green']
        assert both.visible_fraction('red') == 1.0
        uv = RIG.left.project_raw(transform_points(invert_transform(pose), far[None]))
        u, v = np.round(uv[0]).astype(int)
        hue = cv2.cvtColor(both.image, cv2.COLOR_BGR2HSV)[v, u, 0]
        assert _hue_distance(np.array([hue]), HUES['red'])[0] < 12


def test_basket_walls_hide_part_of_an_object_inside(renderer: Renderer) -> None:
    pose = camera_poses(0.0, 0.45)['camera_left']
    basket = _object('blue', 'basket', (0.16, 0.16, 0.09), (0.1, 0.0, 0.795))
    inside = _object('red', 'box', (0.05, 0.05, 0.05), (0.1, 0.0, 0.79))
    result = renderer.render([basket, inside], pose)
    assert 0.0 < result.visible_fraction('red') < 0.8


def test_noise_is_seeded_and_blur_keeps_mean(renderer: Renderer) -> None:
    noisy = Renderer(RIG.left, ROOM, noise_sigma=2.0)
    pose = camera_poses(0.0, 0.45)['camera_left']
    a = noisy.render([], pose, np.random.default_rng(1)).image
    b = noisy.render([], pose, np.random.default_rng(1)).image
    c = renderer.render([], pose).image
    np.testing.assert_array_equal(a, b)
    diff = a.astype(float) - c.astype(float)
    assert 1.5 < diff.std() < 2.5
    assert abs(diff.mean()) < 0.2


def test_head_turn_moves_the_background(renderer: Renderer) -> None:
    a = renderer.render([], camera_poses(0.0, 0.45)['camera_left']).image
    b = renderer.render([], camera_poses(0.1, 0.45)['camera_left']).image
    assert np.abs(a.astype(int) - b.astype(int)).mean() > 5.0


def test_silhouette_edges_are_antialiased_so_the_centroid_moves_sub_pixel() -> None:
    """Edge pixels get the area-weighted mix of object and background: a box moved in steps of
    a fifth of a pixel moves its intensity centroid by the same steps (no staircase)."""
    pose = camera_poses(0.0, 0.45)['camera_left']
    T = invert_transform(pose)
    base = np.array([0.1, 0.0, 0.785])
    residuals = {}
    for supersample in (1, 4):
        renderer = Renderer(RIG.left, [], noise_sigma=0.0, blur_sigma=0.0, supersample=supersample)
        shifts, centroids = [], []
        for k in range(6):
            # about 0.2 px to the right per step at this distance
            position = base + np.array([0.0, -0.00035 * k, 0.0])
            image = renderer.render([_object('red', 'box', (0.05, 0.05, 0.05), position)], pose)
            red = image.image[:, :, 2].astype(float)
            u = (red.sum(0) * np.arange(red.shape[1])).sum() / red.sum()
            shifts.append(RIG.left.project_raw(transform_points(T, position[None]))[0, 0])
            centroids.append(u)
        fit = np.polyfit(shifts, centroids, 1)
        residuals[supersample] = float(np.abs(np.polyval(fit, shifts) - centroids).max())
        assert abs(fit[0] - 1.0) < 0.2
    print(residuals)
    assert residuals[4] < 0.03
    assert residuals[4] < 0.5 * residuals[1]


def test_fill_convex_samples_cell_centres_exactly() -> None:
    """A cell is filled iff its centre lies in the polygon (cv2.fillConvexPoly also fills the
    cells its outline touches: 11 columns for a 10 wide rectangle, half a cell all round)."""
    rect = np.array([[10.3, 10.2], [20.3, 10.2], [20.3, 30.2], [10.3, 30.2]])
    mask = fill_convex(rect, (40, 40))
    assert mask.sum(axis=0).nonzero()[0].tolist() == list(range(11, 21))
    assert mask.sum(axis=1).nonzero()[0].tolist() == list(range(11, 31))
    assert not fill_convex(np.array([[5.0, 10.0], [30.0, 12.0], [30.0, 12.0], [5.0, 10.0]]),
                           (40, 40)).any()  # a face seen edge-on covers nothing
    rng = np.random.default_rng(0)
    errors = []
    for _ in range(200):
        centre, radius = rng.uniform(15.0, 25.0, 2), rng.uniform(4.0, 10.0)
        angles = rng.uniform(0.0, 6.28) + np.array([0.0, 2.1, 4.2]) + rng.uniform(-0.3, 0.3, 3)
        pts = centre + radius * np.column_stack([np.cos(angles), np.sin(angles)])
        x, y = pts[:, 0], pts[:, 1]
        area = 0.5 * abs(float(x @ np.roll(y, 1) - y @ np.roll(x, 1)))
        perimeter = float(np.linalg.norm(pts - np.roll(pts, 1, axis=0), axis=1).sum())
        errors.append((float(fill_convex(pts, (40, 40)).sum()) - area) / perimeter)
    assert abs(float(np.mean(errors))) < 0.05  # cv2.fillConvexPoly: +0.50 cell per unit edge


def _silhouette_measures(cover: np.ndarray, box: tuple[int, int, int, int], centre: np.ndarray,
                         axis: np.ndarray, cut: float) -> list[float]:
    """Centroid (u, v) of a coverage crop and its two area ends along ``axis`` from ``centre``:
    cut + (coverage beyond the cut) / (band width just inside it)."""
    v, u = np.mgrid[box[1]:box[3], box[0]:box[2]]
    uv = np.stack([u, v], axis=-1).astype(float)
    along = (uv - centre) @ axis
    out = [float((cover[..., None] * uv).sum((0, 1))[k] / cover.sum()) for k in (0, 1)]
    for sign in (1.0, -1.0):
        band = cover[(sign * along > cut - 3.0) & (sign * along <= cut)].sum() / 3.0
        out.append(cut + float(cover[sign * along > cut].sum()) / band)
    return out


def test_tipped_bottle_silhouette_matches_the_exact_surface_in_both_views() -> None:
    """Bottle tipped 80 deg with its axis towards the baseline, 1.0 m away: the rendered
    coverage against the exact coverage of the smooth surface of revolution (ray casting 12 x 12
    rays per pixel through each camera's K and D): centroid and both ends along the image axis
    within 0.04 px in each view (before the exact fill the ends were 0.10-0.13 px too long)."""
    size = (0.065, 0.065, 0.2)
    profile = bottle_profile(0.065, 0.2)
    c, s = np.cos(np.radians(80.0)), np.sin(np.radians(80.0))
    rotation = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    position = np.array([0.04, 0.08, 0.9])
    obj = SceneObject('green', tuple(object_faces('bottle', size)), COLOURS_BGR['green'],
                      rotation, position)
    poses = camera_poses(*look_at(position))
    ends_world = position + np.outer([profile[0, 1], profile[-1, 1]], rotation[:, 2])
    for side, camera in (('left', RIG.left), ('right', RIG.right)):
        pose = poses[f'camera_{side}']
        renderer = Renderer(camera, [], noise_sigma=0.0, blur_sigma=0.0)
        rendered = renderer.object_coverage(obj, pose)
        vs, us = np.nonzero(rendered > 0.0)
        box = (int(us.min()) - 2, int(vs.min()) - 2, int(us.max()) + 3, int(vs.max()) + 3)
        reference = coverage(camera, pose, rotation, position, profile, box, sub=12)
        rendered = rendered[box[1]:box[3], box[0]:box[2]]
        pb, pt = camera.project_raw(transform_points(invert_transform(pose), ends_world))
        axis = (pt - pb) / np.linalg.norm(pt - pb)
        centre, half = 0.5 * (pb + pt), 0.5 * float(np.linalg.norm(pt - pb))
        errors = np.subtract(_silhouette_measures(rendered, box, centre, axis, half - 4.0),
                             _silhouette_measures(reference, box, centre, axis, half - 4.0))
        assert np.all(np.abs(errors) < 0.04), (side, errors)
