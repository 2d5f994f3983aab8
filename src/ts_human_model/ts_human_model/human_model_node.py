"""``human_model`` node: /mocap/markers in; /human_model/joint_states, /human_model/costs and
/human_model/hands out.

/human_model/hands carries the model's hands as the pool objects ``left_hand``/``right_hand`` in
the ``/tracker/objects`` layout (``pipeline.hand_observations``, the offline path's function);
a frame whose solution is held (too few markers) publishes no hands. With a stamped
``/demonstration/boundary`` the speed filter and warm start are reset at the first marker frame
stamped at or after a demonstration's start boundary (as the offline path starts every
demonstration afresh), and hands and costs are published for every frame: the pool and selector
cut them by their stamps. With only the unstamped ``/demonstration/index``, the reset happens when
the index arrives and no hands are published between demonstrations (the pool then cuts by
arrival order, and hands of the previous pose computed late must not open the next one).

Thin wrapper around :class:`ts_human_model.pipeline.HumanModelPipeline` (the offline tools call
the same code). A malformed marker message or one whose labels do not match the marker map is
dropped with a throttled warning; a frame with too few visible markers keeps the last solution
and is flagged (costs status level WARN).
"""

from __future__ import annotations

import bisect
import math
import sys

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Int32
from visualization_msgs.msg import MarkerArray

from ts_pool.boundary_subscription import (
    on_boundary_message,
    source_ns,
    subscribe_boundaries,
)
from ts_pool.subscription_queue import take_queued
from ts_tracker.conversions import observations_to_markers

from .conversions import costs_to_diagnostics, joint_state, markers_to_frame
from .costs import CostSettings
from .errors import HumanModelError
from .ik import IKSettings
from .model import HumanModel
from .pipeline import HumanModelPipeline, collect, hand_observations

_PARAMETERS = {
    'marker_map': ('plug_in_gait_upper_body',
                   'marker map: a bundled name (plug_in_gait_upper_body, paper_relative) or a '
                   'YAML file'),
    'height_m': (1.8, 'teacher stature (m); segment lengths scale with it'),
    'mass_kg': (81.4, 'teacher body mass (kg); segment masses scale with it'),
    'effort_weight': (0.5, 'weight of the normalised effort in the combined cost'),
    'discomfort_weight': (0.5, 'weight of the normalised discomfort in the combined cost'),
    'important_threshold': (0.25, 'combined cost above which a still arm is important'),
    'static_speed': (0.05, 'hand speed (m/s) below which an arm counts as held still'),
    'speed_window_s': (0.2, 'window (s) over which the hand speed is measured'),
    'ik_iterations': (3, 'damped least-squares steps per frame (warm-started)'),
    'ik_damping': (0.01, 'base damping lambda_0 (m) of the IK'),
    'min_markers': (4, 'fewer visible mapped markers: hold the last solution'),
    'history_depth': (12000, 'samples of /human_model/hands and /human_model/costs kept for '
                             'late joiners (transient local): a pool or selector restarted '
                             'inside a demonstration gets what it missed (12000: 2 min of '
                             'frames at 100 Hz)'),
    'marker_queue_depth': (6000, '/mocap/markers frames queued while the node runs behind the '
                                 'stream (6000: 60 s at 100 Hz); a loaded machine ran it at '
                                 '2/3 of real time and a 10 s queue lost frames'),
}


class HumanModelNode(Node):
    """Marker IK and arm costs for every /mocap/markers frame."""

    def __init__(self) -> None:
        super().__init__('human_model')
        # read only: read once at start (``ros2 param set`` is refused, not silently ignored)
        p = {name: self.declare_parameter(name, default, ParameterDescriptor(
            description=text, read_only=True)).value
             for name, (default, text) in _PARAMETERS.items()}
        model = HumanModel(float(p['height_m']), float(p['mass_kg']))
        self.pipeline = HumanModelPipeline(
            model, str(p['marker_map']),
            IKSettings(damping=float(p['ik_damping']), iterations=int(p['ik_iterations']),
                       min_markers=int(p['min_markers'])),
            CostSettings(float(p['effort_weight']), float(p['discomfort_weight']),
                         float(p['important_threshold']), float(p['static_speed'])),
            speed_window_s=float(p['speed_window_s']))
        reliable = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.joint_pub = self.create_publisher(JointState, '/human_model/joint_states', reliable)
        # hands and costs keep a history (transient local): a restarted pool or selector gets
        # the samples it missed, the earlier demonstrations' too (a selector restarted inside
        # figure8's second demonstration needs about 40 s of costs); volatile readers match as
        # before
        history = QoSProfile(depth=max(1, int(p['history_depth'])),
                             reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.costs_pub = self.create_publisher(DiagnosticArray, '/human_model/costs', history)
        self.hands_pub = self.create_publisher(MarkerArray, '/human_model/hands', history)
        # the index first: when both are ready the executor takes them in creation order, and a
        # bag logs an index change before the marker frame of the same instant
        self.create_subscription(Int32, '/demonstration/index', self._on_index_message, latched)
        self._boundary_sub = subscribe_boundaries(self, self._on_boundary)
        self._starts: list[tuple[float, int]] = []  # stamped boundaries not reached yet
        self._stamped = False
        self._last_t = -math.inf
        # a deep queue: a busy machine delays frames instead of dropping them
        self._markers = self.create_subscription(
            MarkerArray, '/mocap/markers', self.on_markers,
            QoSProfile(depth=max(1, int(p['marker_queue_depth'])),
                       reliability=ReliabilityPolicy.RELIABLE))
        self._hand_data = self.pipeline.model.model.createData()
        self._index: int | None = None
        self.frames = 0
        self._segment_start = 0
        self.get_logger().info(
            f'human_model ready: {len(model.joint_names)} joints, marker map '
            f'{self.pipeline.marker_map.name} ({len(self.pipeline.marker_map.markers)} markers)')

    def _drain_markers(self, before_ns: int | None) -> list[MarkerArray]:
        """Process the marker frames already received that were sent before ``before_ns`` (the
        index change's source time stamp; None: all): a busy node lags behind its queue, and
        those frames belong to the previous segment. Returns the later ones, unprocessed."""
        later = []
        for msg, info in take_queued(self._markers):
            sent = source_ns(info)
            if before_ns is not None and sent is not None and sent >= before_ns:
                later.append(msg)
            else:
                self.on_markers(msg)
        return later

    def _on_boundary(self, stamp: float, index: int) -> None:
        self._stamped = True
        if stamp > self._last_t:  # not a late joiner's history of what was processed
            bisect.insort(self._starts, (stamp, index))

    def _take_boundaries(self) -> None:
        """Boundaries already received but not yet taken by the executor: a bag or sim sends
        a boundary before the marker frame of the same instant, on another topic."""
        for msg, _info in take_queued(self._boundary_sub):
            on_boundary_message(self, msg, self._on_boundary)

    def _on_index_message(self, msg: Int32, info: object) -> None:
        self._take_boundaries()
        if self._stamped:
            return  # the stamped boundaries decide
        later = self._drain_markers(source_ns(info))
        self.on_index(msg)
        for frame in later:
            self.on_markers(frame)

    def on_index(self, msg: Int32) -> None:
        # the frame count of the segment that ends tells a frame lost before this node (bag
        # replay, DDS) from one lost after it
        ended = '' if self._index is None else f' ({self.segment_frames()})'
        self._segment_start = self.frames
        self._index = int(msg.data)
        self.pipeline.reset()
        self.get_logger().info(
            f'demonstration index {msg.data}: speed filter and warm start reset{ended}')

    def segment_frames(self) -> str:
        """How many marker frames the current demonstration index has had."""
        return f'index {self._index}: {self.frames - self._segment_start} frames'

    def on_markers(self, msg: MarkerArray) -> None:
        try:
            t, labels, positions = markers_to_frame(msg)
            self._take_boundaries()
            while self._starts and self._starts[0][0] <= t:
                _, index = self._starts.pop(0)
                if index != self._index:
                    self.on_index(Int32(data=index))
            self._last_t = max(self._last_t, t)
            result = self.pipeline.process(t, labels, positions)
        except HumanModelError as err:
            self.get_logger().warning(f'dropped a /mocap/markers message: {err}',
                                      throttle_duration_sec=5.0)
            return
        if result.held:
            self.get_logger().warning(
                f'frame at {t:.3f} s: only {result.ik.n_markers} mapped markers visible; '
                'holding the last solution', throttle_duration_sec=5.0)
        self.frames += 1
        self.joint_pub.publish(joint_state(t, self.pipeline.model.joint_names,
                                           self.pipeline.model.angles(result.ik.q)))
        self.costs_pub.publish(costs_to_diagnostics(t, result.costs, result.held))
        if not result.held and (self._stamped or self._index is None or self._index >= 0):
            positions, orientations = hand_observations(self.pipeline.model, collect([result]),
                                                        data=self._hand_data)
            self.hands_pub.publish(observations_to_markers(
                t, {name: (positions[name][0], orientations[name][0]) for name in positions}))


def main(args: list[str] | None = None) -> None:
    try:
        rclpy.init(args=args)
    except RuntimeError as err:  # an unreadable --params-file, a malformed -p: rcl says which
        sys.stderr.write(f'human_model: {err}\n')
        raise SystemExit(2) from None
    node = None
    try:
        node = HumanModelNode()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # a take that SIGINT/SIGTERM interrupts under load fails in rclpy itself
        # (ros/joint_state_publisher#117): the same shutdown, unless the context is up
        if rclpy.ok():
            raise
    except (HumanModelError, ParameterException) as err:  # bad parameters: one line, exit 2
        sys.stderr.write(f'human_model: {err}\n')
        raise SystemExit(2) from None
    finally:
        if node is not None:
            sys.stderr.write(f'human_model: {node.frames} marker frames processed, since the '
                             f'last index change {node.segment_frames()}\n')
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
