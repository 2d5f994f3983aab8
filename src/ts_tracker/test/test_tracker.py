"""Tracker core on rendered stereo pairs: accuracy, one-view objects, epipolar check, bad input."""

from __future__ import annotations

from dataclasses import replace

import cv2
import numpy as np
import pytest

from ts_tracker.camera_model import StereoRig
from ts_tracker.errors import ImageError
from ts_tracker.geometry import axis_angle_deg, quaternion_to_axis
from ts_tracker.segmentation import ObjectColour
from ts_tracker.stereo import StereoConfig
from ts_tracker.tracker import StereoTracker, TrackerConfig, _shift, objects_from_mapping


@pytest.fixture
def tracker() -> StereoTracker:
    return StereoTracker(StereoRig.default(), TrackerConfig())


def test_four_objects_are_triangulated_within_5_mm(tracker, render, cylinder) -> None:
    scene = [cylinder('red', (0.0, -0.15, 0.8)), cylinder('green', (0.2, 0.1, 0.78)),
             cylinder('blue', (-0.15, 0.25, 0.85)), cylinder('yellow', (0.35, -0.3, 0.8))]
    left, right = render(scene, pan=0.0, tilt=0.35)
    result = tracker.process(1.0, left, right, 0.0, 0.35)
    assert set(result.objects) == {'red', 'green', 'blue', 'yellow'}
    for obj in scene:
        error = np.linalg.norm(result.objects[obj.name].position - np.asarray(obj.centre))
        assert error < 0.005, (obj.name, error)
        # upright cylinders: axis is world z
        assert axis_angle_deg(result.objects[obj.name].axis, [0, 0, 1]) < 3.0


def test_tilted_bottle_axis_within_3_degrees_and_quaternion_z_is_axis(
    tracker, render, cylinder
) -> None:
    for axis in ((0.5, 0.3, 0.8), (0.0, 0.7, 0.7), (0.6, -0.2, 0.6)):
        scene = [cylinder('blue', (0.1, 0.05, 0.85), axis=axis, radius=0.025, height=0.2)]
        left, right = render(scene, pan=0.05, tilt=0.3)
        pose = tracker.process(0.0, left, right, 0.05, 0.3).objects['blue']
        assert pose.axis_measured
        assert axis_angle_deg(pose.axis, axis) < 3.0, axis
        assert pose.axis[2] > 0  # upward sign when first seen
        np.testing.assert_allclose(quaternion_to_axis(pose.quaternion), pose.axis, atol=1e-9)
        tracker.reset()


def test_axis_sign_is_continuous_when_the_object_tips_over(tracker, render, cylinder) -> None:
    previous = None
    for angle in np.radians(np.arange(60, 125, 8)):
        axis = (0.0, np.sin(angle), np.cos(angle))  # tips past horizontal towards -z
        scene = [cylinder('red', (0.1, 0.0, 0.85), axis=axis, radius=0.02, height=0.2)]
        left, right = render(scene, tilt=0.3)
        pose = tracker.process(0.0, left, right, 0.0, 0.3).objects['red']
        if previous is not None:
            assert np.dot(pose.axis, previous) > 0.9
        previous = pose.axis
    assert previous[2] < 0  # followed the tip-over instead of flipping back up


def test_object_in_one_view_only_is_not_reported(tracker, render, cylinder) -> None:
    scene = [cylinder('red', (0.1, 0.0, 0.85))]
    left, right = render(scene, tilt=0.3)
    right[:] = 120
    result = tracker.process(0.0, left, right, 0.0, 0.3)
    assert 'red' not in result.objects
    assert result.missing['red'] == "no blob in the right view's search window"
    assert result.missing['green'] == 'colour matches nothing in both views'


def test_epipolar_check_rejects_blobs_on_different_rows(tracker, render, cylinder) -> None:
    left, _ = render([cylinder('green', (0.1, 0.0, 0.95))], tilt=0.3)
    _, right = render([cylinder('green', (0.1, 0.0, 0.80))], tilt=0.3)  # other row, same colour
    result = tracker.process(0.0, left, right, 0.0, 0.3)
    assert 'green' not in result.objects
    assert result.missing['green'] == 'no epipolar-consistent blob pair'


def test_head_pose_is_applied(tracker, render, cylinder) -> None:
    scene = [cylinder('yellow', (0.0, 0.4, 0.8))]
    left, right = render(scene, pan=0.35, tilt=0.3)
    right_result = tracker.process(0.0, left, right, 0.35, 0.3).objects['yellow']
    assert np.linalg.norm(right_result.position - np.array([0.0, 0.4, 0.8])) < 0.005
    wrong = tracker.process(0.0, left, right, 0.0, 0.3).objects['yellow']
    assert np.linalg.norm(wrong.position - np.array([0.0, 0.4, 0.8])) > 0.1


def test_image_size_mismatch_raises(tracker) -> None:
    with pytest.raises(ImageError, match='calibration is 640x480'):
        tracker.process(0.0, np.zeros((240, 320, 3), np.uint8), np.zeros((240, 320, 3), np.uint8),
                        0.0, 0.0)


def test_objects_from_mapping_round_trip_and_errors() -> None:
    objects = objects_from_mapping({'red': {'hsv_ranges': [[0, 100, 50, 10, 255, 255]],
                                            'min_area_px': 20}})
    assert objects[0].hsv_ranges == (((0, 100, 50), (10, 255, 255)),)
    assert objects[0].min_area_px == 20
    with pytest.raises(ValueError, match='6 numbers'):
        objects_from_mapping({'red': {'hsv_ranges': [[0, 100, 50]]}})
    with pytest.raises(ValueError, match='outside H'):
        ObjectColour('x', (((0, 0, 0), (200, 255, 255)),))


def test_right_view_search_window_gives_the_poses_of_the_whole_view(render, cylinder) -> None:
    scene = [cylinder('red', (0.0, -0.15, 0.8)), cylinder('green', (0.2, 0.1, 0.78)),
             cylinder('blue', (-0.15, 0.25, 0.85), axis=(0.5, 0.3, 0.8), radius=0.025,
                      height=0.2),
             cylinder('yellow', (0.35, -0.3, 0.8))]
    left, right = render(scene, pan=0.0, tilt=0.35)
    # green patches in the right view only: far above the objects, and right of where any
    # of them can be seen (a negative disparity)
    right[20:50, 300:330] = (60, 200, 40)
    right[300:330, 600:630] = (60, 200, 40)
    windowed = StereoTracker(StereoRig.default(), TrackerConfig())
    whole = StereoTracker(StereoRig.default(), replace(
        TrackerConfig(), stereo=StereoConfig(right_search_window=False)))
    window = windowed._right_window(windowed._segmenter.detect(left))
    # the patches are outside and the window is a fraction of the view: the test tests it
    assert window[0] > 50 and window[1] - window[0] < 240 and window[3] < 600
    assert len(windowed._segmenter.detect(right, window).blobs['green']) == 1
    assert len(windowed._segmenter.detect(right).blobs['green']) == 3
    # and one across the window's top edge: cut by the window, so not a candidate (its part
    # inside would have a centroid on the objects' rows)
    right[window[0] - 12:window[0] + 10, 40:70] = (60, 200, 40)
    detections = windowed._segmenter.detect(right, window)
    assert len(detections.blobs['green']) == 1 and detections.cut_by_window['green'] == 1
    a = windowed.process(0.0, left, right, 0.0, 0.35)
    b = whole.process(0.0, left, right, 0.0, 0.35)
    assert set(a.objects) == set(b.objects) == {'red', 'green', 'blue', 'yellow'}
    for name in a.objects:
        np.testing.assert_array_equal(a.objects[name].position, b.objects[name].position)
        np.testing.assert_array_equal(a.objects[name].axis, b.objects[name].axis)


def test_shift_bounds_how_far_rectification_moves_a_pixel() -> None:
    rig = StereoRig.default()
    roll = np.radians(3.0)
    R = np.array([[np.cos(roll), -np.sin(roll), 0.0], [np.sin(roll), np.cos(roll), 0.0],
                  [0.0, 0.0, 1.0]])
    camera = replace(rig.left, D=np.array([-0.2, 0.05, 0.001, -0.001, 0.0]), R=R)
    shift = np.array(_shift(camera))[::-1]  # (columns, rows)
    assert shift.min() > 10.0  # a 3 deg roll moves the corners by about 17 px
    rng = np.random.default_rng(4)
    raw = rng.uniform([0.0, 0.0], [camera.width, camera.height], size=(5000, 2))
    moved = np.abs(camera.rectify_point(raw) - raw).max(axis=0)
    assert np.all(moved <= shift + 0.05)
    assert np.all(moved > shift - 1.0)


def test_an_object_hidden_in_part_in_one_view_only_is_not_triangulated(tracker, render,
                                                                        cylinder) -> None:
    # seed 702's place bag: a red cylinder passing in front of the yellow box hid 30-40 % of
    # it in the right view only; the narrower right blob shifted the disparity and the box was
    # reported 9-15 cm off, which made ts_select pick a task space of the unmoved box
    left, right = render([cylinder('yellow', (0.25, 0.0, 0.8))], pan=0.0, tilt=0.35)
    assert 'yellow' in tracker.process(1.0, left, right, 0.0, 0.35).objects
    hsv = cv2.cvtColor(right, cv2.COLOR_BGR2HSV)
    mask = cv2.inRange(hsv, (20, 100, 100), (35, 255, 255))
    columns, rows = np.flatnonzero(mask.any(axis=0)), np.flatnonzero(mask.any(axis=1))
    width = columns[-1] - columns[0] + 1

    def covered(fraction: float, colour: tuple[int, int, int]) -> np.ndarray:
        """The right view with the box's right ``fraction`` painted over in ``colour``."""
        image = right.copy()
        cut = columns[-1] + 1 - int(fraction * width)
        image[rows[0] - 5:rows[-1] + 6, cut:columns[-1] + 12] = colour
        return image

    # hidden by another tracked object (a red occluder): refused
    result = tracker.process(2.0, left, covered(0.35, (30, 30, 200)), 0.0, 0.35)
    assert 'yellow' not in result.objects
    assert result.missing['yellow'] == 'no epipolar-consistent blob pair'
    # hidden by something untracked (grey): the views of a thin box alone differ by up to
    # 1.27x, so a narrower view alone is no reason to refuse the pair
    assert 'yellow' in tracker.process(3.0, left, covered(0.35, (110, 110, 110)), 0.0,
                                       0.35).objects
    # a red occluder over a tenth of it: within the width ratio
    assert 'yellow' in tracker.process(4.0, left, covered(0.1, (30, 30, 200)), 0.0, 0.35).objects
