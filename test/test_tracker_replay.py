"""tracker node on a replayed image bag: the same tracks and salient object as the offline
``track_bag`` (live = offline), bad input warned about and dropped, gaze controller commands."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest
import rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import CameraInfo, Image, JointState
from std_msgs.msg import Float64MultiArray, String
from visualization_msgs.msg import MarkerArray

from ts_bringup.node_harness import in_process_ros
from ts_tracker import conversions as conv
from ts_tracker.camera_model import StereoRig
from ts_tracker.offline import track_bag
from ts_tracker.synthetic import Cylinder, render_pair, write_synthetic_bag

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE_50 = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
HISTORY_600 = QoSProfile(depth=600, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
SENSOR = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT)


class Probe:
    """In-process node that records tracker output and can publish inputs."""

    def __init__(self, env: dict[str, str]) -> None:
        in_process_ros(env)
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx)
        self.node = rclpy.create_node('tracker_probe', context=self.ctx)
        self.objects: list[tuple[float, dict]] = []
        self.salient: list[str] = []
        self.commands: list[tuple[float, float]] = []
        # transient local: the tracker keeps a 600-frame history, so frames it sent before
        # this reader matched it (discovery can take seconds on a loaded machine) still come
        self.node.create_subscription(MarkerArray, '/tracker/objects', self._on_objects,
                                      HISTORY_600)
        self.node.create_subscription(String, '/attention/salient_object',
                                      lambda m: self.salient.append(m.data), LATCHED)
        self.node.create_subscription(Float64MultiArray, '/head_controller/commands',
                                      lambda m: self.commands.append(tuple(m.data)), 10)
        self.executor = rclpy.executors.SingleThreadedExecutor(context=self.ctx)
        self.executor.add_node(self.node)

    def _on_objects(self, msg: MarkerArray) -> None:
        self.objects.append(conv.markers_to_observations(msg))

    def spin(self, seconds: float, until=None) -> None:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline and not (until and until()):
            self.executor.spin_once(timeout_sec=0.05)

    def close(self) -> None:
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.ctx)


@pytest.mark.flaky(reruns=1)  # one rerun after a machine stall: docs/robustness.md
def test_live_tracker_equals_offline(ros_graph, tmp_path: Path) -> None:
    bag = tmp_path / 'synthetic'
    write_synthetic_bag(bag, frames=60)
    offline = track_bag(bag)
    probe = Probe(ros_graph.env)
    try:
        ros_graph.start('tracker', 'tracker', '--ros-args', '-p', 'warn_throttle_s:=0.0')
        ros_graph.wait_log('tracker', 'tracker ready')
        play = ros_graph.start('play', 'bag_play', str(bag), '--wait-for-subscribers',
                               '/stereo/left/image_raw/compressed', '/head/joint_states')
        probe.spin(60.0, until=lambda: play.popen.poll() is not None)
        assert ros_graph.wait_exit('play') == 0, play.log()
        probe.spin(10.0, until=lambda: len(probe.objects) >= len(offline.frames))
    finally:
        probe.close()
    live = {round(t, 6): obs for t, obs in probe.objects}
    assert len(live) >= 0.95 * len(offline.frames)  # best-effort images: allow a rare drop
    common = 0
    for stamp, obs in offline.frames:
        got = live.get(round(stamp, 6))
        if got is None:
            continue
        common += 1
        assert set(got) == set(obs)
        for name, (p, q) in obs.items():
            np.testing.assert_allclose(got[name][0], p, atol=1e-9)
            np.testing.assert_allclose(got[name][1], q, atol=1e-9)
    assert common >= 0.95 * len(offline.frames)
    assert 'red' in probe.salient
    assert offline.salient_per_segment() == {0: 'red'}



@pytest.mark.timeout(120)
@pytest.mark.flaky(reruns=1)  # one rerun after a machine stall: docs/robustness.md
def test_a_looped_bag_is_tracked_in_every_pass(ros_graph, tmp_path: Path) -> None:
    """bag_play --loop: the stamps jump back at each pass; the tracker starts over instead of
    keeping the last pass's head states (which crowded the new ones out: most of a pass's
    pairs dropped for want of a head state)."""
    bag = tmp_path / 'synthetic'
    write_synthetic_bag(bag, frames=60)  # 4 s at 15 Hz: longer than the head states' 3 s
    probe = Probe(ros_graph.env)
    try:
        tracker = ros_graph.start('tracker', 'tracker', '--ros-args', '-p',
                                  'warn_throttle_s:=0.0')
        ros_graph.wait_log('tracker', 'tracker ready')
        ros_graph.start('play', 'bag_play', str(bag), '--loop', '--rate', '2',
                        '--wait-for-subscribers', '/stereo/left/image_raw/compressed',
                        '/head/joint_states')
        probe.spin(60.0, until=lambda: len(probe.objects) >= 125)
        ros_graph.stop('play')
    finally:
        probe.close()
    stamps = [t for t, _ in probe.objects]
    starts = [0] + [k for k in range(1, len(stamps)) if stamps[k] < stamps[k - 1] - 1.0]
    assert len(starts) >= 2, (len(stamps), tracker.log()[-2000:])
    # the second pass, whole (best-effort images: a rare drop allowed)
    second = (starts[2] if len(starts) > 2 else len(stamps)) - starts[1]
    assert second >= 55, (second, tracker.log()[-2000:])
    assert 'start over' in tracker.log()


@pytest.mark.timeout(120)
@pytest.mark.flaky(reruns=1)  # one rerun after a machine stall: docs/robustness.md
def test_parameters_set_on_the_running_tracker_take_effect(ros_graph, tmp_path: Path) -> None:
    """``ros2 param set``: a value the configuration refuses is refused with its reason, the
    object list needs a restart, and a colour range takes effect on the next pairs."""
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient

    bag = tmp_path / 'synthetic'
    write_synthetic_bag(bag, frames=30)
    probe = Probe(ros_graph.env)
    client = AsyncParameterClient(probe.node, 'tracker')

    def set_parameter(name: str, value):
        future = client.set_parameters([Parameter(name, value=value)])
        probe.spin(15.0, until=future.done)
        assert future.done(), f'no answer to setting {name}'
        (result,) = future.result().results
        return result

    try:
        tracker = ros_graph.start('tracker', 'tracker', '--ros-args', '-p',
                                  'warn_throttle_s:=0.0')
        ros_graph.wait_log('tracker', 'tracker ready')
        assert client.wait_for_services(timeout_sec=15.0)
        refused = set_parameter('red.min_area_px', -1.0)
        assert not refused.successful and 'min_area_px' in refused.reason, refused.reason
        fixed = set_parameter('objects', ['red'])
        assert not fixed.successful and 'restart' in fixed.reason, fixed.reason
        taken = set_parameter('red.hsv_ranges', [90, 120, 60, 100, 255, 255])  # nothing is cyan
        assert taken.successful, taken.reason
        play = ros_graph.start('play', 'bag_play', str(bag), '--wait-for-subscribers',
                               '/stereo/left/image_raw/compressed', '/head/joint_states')
        probe.spin(60.0, until=lambda: play.popen.poll() is not None)
        assert ros_graph.wait_exit('play') == 0, play.log()
        probe.spin(3.0)
    finally:
        probe.close()
    log = tracker.log()
    assert "object 'red': colour matches nothing" in log, log[-2000:]
    assert not any('red' in seen for _, seen in probe.objects)

def test_bad_input_is_warned_about_and_dropped(ros_graph) -> None:
    probe = Probe(ros_graph.env)
    rig = StereoRig.default()
    pub = {
        'left': probe.node.create_publisher(Image, '/stereo/left/image_raw', SENSOR),
        'right': probe.node.create_publisher(Image, '/stereo/right/image_raw', SENSOR),
        'info_left': probe.node.create_publisher(CameraInfo, '/stereo/left/camera_info', LATCHED),
        'info_right': probe.node.create_publisher(CameraInfo, '/stereo/right/camera_info',
                                                  LATCHED),
        'joints': probe.node.create_publisher(JointState, '/head/joint_states', SENSOR),
    }
    scene = [Cylinder('red', (0.0, -0.1, 0.8)), Cylinder('blue', (0.1, 0.2, 0.8))]
    left, right = render_pair(scene, 0.0, 0.3, rig)

    def send_pair(t: float, left_img=left, right_img=right, encoding='bgr8') -> None:
        for side, img in (('left', left_img), ('right', right_img)):
            msg = conv.bgr_to_image(img, t, f'camera_{side}')
            msg.encoding = encoding
            pub[side].publish(msg)

    def until_logged(send, pattern: str, timeout: float = 15.0) -> None:
        # best-effort topics: repeat the input until the tracker reports it
        deadline = time.monotonic() + timeout
        while pattern not in ros_graph.processes['tracker'].log():
            assert time.monotonic() < deadline, f'no {pattern!r} in the tracker log'
            send()
            probe.spin(0.2)

    try:
        ros_graph.start('tracker', 'tracker', '--ros-args', '-p', 'warn_throttle_s:=0.0')
        ros_graph.wait_log('tracker', 'tracker ready')
        probe.spin(5.0, until=lambda: all(p.get_subscription_count() > 0 for p in pub.values()))
        # 1. images before any camera info
        until_logged(lambda: send_pair(1.0), 'no camera info for the left camera yet')
        for side, camera in (('left', rig.left), ('right', rig.right)):
            pub[f'info_{side}'].publish(conv.camera_to_camera_info(camera, f'camera_{side}'))
        probe.spin(0.5)
        # 2. NaN head joint state
        until_logged(lambda: pub['joints'].publish(conv.head_to_joint_state(2.0, float('nan'),
                                                                            0.3)),
                     "position of 'head_pan' is nan")
        # 3. image size that does not match the camera info
        until_logged(lambda: send_pair(2.0, left[:240, :320], right[:240, :320]),
                     'but its camera info says 640x480')
        # 4. an encoding that the tracker does not read
        until_logged(lambda: send_pair(2.1, encoding='32FC1'),
                     "unsupported image encoding '32FC1'")
        # 5. an empty image
        empty = Image()
        empty.header.stamp = conv.seconds_to_stamp(2.2)
        until_logged(lambda: pub['left'].publish(empty), 'empty image')
        # 5b. images and head states without a stamp (a driver that does not stamp)
        until_logged(lambda: send_pair(0.0), 'left image has no stamp (header.stamp is 0)')
        until_logged(lambda: pub['joints'].publish(conv.head_to_joint_state(0.0, 0.0, 0.3)),
                     'head joint state has no stamp')
        # 6. a good pair is still tracked; the absent colours are named
        for k in range(5):
            pub['joints'].publish(conv.head_to_joint_state(3.0 + 0.1 * k, 0.0, 0.3))
            send_pair(3.0 + 0.1 * k)
            probe.spin(0.2)
        probe.spin(3.0, until=lambda: len(probe.objects) >= 3)
        ros_graph.wait_log('tracker', "object 'green': colour matches nothing in both views")
        assert ros_graph.processes['tracker'].alive()
    finally:
        probe.close()
    assert len(probe.objects) >= 3
    _, obs = probe.objects[-1]
    assert set(obs) == {'red', 'blue'}
    assert np.linalg.norm(obs['red'][0] - np.array([0.0, -0.1, 0.8])) < 0.005


def _gaze_pans(ros_graph, settings=None) -> list[float]:
    """The pan commands of a gaze controller that looks at a blue object at (0.2, 0.4, 0.8) m
    with an ideal neck (the joint state follows the last command), after ``settings`` (a
    function of the probe, e.g. parameters set on the running controller)."""
    probe = Probe(ros_graph.env)
    salient = probe.node.create_publisher(String, '/attention/salient_object', LATCHED)
    objects = probe.node.create_publisher(MarkerArray, '/tracker/objects', RELIABLE_50)
    joints = probe.node.create_publisher(JointState, '/head/joint_states', SENSOR)
    target = np.array([0.2, 0.4, 0.8])
    try:
        ros_graph.start('gaze', 'gaze_controller')
        ros_graph.wait_log('gaze', 'gaze_controller ready')
        if settings is not None:
            settings(probe)
        probe.spin(10.0, until=lambda: objects.get_subscription_count() > 0
                   and joints.get_subscription_count() > 0)
        salient.publish(String(data='blue'))
        deadline = time.monotonic() + 15.0
        while 'looking at: blue' not in ros_graph.processes['gaze'].log():
            assert time.monotonic() < deadline, 'gaze_controller never got the salient object'
            probe.spin(0.1)
        for k in range(45):
            pan, tilt = probe.commands[-1] if probe.commands else (0.0, 0.3)
            joints.publish(conv.head_to_joint_state(k / 30, pan, tilt))
            objects.publish(conv.observations_to_markers(
                k / 30, {'blue': (target, np.array([0.0, 0.0, 0.0, 1.0]))}))
            probe.spin(1 / 30)
        probe.spin(2.0, until=lambda: len(probe.commands) > 10)
    finally:
        probe.close()
    assert len(probe.commands) > 10
    return [c[0] for c in probe.commands]


def test_gaze_controller_turns_towards_the_salient_object(ros_graph) -> None:
    pans = _gaze_pans(ros_graph)
    assert pans[-1] > pans[0] > -0.01  # turning left (+pan) towards y = +0.4
    steps = np.abs(np.diff(pans))
    assert steps.max() <= 1.2 / 30 + 1e-6  # bounded velocity at 30 Hz


def test_gaze_settings_set_on_the_running_controller_take_effect(ros_graph) -> None:
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient

    answers = {}

    def settings(probe: Probe) -> None:
        client = AsyncParameterClient(probe.node, 'gaze_controller')
        assert client.wait_for_services(timeout_sec=15.0)
        for name, value in (('rate_hz', 10.0), ('head.pan_min', 2.0),
                            ('gaze.max_pan_velocity', 0.3)):
            future = client.set_parameters([Parameter(name, value=value)])
            probe.spin(15.0, until=future.done)
            answers[name] = future.result().results[0]

    pans = _gaze_pans(ros_graph, settings)
    assert not answers['rate_hz'].successful and 'restart' in answers['rate_hz'].reason
    assert not answers['head.pan_min'].successful
    assert 'pan_min < pan_max' in answers['head.pan_min'].reason
    assert answers['gaze.max_pan_velocity'].successful
    assert pans[-1] > pans[0] > -0.01
    # the new velocity bound at 30 Hz, not the 1.2 rad/s of the start
    assert np.abs(np.diff(pans)).max() <= 0.3 / 30 + 1e-6
