"""``scene_sim``: the simulated stereo head and scripted teacher as a live ROS 2 node.

Publishes the stereo images (raw and JPEG), camera info, head joint states, ``/sim/ground_truth``
and ``/demonstration/index``; the neck follows ``/head_controller/commands`` within its position
and velocity limits. Simulated time advances by one joint-state period per timer tick, and the
timer runs at ``real_time_factor`` times real time; stamps are the start time plus simulated time,
and the same time goes out on ``/clock``, so nodes with ``use_sim_time`` stay consistent when
rendering cannot keep up with real time.
"""

from __future__ import annotations

import sys

import numpy as np
import rclpy
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, JointState
from std_msgs.msg import Float64MultiArray, Header, Int32
from visualization_msgs.msg import MarkerArray

from ts_pool.conversions import BOUNDARY_DEPTH, BOUNDARY_TOPIC, boundary_message
from ts_sim import conversions as conv
from ts_sim.errors import SimError
from ts_sim.scenario import load_scenario
from ts_sim.sim_gaze import SimGaze
from ts_sim.teacher import generate_demonstrations
from ts_sim.world import SimWorld, Timeline
from ts_tracker.errors import HeadStateError

SENSOR = QoSProfile(depth=5, history=HistoryPolicy.KEEP_LAST,
                    reliability=ReliabilityPolicy.BEST_EFFORT,
                    durability=DurabilityPolicy.VOLATILE)
LATCHED = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE_50 = QoSProfile(depth=50, history=HistoryPolicy.KEEP_LAST,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE)
RELIABLE = QoSProfile(depth=10, history=HistoryPolicy.KEEP_LAST,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)

PARAMETERS: dict[str, tuple[object, str]] = {
    'scenario': ('leapfrog', 'bundled scenario name or path of a scenario YAML file'),
    'seed': (7, 'seed of the teacher (placements, time warps, moving object) and the noise'),
    'n_demonstrations': (0, 'number of demonstrations; 0 = as in the scenario file'),
    'rate_hz': (15.0, 'image rate of the stereo cameras in Hz of simulated time'),
    'joint_state_rate_hz': (30.0, 'head joint state rate (a multiple of rate_hz), simulated Hz'),
    'real_time_factor': (1.0, 'simulated seconds per wall-clock second'),
    'loop': (True, 'start new demonstrations (next seed) when the scenario has finished'),
    'publish_raw': (True, 'publish sensor_msgs/Image on /stereo/*/image_raw'),
    'publish_compressed': (True, 'publish JPEG on /stereo/*/image_raw/compressed'),
    'jpeg_quality': (75, 'JPEG quality of the compressed images, 1-100'),
    'jpeg_chroma': (420, 'JPEG chroma subsampling of the compressed images: 420 (as camera '
                           'drivers write) or 444 (full-resolution chroma)'),
    'noise_sigma': (1.5, 'standard deviation of the Gaussian sensor noise, grey levels'),
    'publish_clock': (True, 'publish simulated time on /clock (for nodes with use_sim_time)'),
    'internal_gaze': (False, 'drive the head by the in-sim gaze instead of the commands'),
    'initial_pan': (0.0, 'head pan at start, rad'),
    'initial_tilt': (0.45, 'head tilt at start, rad (positive looks down)'),
}


class SceneSimNode(Node):
    """The simulated world stepping on a wall-clock timer."""

    def __init__(self) -> None:
        super().__init__('scene_sim')
        # read only: the world is built from them once (``ros2 param set`` is refused, not
        # silently ignored)
        for name, (default, description) in PARAMETERS.items():
            self.declare_parameter(name, default, ParameterDescriptor(
                description=description, read_only=True))
        p = {name: self.get_parameter(name).value for name in PARAMETERS}
        self.scenario = load_scenario(str(p['scenario']))
        self.seed = int(p['seed'])
        self.n_demos = int(p['n_demonstrations']) or None
        rate = float(p['rate_hz'])
        joint_rate = float(p['joint_state_rate_hz'])
        factor = float(p['real_time_factor'])
        if rate <= 0 or joint_rate < rate or factor <= 0:
            raise SimError(
                f'rate_hz ({rate}) must be > 0, joint_state_rate_hz ({joint_rate}) >= rate_hz '
                f'and real_time_factor ({factor}) > 0'
            )
        self.substeps = max(1, round(joint_rate / rate))
        self.dt = 1.0 / (rate * self.substeps)
        self.publish_raw = bool(p['publish_raw'])
        self.publish_compressed = bool(p['publish_compressed'])
        self.jpeg_quality = int(p['jpeg_quality'])
        self.jpeg_chroma = str(p['jpeg_chroma'])
        if self.jpeg_chroma not in conv.JPEG_CHROMA_SUBSAMPLING:
            raise SimError(f"jpeg_chroma must be one of {', '.join(conv.JPEG_CHROMA_SUBSAMPLING)}, "
                           f'got {self.jpeg_chroma}')
        self.internal_gaze = bool(p['internal_gaze'])
        self.loop = bool(p['loop'])
        self.publish_clock = bool(p['publish_clock'])
        self.world = SimWorld(self.scenario, seed=self.seed, noise_sigma=float(p['noise_sigma']),
                              initial_head=(float(p['initial_pan']), float(p['initial_tilt'])))
        self.gaze = SimGaze(self.world.geometry)
        self.run = 0
        self.timeline = self._new_timeline()
        self.sim_t = 0.0
        self.tick = 0
        self.last_index: int | None = None
        self.t0_ns = self.get_clock().now().nanoseconds

        self.pub_info = {s: self.create_publisher(CameraInfo, f'/stereo/{s}/camera_info', LATCHED)
                         for s in ('left', 'right')}
        self.pub_raw = {s: self.create_publisher(Image, f'/stereo/{s}/image_raw', SENSOR)
                        for s in ('left', 'right')}
        self.pub_jpeg = {
            s: self.create_publisher(CompressedImage, f'/stereo/{s}/image_raw/compressed', SENSOR)
            for s in ('left', 'right')
        }
        self.pub_joints = self.create_publisher(JointState, '/head/joint_states', SENSOR)
        self.pub_boundary = self.create_publisher(
            Header, BOUNDARY_TOPIC,
            QoSProfile(depth=BOUNDARY_DEPTH, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.pub_index = self.create_publisher(Int32, '/demonstration/index', LATCHED)
        self.pub_truth = self.create_publisher(MarkerArray, '/sim/ground_truth', RELIABLE_50)
        self.pub_clock = self.create_publisher(Clock, '/clock', RELIABLE)
        self.create_subscription(Float64MultiArray, '/head_controller/commands',
                                 self._on_command, RELIABLE)
        self.infos = {
            'left': conv.camera_to_camera_info(self.world.rig.left, 'camera_left'),
            'right': conv.camera_to_camera_info(self.world.rig.right, 'camera_right'),
        }
        self.timer = self.create_timer(self.dt / factor, self._step)
        self.get_logger().info(
            f'scene_sim ready: scenario {self.scenario.name}, '
            f'{len(self.timeline.demonstrations)} demonstrations, '
            f'{self.timeline.duration_s:.1f} s, images at {rate:g} Hz'
        )

    def _new_timeline(self) -> Timeline:
        rng = np.random.default_rng([self.seed, self.run])
        demos = generate_demonstrations(self.scenario, rng, n_demonstrations=self.n_demos,
                                        rate_hz=1.0 / self.dt)
        return Timeline(self.scenario, demos)

    def _on_command(self, msg: Float64MultiArray) -> None:
        try:
            pan, tilt = conv.msg_to_head_command(msg)
        except HeadStateError as err:
            self.get_logger().warning(f'dropped head command: {err}', throttle_duration_sec=2.0)
            return
        if not self.internal_gaze:
            self.world.neck.command(pan, tilt)

    def _stamp(self) -> object:
        return conv.stamp_from_ns(self.t0_ns + round(self.sim_t * 1e9))

    def _step(self) -> None:
        if self.sim_t >= self.timeline.duration_s:
            if not self.loop:
                return
            self.run += 1
            self.timeline = self._new_timeline()
            self.t0_ns += round(self.sim_t * 1e9)
            self.sim_t = 0.0
            self.get_logger().info(f'scenario restarted (run {self.run})')
        state = self.timeline.state_at(self.sim_t)
        stamp = self._stamp()
        if self.publish_clock:
            self.pub_clock.publish(Clock(clock=stamp))
        if self.internal_gaze:
            self.world.neck.command(*self.gaze.command(state, self.dt))
        if state.index != self.last_index:
            self.pub_boundary.publish(boundary_message(
                self.t0_ns + round(self.sim_t * 1e9), state.index))
            self.pub_index.publish(conv.index_msg(state.index))
            self.last_index = state.index
        neck = self.world.neck
        self.pub_joints.publish(conv.head_to_joint_state(stamp, neck.pan, neck.tilt,
                                                         neck.velocity))
        if self.tick % self.substeps == 0:
            views = self.world.render(state, neck.pan, neck.tilt)
            for side, frame in (('left', 'camera_left'), ('right', 'camera_right')):
                info = self.infos[side]
                info.header.stamp = stamp
                self.pub_info[side].publish(info)
                image = views[side].image
                if self.publish_raw:
                    self.pub_raw[side].publish(conv.bgr_to_image(image, stamp, frame))
                if self.publish_compressed:
                    self.pub_jpeg[side].publish(
                        conv.bgr_to_compressed(image, stamp, frame, self.jpeg_quality,
                                               self.jpeg_chroma))
            self.pub_truth.publish(conv.ground_truth_markers(stamp, state, self.scenario))
        neck.step(self.dt)
        self.sim_t += self.dt
        self.tick += 1


def main(args: list[str] | None = None) -> None:
    try:
        rclpy.init(args=args)
    except RuntimeError as err:  # an unreadable --params-file, a malformed -p: rcl says which
        sys.stderr.write(f'scene_sim: {err}\n')
        raise SystemExit(2) from None
    node = None
    try:
        node = SceneSimNode()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # a take that SIGINT/SIGTERM interrupts under load fails in rclpy itself
        # (ros/joint_state_publisher#117): the same shutdown, unless the context is up
        if rclpy.ok():
            raise
    except (SimError, ParameterException) as err:  # bad parameters: one line, exit 2
        print(f'scene_sim: {err}', file=sys.stderr, flush=True)
        raise SystemExit(2) from None
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()

