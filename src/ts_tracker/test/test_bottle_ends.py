"""The bottle's end ellipses (no DDS): the bulge fit, and the elevation it gives the tracker."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import cv2
import numpy as np
import pytest

from ts_tracker.bottle_ends import cap_darkness, end_bulge
from ts_tracker.camera_model import StereoRig
from ts_tracker.geometry import axis_angle_deg
from ts_tracker.segmentation import SegmentationConfig
from ts_tracker.stereo import StereoConfig
from ts_tracker.tracker import DEFAULT_OBJECTS, StereoTracker, TrackerConfig


def _bar_with_elliptic_end(angle: float, radius: float, bulge: float, end: float,
                           supersample: int = 8) -> np.ndarray:
    """Coverage (100 x 120) of a bar of half-width ``radius`` along the direction ``angle``
    from the centre (60, 50) that ends at ``end`` px in a half ellipse of semi-axis ``bulge``
    (exact area coverage, from a supersampled drawing)."""
    size = (100 * supersample, 120 * supersample)
    v, u = (np.mgrid[0:size[0], 0:size[1]] + 0.5) / supersample
    du, dv = u - 60.0, v - 50.0
    s = du * math.cos(angle) + dv * math.sin(angle)
    t = -du * math.sin(angle) + dv * math.cos(angle)
    inside_bar = (np.abs(t) <= radius) & (s >= -40.0) & (s <= end)
    cap = (s > end) & (((s - end) / max(bulge, 1e-9)) ** 2 + (t / radius) ** 2 <= 1.0)
    fine = (inside_bar | cap).astype(np.float32)
    return cv2.resize(fine, (120, 100), interpolation=cv2.INTER_AREA)


@pytest.mark.parametrize(('angle_deg', 'bulge'), [(0.0, 0.0), (0.0, 2.5), (17.0, 1.2),
                                                    (-28.0, 4.0), (180.0, 3.0)])
def test_the_bulge_fit_finds_the_end_ellipse(angle_deg: float, bulge: float) -> None:
    angle = math.radians(angle_deg)
    coverage = _bar_with_elliptic_end(angle, 15.0, bulge, 30.3)
    origin = (7, 11)  # the coverage's first pixel in the view
    direction = np.array([math.cos(angle), math.sin(angle)])
    # the centre in pixel-index coordinates (a pixel's index is its centre, as for moments)
    start = np.array([59.5 + origin[0], 49.5 + origin[1]])
    s_c, e, residual = end_bulge(coverage, origin, start, direction, 15.0, 50.0)
    assert s_c == pytest.approx(30.3, abs=0.06)
    assert e == pytest.approx(bulge, abs=0.12)
    assert residual < 0.05
    # a 0/255 mask is read as coverage too
    s_c_mask, _, _ = end_bulge((coverage > 0.5).astype(np.uint8) * 255, origin, start,
                               direction, 15.0, 50.0)
    assert s_c_mask == pytest.approx(30.3, abs=1.0)  # jagged edges
    assert end_bulge(coverage, origin, start, direction, 1.5, 50.0) is None  # too narrow


def _bar_with_cap_face(angle: float, radius: float, face: float, end: float, cap_luma: float,
                       supersample: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """(coverage, grey BGR image) of :func:`_bar_with_elliptic_end`'s bar (luma 120 on 110)
    whose end is the outer half of a rim ellipse of semi-axis ``face`` centred ``face`` px
    inside ``end``, the whole ellipse a cap face of luma ``cap_luma`` (the view facing the cap;
    ``face`` 0: an end seen edge-on), both blurred by 0.7 px as a lens would."""
    size = (100 * supersample, 120 * supersample)
    v, u = (np.mgrid[0:size[0], 0:size[1]] + 0.5) / supersample
    du, dv = u - 60.0, v - 50.0
    s = du * math.cos(angle) + dv * math.sin(angle)
    t = -du * math.sin(angle) + dv * math.cos(angle)
    centre = end - face
    in_face = ((s - centre) / max(face, 1e-9)) ** 2 + (t / radius) ** 2 <= 1.0
    inside = ((np.abs(t) <= radius) & (s >= -40.0) & (s <= centre)) | (in_face & (s > centre))
    luma = np.where(inside, np.where(in_face, cap_luma, 120.0), 110.0).astype(np.float32)
    coverage = cv2.resize(inside.astype(np.float32), (120, 100), interpolation=cv2.INTER_AREA)
    luma = cv2.resize(luma, (120, 100), interpolation=cv2.INTER_AREA)
    coverage, luma = (cv2.GaussianBlur(x, (0, 0), 0.7) for x in (coverage, luma))
    image = np.repeat(np.clip(np.rint(luma), 0, 255).astype(np.uint8)[:, :, None], 3, axis=2)
    return coverage, image


@pytest.mark.parametrize(('angle_deg', 'face'), [(0.0, 0.4), (0.0, 2.2), (23.0, 1.0),
                                                  (-160.0, 3.5)])
def test_the_cap_face_darkness_measures_the_face_width(angle_deg: float, face: float) -> None:
    angle = math.radians(angle_deg)
    coverage, image = _bar_with_cap_face(angle, 15.0, face, 30.3, cap_luma=70.0)
    origin = (7, 11)
    direction = np.array([math.cos(angle), math.sin(angle)])
    start = np.array([59.5 + origin[0], 49.5 + origin[1]])
    s_c, e, _ = end_bulge(coverage, origin, start, direction, 15.0, 50.0)
    k = 0.0
    a, depth, body = cap_darkness(image, coverage, origin, start, direction, 15.0, (s_c, e, k))
    assert body == pytest.approx(120.0, abs=1.0)
    # a = (body - cap luma) x the face's semi-axis: 50 x face
    assert a == pytest.approx(50.0 * face, rel=0.1, abs=2.0)
    if face >= 2.0:  # wider than the blur: the dip reaches the cap's luma
        assert depth == pytest.approx(50.0, abs=5.0)
    else:
        assert depth < 50.0


def test_no_cap_face_no_darkness() -> None:
    # the view sees the body's side up to the end (the face turned away): a about 0; and a
    # face as light as the body shows nothing either
    for face, cap_luma in ((2.0, 120.0), (0.0, 70.0)):
        coverage, image = _bar_with_cap_face(0.0, 15.0, face, 30.3, cap_luma=cap_luma)
        origin = (7, 11)
        start = np.array([59.5 + origin[0], 49.5 + origin[1]])
        fit = end_bulge(coverage, origin, start, np.array([1.0, 0.0]), 15.0, 50.0)
        a, depth, _ = cap_darkness(image, coverage, origin, start, np.array([1.0, 0.0]), 15.0,
                                   (fit[0], fit[1], 0.0))
        assert abs(a) < 2.0 and depth < 3.0, (face, cap_luma, a, depth)


def _bottle_tracker(end_ellipses: bool) -> StereoTracker:
    # a cylinder is a bottle whose profile is one ring radius; linear edges as the object files
    objects = tuple(replace(o, shape='bottle', size_m=(0.05, 0.05, 0.2),
                            profile=(1.0, 0.0, 1.0, 1.0)) if o.name == 'red' else o
                    for o in DEFAULT_OBJECTS)
    stereo = StereoConfig(end_ellipse_max_deg=30.0 if end_ellipses else 0.0)
    segmentation = SegmentationConfig(edge_ramp=15.0, hue_ramp=20.0, linear_edges=True)
    return StereoTracker(StereoRig.default(),
                         TrackerConfig(objects=objects, segmentation=segmentation, stereo=stereo))


def test_end_ellipses_give_the_elevation_of_a_bottle_along_the_baseline(render, cylinder
                                                                         ) -> None:
    """A cylinder lying along the baseline (world y), tilted towards or away from the cameras
    (about the line across, in the horizontal plane) by a few degrees: with the end ellipses
    the axis is within 2 deg, without them (the two-cue axis alone) worse."""
    with_ends, without = [], []
    for tilt_deg in (-7.0, -3.0, 2.0, 5.0, 8.0):
        t = math.radians(tilt_deg)
        axis = (math.sin(t), math.cos(t), 0.0)  # tilted in depth (world x: towards the head)
        scene = [cylinder('red', (0.1, 0.0, 0.85), axis=axis, radius=0.025, height=0.2)]
        left, right = render(scene, tilt=0.3, noise=1.0)
        for tracker, errors in ((_bottle_tracker(True), with_ends),
                                (_bottle_tracker(False), without)):
            pose = tracker.process(0.0, left, right, 0.0, 0.3).objects['red']
            assert pose.axis_measured
            errors.append(axis_angle_deg(pose.axis, axis) if pose.axis @ axis >= 0
                          else axis_angle_deg(-pose.axis, axis))
    assert max(with_ends) < 2.0, with_ends
    assert np.mean(with_ends) < np.mean(without), (with_ends, without)


def test_a_face_seen_dark_before_makes_candidates_that_would_show_it_unlikely() -> None:
    from ts_tracker.bottle_ends import BottleEnds
    from ts_tracker.bottle_prior import BottleModel

    ends = BottleEnds(BottleModel(0.065, 0.2), StereoRig.default())
    # per view, the face width three candidate elevations predict; neither view dips
    faces = [np.array([0.0, 1.0, 2.0]), np.array([0.0, 0.0, 0.5])]
    caps = [(0.5, 2.0, 120.0), (-0.3, 1.5, 118.0)]
    assert not ends._cap_cost(caps, faces).any()  # no face seen yet: no opinion
    ends._seen_contrast = 40.0  # a face seen 40 luma levels darker than the body
    cost = ends._cap_cost(caps, faces)
    assert cost[0] < 1.0 < cost[1] < cost[2]
    ends.reset()
    assert not ends._cap_cost(caps, faces).any()


def test_a_least_contrast_makes_candidates_that_would_show_a_face_unlikely_before_any() -> None:
    from ts_tracker.bottle_ends import BottleEnds
    from ts_tracker.bottle_prior import BottleModel

    faces = [np.array([0.0, 1.0, 2.0]), np.array([0.0, 0.0, 0.5])]
    caps = [(0.5, 2.0, 120.0), (-0.3, 1.5, 118.0)]  # neither view dips
    ends = BottleEnds(BottleModel(0.065, 0.2), StereoRig.default(), cap_min_contrast=10.0)
    cost = ends._cap_cost(caps, faces)
    assert cost[0] < 1.0 < cost[1] < cost[2]
    flat = BottleEnds(BottleModel(0.065, 0.2), StereoRig.default())  # no assumption: flat light
    assert not flat._cap_cost(caps, faces).any()


_POUR_PROFILE = (1.0, 0.0, 1.0, 0.62, 0.75, 0.72, 0.36, 0.8, 0.36, 1.0)


def _tips_at(ends, centre: np.ndarray, elevation_deg: float, scale: float, bias_px: float
             ) -> tuple[np.ndarray, int, list]:
    """The candidate axes of ``BottleEnds.refine`` about the baseline direction at ``centre``,
    the candidate nearest ``elevation_deg`` and the tips a silhouette at that elevation shows,
    lengths scaled by ``scale`` (the bottle farther than ``centre`` by 1 / scale) plus
    ``bias_px`` (edges matted that far out)."""
    from ts_tracker.bottle_ends import _ELEVATIONS

    sight = centre / np.linalg.norm(centre)
    across = np.array([1.0, 0.0, 0.0]) - sight[0] * sight
    across /= np.linalg.norm(across)
    axes = np.cos(_ELEVATIONS)[:, None] * across + np.sin(_ELEVATIONS)[:, None] * sight
    k = int(np.argmin(np.abs(_ELEVATIONS - math.radians(elevation_deg))))
    directions = []
    for camera in (ends.rig.left, ends.rig.right):
        ends_px = camera.project_rectified(np.stack([
            centre - ends._below_reference * axes[k], centre + ends._above_reference * axes[k],
            centre]))
        directions.append(tuple((p - ends_px[2]) / np.linalg.norm(p - ends_px[2])
                                for p in ends_px[:2]))
    lengths = scale * ends.predicted_tips(centre, axes, directions)[:, k] + bias_px
    tips = [(lengths[2 * v] * directions[v][0], lengths[2 * v + 1] * directions[v][1])
            for v in range(2)]
    return axes, k, tips


@pytest.mark.parametrize('elevation_deg', [-9.0, -4.0, 3.0, 7.0])
def test_the_tips_give_the_elevation_and_the_depth_of_a_bottle_the_centre_misplaces(
        elevation_deg: float) -> None:
    """Tips of a bottle 1.5 % farther than the centre passed (all lengths 1.5 % short), matted
    0.2 px wide: the tips' cost is least within 1 deg of the true elevation, and their
    scale without the bias gives the depth within 0.1 %; without the common scale (its prior
    tight) the cost is least elsewhere."""
    from ts_tracker.bottle_ends import _ELEVATIONS, BottleEnds
    from ts_tracker.bottle_prior import BottleModel

    centre = np.array([0.04, 0.03, 1.15])
    model = BottleModel(0.065, 0.2, _POUR_PROFILE)
    ends = BottleEnds(model, StereoRig.default(), tip_bias_px=0.2)
    axes, k, tips = _tips_at(ends, centre, elevation_deg, 1.0 / 1.015, 0.2)
    cost, scale, scale_std = ends._tip_cost(centre, axes, tips)
    best = int(np.argmin(cost))
    assert abs(math.degrees(_ELEVATIONS[best] - _ELEVATIONS[k])) <= 1.0, (best, k)
    depth = centre[2] / scale[k]
    assert abs(depth / (1.015 * centre[2]) - 1.0) < 1e-3, depth
    assert 0.001 < scale_std[k] / scale[k] < 0.01  # 0.35 px over four ~38 px tips
    rigid = BottleEnds(model, StereoRig.default(), tip_bias_px=0.2, tip_scale_std=1e-6)
    rigid_best = int(np.argmin(rigid._tip_cost(centre, axes, tips)[0]))
    assert abs(math.degrees(_ELEVATIONS[rigid_best] - _ELEVATIONS[k])) > 1.0, rigid_best


def test_the_tips_depth_is_weighed_against_the_centroids() -> None:
    """The matcher moves a bottle's position along its ray from the left camera to the
    inverse-variance mean of the centroids' depth and the tips'."""
    from ts_tracker.stereo import StereoMatcher

    matcher = StereoMatcher(StereoRig.default(), StereoConfig(centroid_depth_std=0.01))
    position = np.array([0.1, -0.05, 1.0])
    moved = matcher._with_tip_depth(position, 1.02, 0.0025)  # weights 16 : 1
    assert moved[2] == pytest.approx((16.0 * 1.02 + 1.0) / 17.0)
    assert np.allclose(np.cross(moved, position), 0.0)  # the same ray
    assert np.allclose(matcher._with_tip_depth(position, 1.02, 1.0), position, atol=2e-4)


def _bottle_views(tracker: StereoTracker, name: str, centre_world: np.ndarray,
                  axis_world: np.ndarray, tilt: float, supersample: int = 8
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Both views (BGR) of the pour profile's bottle (the tracker's model of object ``name``)
    on a grey room, each profile frustum filled as the convex hull of its two rim circles on a
    ``supersample`` times finer grid and averaged down: coverage exact to a few hundredths of a
    pixel, so what the tips see is the model's geometry (the synthetic renderer's antialiased
    hulls grow a silhouette by a fraction of a pixel)."""
    from ts_tracker.camera_model import invert_transform, transform_points
    from ts_tracker.head_kinematics import DEFAULT_GEOMETRY, camera_poses

    model = tracker._bottle_ends[name].model
    rims = model.rim_points(centre_world, axis_world[None], 96)[0]
    poses = camera_poses(0.0, tilt, DEFAULT_GEOMETRY)
    colour = np.array([30.0, 30.0, 220.0])
    views = []
    for camera, frame in ((tracker.rig.left, 'camera_left'), (tracker.rig.right, 'camera_right')):
        fine = np.zeros((camera.height * supersample, camera.width * supersample), np.uint8)
        T = invert_transform(poses[frame])
        for lower, upper in itertools.pairwise(rims):
            uv = camera.project_raw(transform_points(T, np.vstack([lower, upper])))
            # fine pixel j covers [j, j + 1) / supersample of a view pixel whose centre is 0
            corners = (uv + 0.5) * supersample - 0.5
            hull = cv2.convexHull(np.round(corners * 16).astype(np.int32))
            cv2.fillConvexPoly(fine, hull, 255, lineType=cv2.LINE_8, shift=4)
        coverage = cv2.resize(fine.astype(np.float32) / 255.0, (camera.width, camera.height),
                              interpolation=cv2.INTER_AREA)[..., None]
        views.append(np.round(coverage * colour + (1.0 - coverage) * 120.0).astype(np.uint8))
    return views[0], views[1]


@pytest.mark.parametrize('lean_deg', [-6.0, 0.0, 5.0])
def test_the_tips_refine_the_elevation_of_a_standing_bottle(lean_deg: float) -> None:
    """A standing bottle seen from above, leaning in depth by a few degrees (its axis well away
    from the epipolar plane): the tips alone are least within 0.5 deg of the true elevation, so
    a two-cue elevation 2 deg off is pulled towards it by the tips (the matcher's plane error,
    1-2 deg at 1 m, weighing the two; by 0.2-0.9 deg: the tips change little with the
    elevation of a standing bottle), and kept where that error is tiny."""
    from ts_tracker.bottle_ends import _ELEVATIONS
    from ts_tracker.head_kinematics import DEFAULT_GEOMETRY, camera_poses
    from ts_tracker.stereo import rectify_blobs

    objects = tuple(replace(o, shape='bottle', size_m=(0.065, 0.065, 0.2), profile=_POUR_PROFILE)
                    if o.name == 'red' else o for o in DEFAULT_OBJECTS)
    tracker = StereoTracker(StereoRig.default(), TrackerConfig(
        objects=objects, segmentation=SegmentationConfig(edge_ramp=15.0, hue_ramp=20.0,
                                                         linear_edges=True)))
    tilt, lean = 0.3, math.radians(lean_deg)
    centre_world = np.array([0.1, 0.05, 0.85])
    axis_world = np.array([math.sin(lean), 0.0, math.cos(lean)])
    left, right = _bottle_views(tracker, 'red', centre_world, axis_world, tilt)
    blobs = [tracker._segmenter.detect(view).blobs['red'][0] for view in (left, right)]
    T = camera_poses(0.0, tilt, DEFAULT_GEOMETRY)['camera_left']
    R_world_rect = T[:3, :3] @ tracker.rig.left.R.T
    centre = R_world_rect.T @ (centre_world - T[:3, 3])
    ends = tracker._bottle_ends['red']
    sight, across, elevation = ends._elevation_frame(*blobs, R_world_rect.T @ axis_world, centre)
    # the tips alone, over the whole candidate range
    views = ends._view_ends(*blobs, R_world_rect.T @ axis_world, centre)
    axes = np.cos(_ELEVATIONS)[:, None] * across + np.sin(_ELEVATIONS)[:, None] * sight
    cost = ends._tip_cost(centre, axes, [tip for *_, tip in views])[0]
    assert abs(math.degrees(_ELEVATIONS[int(np.argmin(cost))] - elevation)) < 0.5
    rectified = [rectify_blobs(camera, [blob])[0]
                 for camera, blob in zip((tracker.rig.left, tracker.rig.right), blobs,
                                         strict=True)]
    std = tracker._matcher._plane_elevation_std(*rectified)
    assert math.radians(1.0) < std < math.radians(2.0)
    for offset in (-2.0, 2.0):
        measured = elevation + math.radians(offset)
        upwards = math.cos(measured) * across + math.sin(measured) * sight
        refined = ends.refine_with_tips(*blobs, upwards, centre, std)
        error = math.degrees(math.atan2(refined.axis @ sight, refined.axis @ across) - elevation)
        assert 0.0 < error * offset < 0.95 * offset * offset, (offset, error)
        kept = ends.refine_with_tips(*blobs, upwards, centre, math.radians(0.05))
        kept_error = math.atan2(kept.axis @ sight, kept.axis @ across) - elevation
        assert abs(math.degrees(kept_error) - offset) < 0.1


def test_the_support_of_a_projected_rim_is_its_farthest_point() -> None:
    """The tips' rim reach (48 points and a parabola) against 20000 points of the circle."""
    from ts_tracker.bottle_ends import _support
    from ts_tracker.bottle_prior import BottleModel

    camera = StereoRig.default().right
    model = BottleModel(0.065, 0.2, _POUR_PROFILE)
    axes = np.array([[0.0, -0.9, -0.43], [0.99, -0.1, 0.1], [0.3, 0.3, -0.9]])
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    centre = np.array([0.15, -0.05, 1.1])
    direction = np.array([0.6, -0.8])
    coarse = model.rim_points(centre, axes, 48)[:, 0]
    dense = model.rim_points(centre, axes, 20000)[:, 0]
    exact = (camera.project_rectified(dense.reshape(-1, 3)) @ direction).reshape(3, -1).max(1)
    sampled = (camera.project_rectified(coarse.reshape(-1, 3)) @ direction).reshape(3, -1)
    assert np.allclose(_support(sampled), exact, atol=2e-3)
    assert np.all(exact - sampled.max(1) > -1e-9)  # the parabola only ever adds


def test_the_prior_takes_the_offsets_at_the_axis_the_tips_refined(monkeypatch) -> None:
    """A standing bottle: once the tips have refined its elevation (to the planes' error, a
    degree or two), the bottle prior's centroid offsets are taken at the refined axis, not
    averaged over the prior's default (``axis_elevation_std_deg``, 8 deg)."""
    from ts_tracker.bottle_prior import BottlePrior
    from ts_tracker.head_kinematics import DEFAULT_GEOMETRY, camera_poses
    from ts_tracker.stereo import rectify_blobs

    objects = tuple(replace(o, shape='bottle', size_m=(0.065, 0.065, 0.2), profile=_POUR_PROFILE)
                    if o.name == 'red' else o for o in DEFAULT_OBJECTS)
    tracker = StereoTracker(StereoRig.default(), TrackerConfig(
        objects=objects, segmentation=SegmentationConfig(edge_ramp=15.0, hue_ramp=20.0,
                                                         linear_edges=True)))
    tilt = 0.3
    left, right = _bottle_views(tracker, 'red', np.array([0.1, 0.05, 0.85]),
                                np.array([0.0, 0.0, 1.0]), tilt)
    blobs = [tracker._segmenter.detect(view).blobs['red'] for view in (left, right)]
    rectified = [rectify_blobs(camera, found)
                 for camera, found in zip((tracker.rig.left, tracker.rig.right), blobs,
                                          strict=True)]
    seen = []
    correct = BottlePrior.correct

    def spy(self, *args, **kwargs):
        seen.append(kwargs.get('elevation_std'))
        return correct(self, *args, **kwargs)

    monkeypatch.setattr(BottlePrior, 'correct', spy)
    T = camera_poses(0.0, tilt, DEFAULT_GEOMETRY)['camera_left']
    up = (T[:3, :3] @ tracker.rig.left.R.T)[2]
    matcher = tracker._matcher
    assert matcher.match(*rectified, 2.0, tracker._priors['red'], up,
                         tracker._bottle_ends['red']) is not None
    assert seen == [0.0]
    # with the tips off the prior's default stands
    seen.clear()
    off = replace(matcher.config, end_tip_axis_std_deg=0.0)
    monkeypatch.setattr(matcher, 'config', off)
    matcher.match(*rectified, 2.0, tracker._priors['red'], up, tracker._bottle_ends['red'])
    assert seen == [None]
