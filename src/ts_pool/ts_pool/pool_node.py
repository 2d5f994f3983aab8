"""``pool`` node: segments object observations into demonstrations and publishes the
task-space pool (``/task_space_pool/demonstrations``, ``/task_space_pool/description``).

Demonstrations are cut by the stamped ``/demonstration/boundary`` where a source publishes it
(frames are assigned by their own stamps, whatever the order in which topics arrive), otherwise
by ``/demonstration/index`` in arrival order. A demonstration closes once every object topic has
passed its end (or ``boundary_grace_s`` after its end boundary or after the latest of its frames
that came later), or after ``finalize_after_s`` without observations; the pool is then rebuilt
from all demonstrations so far and re-published (latched). Observations come from every topic in
``object_topics`` (``/tracker/objects`` layout; by default the tracker's objects and the human
model's hands, ``/human_model/hands``). Bad input is logged (throttled) and dropped; the node
keeps running.
"""

from __future__ import annotations

import bisect
import sys
import time

import rclpy
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.subscription import Subscription
from std_msgs.msg import Int32, String
from trajectory_msgs.msg import JointTrajectory
from visualization_msgs.msg import MarkerArray

from .boundary_subscription import source_ns, subscribe_boundaries_with_history
from .conversions import pool_to_messages, tracker_objects
from .demonstration import REORDER_WINDOW_S, RawDemonstration, Segmenter
from .errors import PoolError
from .pool import PoolConfig, build_pool
from .resampling import ResampleConfig
from .restart_state import RestartState, RestartStateError
from .subscription_queue import take_queued


def latched(depth: int) -> QoSProfile:
    """Reliable, transient local, keep last ``depth``."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


RELIABLE_1000 = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                           reliability=ReliabilityPolicy.RELIABLE,
                           durability=DurabilityPolicy.VOLATILE)


class PoolNode(Node):
    """Thin node around :class:`Segmenter` and :func:`build_pool`."""

    def __init__(self) -> None:
        super().__init__('pool')

        # read only: read once at start (``ros2 param set`` is refused, not silently ignored)
        def param(name: str, default: object, text: str) -> object:
            return self.declare_parameter(
                name, default, ParameterDescriptor(description=text, read_only=True)).value

        dt = float(param('dt', 0.05, 'uniform grid step of the pool (s)'))
        max_gap = float(param('max_gap_s', 1.0,
                              'longest tracking gap that is interpolated (s); longer rejects'))
        min_dur = float(param('min_duration_s', 0.2, 'shortest demonstration kept (s)'))
        objects = [o for o in param('objects', [''], 'objects to use (empty: all seen)') if o]
        roles = bool(param('role_spaces', True, 'build the salient/other role-based spaces'))
        self._finalize_after = float(param(
            'finalize_after_s', 0.0,
            'close an open demonstration after this long without observations (0: never)'))
        self._grace = float(param(
            'boundary_grace_s', 1.0,
            'close a demonstration this long (wall time) after its end boundary, or after the '
            'latest of its frames that came after the boundary, even if an object topic has not '
            'passed the end yet (s)'))
        self._history_wait = float(param(
            'history_wait_s', 10.0,
            'while an object topic\'s history reader is behind its live reader (a restarted '
            'pool being served), wait this long (wall time) from its last frame, or from the '
            'start if it sent none, before closing a demonstration without it (s)'))
        reorder = float(param(
            'reorder_window_s', REORDER_WINDOW_S,
            'frames between demonstrations kept this long (stamp time) for a late boundary, '
            'e.g. the latched boundaries of a publisher discovered late (s)'))
        state_dir = str(param('state_dir', '',
                              'restart state folder: closed demonstrations are stored there and '
                              'reloaded at start (empty: memory only)'))
        self._config = PoolConfig(resample=ResampleConfig(dt, max_gap, min_dur),
                                  role_spaces=roles, objects=tuple(objects))
        self._segmenter = Segmenter(reorder)
        self._ended_at: rclpy.time.Time | None = None
        self._late_reported = 0
        self._demos: list[RawDemonstration] = []
        self._last_observation = self.get_clock().now()
        self._started = self._last_observation
        self._arrivals: dict[str, rclpy.time.Time] = {}  # source -> its latest frame's arrival
        self._pub_demos = self.create_publisher(
            JointTrajectory, '/task_space_pool/demonstrations', latched(100))
        self._pub_desc = self.create_publisher(String, '/task_space_pool/description', latched(1))
        topics = [t for t in param(
            'object_topics', ['/tracker/objects', '/human_model/hands'],
            'topics with object observations in the /tracker/objects layout (MarkerArray, ns = '
            'object name): the tracker\'s objects and the human model\'s hands') if t]
        history_depth = max(1, int(param(
            'history_depth', 12000,
            'depth of the transient-local readers of the object topics (what a restarted pool '
            'can recover from a publisher\'s history; the human model keeps 12000 frames)')))
        self._topics = list(dict.fromkeys(topics))
        self._object_subs: list[tuple[Subscription, str]] = []
        for topic in self._topics:  # deep: frames keep coming while the pool is built
            self._object_subs.append((self.create_subscription(
                MarkerArray, topic, lambda msg, topic=topic: self._on_objects(msg, topic),
                RELIABLE_1000), topic))
            # a second, transient-local reader gets a publisher's history (the frames of the
            # open demonstration a restarted pool missed); it matches only publishers that keep
            # one, and a frame that comes on both is merged by its stamp. Demonstrations that
            # had ended before the start are not taken from it (``historical_boundary``).
            self._object_subs.append((self.create_subscription(
                MarkerArray, topic,
                lambda msg, topic=topic: self._on_objects(msg, f'{topic} (history)'),
                latched(history_depth)), f'{topic} (history)'))
        self.create_subscription(String, '/attention/salient_object', self._on_salient,
                                 latched(10))
        self.create_subscription(Int32, '/demonstration/index', self._on_index, latched(1))
        self._started_ns = time.time_ns()
        self._salient_history: list[tuple[int, str]] = []  # (send time ns, name)
        self._recovered_starts: dict[int, int] = {}  # index -> its start boundary's send time
        subscribe_boundaries_with_history(self, self._on_boundary)
        timer = min(0.25, self._grace / 2)
        if self._finalize_after > 0:
            timer = min(timer, self._finalize_after / 2)
        self.create_timer(timer, self._on_timer)
        self._state: RestartState | None = None
        try:
            self._state = RestartState(state_dir) if state_dir else None
        except RestartStateError as err:
            self.get_logger().error(f'{err}; running without restart state')
        if self._state is not None:
            loaded = self._state.load()
            for problem in loaded.problems:
                self.get_logger().warning(problem)
            self._demos = loaded.demonstrations
            self._segmenter.skip({d.index for d in self._demos})
            self.get_logger().info(f'restart state {state_dir}: reloaded {len(self._demos)} '
                                   'demonstrations')
            if self._demos:
                self._publish()
        self.get_logger().info(f'pool ready (dt {dt} s, max gap {max_gap} s, objects from '
                               f'{", ".join(topics)})')

    def _on_objects(self, msg: MarkerArray, topic: str) -> None:
        try:
            stamp, observations = tracker_objects(msg)
        except Exception as err:
            self.get_logger().warning(f'dropped object observation message on {topic}: {err}',
                                      throttle_duration_sec=5.0)
            return
        self._last_observation = self.get_clock().now()
        self._arrivals[topic] = self._last_observation
        pending_end = self._segmenter.pending_end
        if pending_end is not None and stamp < pending_end and self._ended_at is not None:
            # a producer behind the bag (slower than real time) is still delivering the ended
            # demonstration's frames: the grace counts from its latest one, not from the boundary
            self._ended_at = self._last_observation
        self._add(self._segmenter.observe(stamp, observations, topic))
        late = self._segmenter.late_frames
        if late > self._late_reported:
            self._late_reported = late
            self.get_logger().warning(
                f'{late} object frames so far arrived after their demonstration had closed '
                f'(last on {topic}): a producer lags more than boundary_grace_s '
                f'({self._grace} s); replay slower or raise it', throttle_duration_sec=5.0)

    def _on_salient(self, msg: String, info: object) -> None:
        self._segmenter.salient(msg.data)
        sent = source_ns(info)
        if sent is not None:
            bisect.insort(self._salient_history, (sent, msg.data.strip()))
            del self._salient_history[:-10]
            self._resolve_recovered_salient()

    def _resolve_recovered_salient(self) -> None:
        """A demonstration that ran when the pool joined takes the salient object announced
        latest before its start boundary was sent (both are latched with a short history)."""
        for index, start_ns in self._recovered_starts.items():
            k = bisect.bisect_right(self._salient_history, (start_ns, '\uffff'))
            self._segmenter.set_salient(index, self._salient_history[k - 1][1] if k else None)

    def _on_index(self, msg: Int32) -> None:
        self._add(self._segmenter.index(int(msg.data)))

    def _on_boundary(self, stamp: float, index: int, sent_ns: int | None) -> None:
        historical = sent_ns is not None and sent_ns < self._started_ns
        self.get_logger().debug(f'boundary {index} at {stamp:.3f} (historical: {historical})')
        if historical and index >= 0 and sent_ns is not None:
            self._recovered_starts[index] = sent_ns
            self._resolve_recovered_salient()
        if historical:
            self._add(self._segmenter.historical_boundary(stamp, index))
        else:
            self._add(self._segmenter.boundary(stamp, index))

    def _on_timer(self) -> None:
        now = self.get_clock().now()
        if self._segmenter.pending_ends:
            if self._ended_at is None:
                self._ended_at = now
            elif (now - self._ended_at).nanoseconds * 1e-9 >= self._grace:
                for sub, source in self._object_subs:
                    for msg, _info in take_queued(sub):
                        self._on_objects(msg, source)
                # a frame taken just now moved _ended_at past ``now``
                if (self._segmenter.pending_ends
                        and (now - self._ended_at).nanoseconds * 1e-9 >= self._grace
                        and not self._history_pending(now)):
                    self._add(self._segmenter.close_ended())
        if self._segmenter.pending_ends == 0:
            self._ended_at = None
        if self._finalize_after <= 0 or self._segmenter.current_length == 0:
            return
        idle = (now - self._last_observation).nanoseconds * 1e-9
        if idle >= self._finalize_after:
            index = self._segmenter.current_index
            self.get_logger().info(f'demonstration {index}: no observation for {idle:.1f} s, '
                                   'closing it')
            self._add(self._segmenter.finish())

    def _history_pending(self, now: rclpy.time.Time) -> bool:
        """Whether a topic with live frames still has its history being served (see the
        selector's ``history_wait_s``): a restarted pool waits for the frames it missed."""
        for topic in self._topics:
            history = f'{topic} (history)'
            if topic in self._arrivals and self._segmenter.behind(history, topic):
                served = self._arrivals.get(history, self._started)
                if (now - served).nanoseconds * 1e-9 < self._history_wait:
                    return True
        return False

    def _add(self, demos: list[RawDemonstration]) -> None:
        if not demos:
            return
        for demo in demos:
            self._demos = [d for d in self._demos if d.index != demo.index] + [demo]
            self.get_logger().info(f'demonstration {demo.index} closed: {demo.times.size} '
                                   f'frames, salient {demo.salient}')
            if self._state is not None:
                try:
                    self._state.append(demo)
                except RestartStateError as err:
                    self.get_logger().warning(f'restart state not written: {err}',
                                              throttle_duration_sec=5.0)
        self._publish()

    def _publish(self) -> None:
        try:
            pool = build_pool(self._demos, self._config)
        except PoolError as err:
            self.get_logger().warning(f'pool not published: {err}', throttle_duration_sec=2.0)
            return
        for index, reason in pool.rejected:
            self.get_logger().warning(f'demonstration {index} rejected: {reason}')
        trajectories, description = pool_to_messages(pool)
        for msg in trajectories:
            self._pub_demos.publish(msg)
        self._pub_desc.publish(description)
        self.get_logger().info(
            f'pool published: {len(pool.demonstrations)} demonstrations, '
            f'{len(pool.task_spaces)} task spaces, {len(pool.dimension_names)} dimensions')


def main(args: list[str] | None = None) -> None:
    try:
        rclpy.init(args=args)
    except RuntimeError as err:  # an unreadable --params-file, a malformed -p: rcl says which
        sys.stderr.write(f'pool: {err}\n')
        raise SystemExit(2) from None
    node = None
    try:
        node = PoolNode()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # a take that SIGINT/SIGTERM interrupts under load fails in rclpy itself
        # (ros/joint_state_publisher#117): the same shutdown, unless the context is up
        if rclpy.ok():
            raise
    except ParameterException as err:  # a parameter of the wrong type: one line, exit 2
        sys.stderr.write(f'pool: {err}\n')
        raise SystemExit(2) from None
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
