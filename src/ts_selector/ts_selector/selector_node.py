"""``selector`` node: runs the task space selector on the latched pool topics.

Subscribes ``/task_space_pool/demonstrations`` and ``/task_space_pool/description``, and
``/human_model/costs`` with ``/demonstration/boundary`` (stamped; cut by the samples' stamps with
the pool's :class:`~ts_pool.demonstration.BoundaryCutter`) or else ``/demonstration/index``
(arrival order): the cost samples of each demonstration are collected into its arm cost trace
(``ts_human_model.conversions.costs_to_trace``, the same trace the offline path builds) when the
demonstration closes, and the kinetic criterion is added to the
criteria when the pool's demonstrations have traces (``ts_selector.offline.kinetic_criteria``,
as ``ts_select`` does). Whenever the
description and one trajectory per listed demonstration (with the described dimensions) are
there and differ from what was last processed, it rebuilds the pool (``ts_pool.conversions``),
runs ``ts_selector.selection.select`` and publishes ``/task_space_selector/scores``
(DiagnosticArray), ``/task_space_selector/selection`` (String, YAML list) and
``/task_space_selector/blending`` (JointTrajectory), all latched. Bad input is logged
(throttled) and dropped; the node keeps running.
"""

from __future__ import annotations

import hashlib
import sys

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Header, Int32, String
from trajectory_msgs.msg import JointTrajectory

from ts_pool.boundary_subscription import subscribe_boundaries
from ts_pool.conversions import messages_to_pool, parse_description, trajectory_index
from ts_pool.demonstration import BoundaryCutter
from ts_pool.errors import PoolError
from ts_pool.subscription_queue import take_queued

from .conversions import result_to_blending, result_to_scores, result_to_selection
from .criteria import AttentionCriterion, VarianceConfig, VarianceCriterion
from .errors import SelectorError
from .offline import kinetic_criteria
from .selection import SelectionConfig, select


def latched(depth: int) -> QoSProfile:
    """Reliable, transient local, keep last ``depth``."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


class SelectorNode(Node):
    """Thin node around :func:`ts_selector.selection.select`."""

    def __init__(self) -> None:
        super().__init__('selector')

        # read only: read once at start (``ros2 param set`` is refused, not silently ignored)
        def param(name: str, default: object, text: str) -> object:
            return self.declare_parameter(
                name, default, ParameterDescriptor(description=text, read_only=True)).value

        variance = VarianceConfig(
            orientation_length_m=float(param('orientation_length_m', 0.1,
                                             'metres per radian when comparing units')),
            noise_floor_m=float(param('noise_floor_m', 0.005, 'eps of the variance score (m)')),
            static_threshold_m=float(param('static_threshold_m', 0.05,
                                           'a task space moving less is static (m)')),
            motion_window=int(param('motion_window', 7, 'smoothing window for motion (samples)')),
            trim_fraction=float(param('trim_fraction', 0.25,
                                      'fraction of largest DTW path steps left out')),
            w_max=float(param('w_max', 1.0, 'w_i^max of eq. 7')),
            sigma_max_m=float(param('sigma_max_m', 0.05, 'sigma_i^max of eq. 7 (m)')),
        )
        self._config = SelectionConfig(
            min_score=float(param('min_score', 0.6, 'lowest selectable combined score')),
            relative_threshold=float(param('relative_threshold', 0.6,
                                           'lowest selectable score as a fraction of the best')),
            conflict_method=str(param('conflict_method', 'jacobian',
                                      "'jacobian' (stacked task Jacobian rank) or 'predefined'")),
            blending=str(param('blending', 'eq8', "'eq7' (variance only) or 'eq8' (all)")),
            variance=variance,
        )
        self._criteria = [
            VarianceCriterion(float(param('variance_weight', 1.0, 'weight of variance'))),
            AttentionCriterion(float(param('attention_weight', 0.5, 'weight of attention'))),
        ]
        self._traces: dict[int, object] = {}
        self._costs: BoundaryCutter = BoundaryCutter()
        self._costs_ended_at: rclpy.time.Time | None = None
        self._grace = float(param('boundary_grace_s', 1.0,
                                  'hand out a demonstration\'s cost trace this long (wall time) '
                                  'after its end boundary, or after the last sample of the '
                                  'history reader if later, at the latest (s)'))
        self._trajectories: dict[int, JointTrajectory] = {}
        self._description: String | None = None
        self._done_key = ''
        self._pub_scores = self.create_publisher(
            DiagnosticArray, '/task_space_selector/scores', latched(1))
        self._pub_selection = self.create_publisher(
            String, '/task_space_selector/selection', latched(1))
        self._pub_blending = self.create_publisher(
            JointTrajectory, '/task_space_selector/blending', latched(1))
        self.create_subscription(JointTrajectory, '/task_space_pool/demonstrations',
                                 self._on_trajectory, latched(100))
        self.create_subscription(String, '/task_space_pool/description', self._on_description,
                                 latched(1))
        # deep (10 s at 100 Hz): costs keep arriving while a selection runs
        self._cost_subs = [(self.create_subscription(
            DiagnosticArray, '/human_model/costs', lambda msg: self._on_costs(msg, 'costs'),
            QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)), 'costs')]
        # the human model keeps a history (transient local): a restarted selector gets the
        # samples it missed; a sample that comes on both readers is used once
        history_depth = int(param('history_depth', 12000,
                                  'depth of the transient-local reader of /human_model/costs '
                                  '(what a restarted selector can recover; the human model '
                                  'keeps as many)'))
        self._cost_subs.append((self.create_subscription(
            DiagnosticArray, '/human_model/costs',
            lambda msg: self._on_costs(msg, 'costs (history)'),
            latched(max(1, history_depth))), 'costs (history)'))
        # a restarted selector's history reader may be served seconds after the live one
        # (12000 samples on a loaded machine): a demonstration waits for it, and the grace
        # below counts from its last arrival
        self._costs.expect('costs (history)')
        self._history_arrival: rclpy.time.Time | None = None
        self._history_wait = float(param(
            'history_wait_s', 10.0,
            'while the history reader is behind the live one (a restarted selector being '
            'served), wait this long (wall time) from its last sample, or from the start if it '
            'sent none, before handing out a demonstration without it (s)'))
        self._started = self.get_clock().now()
        self.create_subscription(Int32, '/demonstration/index', self._on_index, latched(1))
        subscribe_boundaries(self, self._on_boundary)
        self.create_timer(0.25, self._on_timer)
        self.get_logger().info('selector ready')

    def _on_costs(self, msg: DiagnosticArray, source: str) -> None:
        from ts_human_model.conversions import diagnostics_to_costs
        from ts_human_model.errors import HumanModelError

        try:
            t, costs = diagnostics_to_costs(msg)
        except HumanModelError as err:
            self.get_logger().warning(f'dropped /human_model/costs message: {err}',
                                      throttle_duration_sec=5.0)
            return
        if source == 'costs (history)':
            self._history_arrival = self.get_clock().now()
        pending_end = self._costs.pending_end
        if self._costs_ended_at is not None and pending_end is not None and t < pending_end:
            # a human model behind the bag is still sending the ended demonstration's costs
            self._costs_ended_at = self.get_clock().now()
        self._costs.add(t, costs, source)
        self._add_traces(self._costs.ready())

    def _on_index(self, msg: Int32) -> None:
        self._costs.index(int(msg.data))
        self._add_traces(self._costs.ready())

    def _on_boundary(self, stamp: float, index: int) -> None:
        self._costs.boundary(stamp, index)
        self._add_traces(self._costs.ready())

    def _on_timer(self) -> None:
        if not self._costs.pending_ends:
            self._costs_ended_at = None
            return
        now = self.get_clock().now()
        if self._costs_ended_at is None:
            self._costs_ended_at = now
            return
        if not self._quiet(now):
            return
        for sub, source in self._cost_subs:  # a stalled node runs its timer first
            for msg, _info in take_queued(sub):
                self._on_costs(msg, source)
        if not self._costs.pending_ends or not self._quiet(now):
            return
        if self._costs.behind('costs (history)', 'costs'):
            # a history served in bursts pauses for seconds on a loaded machine (a clean-clone
            # CI run lost demonstration 0's whole trace after the 1 s grace)
            served = self._history_arrival or self._started
            if (now - served).nanoseconds * 1e-9 < self._history_wait:
                return
        self._costs_ended_at = None
        self._add_traces(self._costs.ready(force=True))

    def _quiet(self, now: rclpy.time.Time) -> bool:
        """No cost sample of the ended demonstration, and none from the history, has come for
        ``boundary_grace_s``."""
        if self._costs_ended_at is None:
            return False
        quiet_since = self._costs_ended_at
        if self._history_arrival is not None and self._history_arrival > quiet_since:
            quiet_since = self._history_arrival  # the history is still being delivered
        return (now - quiet_since).nanoseconds * 1e-9 >= self._grace

    def _add_traces(self, segments: list) -> None:
        from ts_human_model.conversions import costs_to_trace
        from ts_human_model.errors import HumanModelError

        if not segments:
            return
        for segment in segments:
            index = segment.index
            late = segment.items[0][0] - segment.start_s if segment.start_s is not None else 0.0
            if late > 1.0:  # e.g. restarted, and the human model's history was too short
                self.get_logger().warning(
                    f'demonstration {index}: no cost trace: its first cost sample is {late:.2f} '
                    's after its start boundary (recorded from its middle on)')
                continue
            samples = [(t, costs) for t, _source, costs in segment.items]
            try:
                self._traces[index] = costs_to_trace(samples)
            except HumanModelError as err:
                self.get_logger().warning(f'demonstration {index}: no cost trace: {err}',
                                          throttle_duration_sec=5.0)
                continue
            self.get_logger().info(f'demonstration {index}: cost trace of {len(samples)} '
                                   'samples')
        self._try_select()

    def _on_trajectory(self, msg: JointTrajectory) -> None:
        try:
            self._trajectories[trajectory_index(msg)] = msg
        except PoolError as err:
            self.get_logger().warning(f'dropped pool trajectory: {err}',
                                      throttle_duration_sec=5.0)
            return
        self._try_select()

    def _on_description(self, msg: String) -> None:
        self._description = msg
        self._try_select()

    def _key(self, desc: dict) -> str | None:
        h = hashlib.sha256(self._description.data.encode())  # type: ignore[union-attr]
        dims = sum(len(e.get('dims', [])) for e in desc['task_spaces'])
        for index in desc['demonstrations']:
            msg = self._trajectories.get(int(index))
            if msg is None or len(msg.joint_names) != dims:
                return None
            h.update(f'{index}:{len(msg.points)}:{id(msg)}'.encode())
            trace = self._traces.get(int(index))
            h.update(f'trace:{0 if trace is None else id(trace)}'.encode())
        return h.hexdigest()

    def _criteria_for(self, demonstrations: list[int]) -> list:
        traces = {k: self._traces[k] for k in demonstrations if k in self._traces}
        if traces and len(traces) < len(demonstrations):
            missing = [k for k in demonstrations if k not in traces]
            self.get_logger().warning(
                f'no cost trace for demonstrations {missing}: kinetic criterion left out',
                throttle_duration_sec=5.0)
            traces = {}
        if not traces:
            return list(self._criteria)
        return [*self._criteria, *kinetic_criteria(traces)]

    def _try_select(self) -> None:
        if self._description is None:
            return
        try:
            desc = parse_description(self._description)
            key = self._key(desc)
            if key is None or key == self._done_key:
                return
            pool = messages_to_pool(self._trajectories, desc)
        except PoolError as err:
            self.get_logger().warning(f'pool not usable: {err}', throttle_duration_sec=5.0)
            return
        self._done_key = key
        try:
            result = select(pool, self._criteria_for([d.index for d in pool.demonstrations]),
                            self._config)
        except SelectorError as err:
            self.get_logger().warning(f'no selection: {err}', throttle_duration_sec=5.0)
            return
        header = Header(stamp=self.get_clock().now().to_msg(), frame_id='task_space_pool')
        self._pub_scores.publish(result_to_scores(result, header))
        self._pub_selection.publish(result_to_selection(result))
        self._pub_blending.publish(result_to_blending(result, header))
        self.get_logger().info(
            f'selected {result.selected} from {len(pool.demonstrations)} demonstrations')


def main(args: list[str] | None = None) -> None:
    try:
        rclpy.init(args=args)
    except RuntimeError as err:  # an unreadable --params-file, a malformed -p: rcl says which
        sys.stderr.write(f'selector: {err}\n')
        raise SystemExit(2) from None
    node = None
    try:
        node = SelectorNode()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # a take that SIGINT/SIGTERM interrupts under load fails in rclpy itself
        # (ros/joint_state_publisher#117): the same shutdown, unless the context is up
        if rclpy.ok():
            raise
    except ParameterException as err:  # a parameter of the wrong type: one line, exit 2
        sys.stderr.write(f'selector: {err}\n')
        raise SystemExit(2) from None
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
