"""Offline tracking of a small synthetic image bag (the path ts_select uses), with bad input."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from std_msgs.msg import Int32

from ts_rosbag import BagWriter
from ts_tracker import conversions as conv
from ts_tracker.camera_model import StereoRig
from ts_tracker.errors import BagInputError
from ts_tracker.offline import track_bag

RATE = 15.0
EPOCH = 1_000_000_000_000


def write_bag(path: Path, render, cylinder, frames: int = 45, bad_frame: int | None = None,
              with_info: bool = True) -> None:
    rig = StereoRig.default()
    with BagWriter(path) as bag:
        for side in ('left', 'right'):
            bag.add_topic(f'/stereo/{side}/image_raw/compressed', 'sensor_msgs/msg/CompressedImage',
                          'sensor')
            bag.add_topic(f'/stereo/{side}/camera_info', 'sensor_msgs/msg/CameraInfo', 'latched')
        bag.add_topic('/head/joint_states', 'sensor_msgs/msg/JointState', 'sensor')
        bag.add_topic('/demonstration/index', 'std_msgs/msg/Int32', 'latched')
        bag.add_topic('/sim/ground_truth', 'visualization_msgs/msg/MarkerArray', 'reliable')
        for k in range(frames):
            t = k / RATE
            ns = EPOCH + round(t * 1e9)
            shake = 0.03 * math.sin(2 * math.pi * 2.5 * t) if 0.5 <= t <= 1.5 else 0.0
            scene = [cylinder('red', (0.0, -0.1 + shake, 0.8)), cylinder('blue', (0.1, 0.15, 0.8))]
            left, right = render(scene, 0.0, 0.3, rig, seed=k)
            if k == bad_frame:
                left = left[:240, :320]
            index = 0 if t >= 1.5 else -1
            if k == 0 or index != (0 if (k - 1) / RATE >= 1.5 else -1):
                bag.write('/demonstration/index', ns, Int32(data=index))
            if with_info:
                for side, camera in (('left', rig.left), ('right', rig.right)):
                    bag.write(f'/stereo/{side}/camera_info', ns,
                              conv.camera_to_camera_info(camera, f'camera_{side}', ns * 1e-9))
            bag.write('/head/joint_states', ns, conv.head_to_joint_state(ns * 1e-9, 0.0, 0.3))
            for side, image in (('left', left), ('right', right)):
                bag.write(f'/stereo/{side}/image_raw/compressed', ns,
                          conv.bgr_to_compressed(image, ns * 1e-9, f'camera_{side}', 90))
            gt = {o.name: (np.array(o.centre), np.array([0.0, 0, 0, 1])) for o in scene}
            bag.write('/sim/ground_truth', ns, conv.observations_to_markers(ns * 1e-9, gt))


def test_track_bag_gives_tracks_salient_object_and_segments(tmp_path, render, cylinder) -> None:
    bag = tmp_path / 'bag'
    write_bag(bag, render, cylinder)
    result = track_bag(bag)
    assert len(result.frames) == 45
    assert not result.dropped
    truth = dict(result.ground_truth)
    errors = [np.linalg.norm(obs[n][0] - truth[t][n][0]) for t, obs in result.frames for n in obs]
    assert len(errors) == 90
    assert float(np.sqrt(np.mean(np.square(errors)))) < 0.005
    assert [s.index for s in result.segments] == [0]
    assert result.segments[0].start_s == pytest.approx(EPOCH * 1e-9 + 1.5334, abs=0.05)
    assert result.salient_at(EPOCH * 1e-9 + 0.3) is None
    assert result.salient_per_segment() == {0: 'red'}


def test_bad_image_in_a_bag_is_dropped_and_counted(tmp_path, render, cylinder) -> None:
    bag = tmp_path / 'bag'
    write_bag(bag, render, cylinder, frames=10, bad_frame=4)
    result = track_bag(bag)
    assert len(result.frames) == 9
    assert sum(result.dropped.values()) == 1
    assert 'left image is 320x240 but its camera info says 640x480' in next(iter(result.dropped))


def test_bag_without_camera_info_is_refused(tmp_path, render, cylinder) -> None:
    bag = tmp_path / 'bag'
    write_bag(bag, render, cylinder, frames=2, with_info=False)
    with pytest.raises(BagInputError, match='no camera info topic'):
        track_bag(bag)


def test_missing_bag_is_a_one_line_error(tmp_path) -> None:
    with pytest.raises(BagInputError):
        track_bag(tmp_path / 'nothing')
