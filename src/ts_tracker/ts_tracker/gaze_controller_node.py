"""``gaze_controller`` node: turn the head towards the salient object with bounded velocity.

Subscribes ``/attention/salient_object``, ``/tracker/objects`` (position of that object) and
``/head/joint_states``; publishes ``/head_controller/commands`` ([pan, tilt], ros2_control
forward command convention) at ``rate_hz``. The control law is :class:`GazeController`.
"""

from __future__ import annotations

import sys
import time

import rclpy
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, String
from visualization_msgs.msg import MarkerArray

from ts_tracker import conversions as conv
from ts_tracker.config import (
    NODE_SETTINGS,
    default_parameters,
    describe,
    gaze_config_from_parameters,
    node_settings,
    plain_value,
    reconfigured,
)
from ts_tracker.errors import ConfigError, TrackerError
from ts_tracker.gaze import GazeController

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL, history=HistoryPolicy.KEEP_LAST)
RELIABLE_10 = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                         history=HistoryPolicy.KEEP_LAST)
RELIABLE_50 = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE,
                         history=HistoryPolicy.KEEP_LAST)
SENSOR = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT,
                    durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)

NODE_PARAMETERS = {
    'rate_hz': (30.0, 'command rate (Hz)'),
    **NODE_SETTINGS,
}


class GazeControllerNode(Node):
    def __init__(self) -> None:
        super().__init__('gaze_controller')
        for name, (value, text) in NODE_PARAMETERS.items():
            self.declare_parameter(name, value, ParameterDescriptor(description=text))
        flat = {}
        for name, value in default_parameters().items():
            if name.startswith(('gaze.', 'head.')):
                flat[name] = self.declare_parameter(
                    name, value, ParameterDescriptor(description=describe(name))).value
        config, geometry = gaze_config_from_parameters(flat)
        self.controller = GazeController(config, geometry)
        self._flat = flat
        rate = float(self.get_parameter('rate_hz').value)
        if not rate > 0.0:
            raise TrackerError(f'rate_hz must be > 0, got {rate}')
        self.dt = 1.0 / rate
        self.pan_joint, self.tilt_joint, self.throttle = node_settings(
            {name: self.get_parameter(name).value for name in NODE_SETTINGS})
        self._last_warn: dict[str, float] = {}
        self.salient: str | None = None
        self.pub = self.create_publisher(Float64MultiArray, '/head_controller/commands',
                                         RELIABLE_10)
        self.create_subscription(String, '/attention/salient_object', self.on_salient, LATCHED)
        self.create_subscription(MarkerArray, '/tracker/objects', self.on_objects, RELIABLE_50)
        self.create_subscription(JointState, '/head/joint_states', self.on_joint_state, SENSOR)
        self.create_timer(self.dt, self.on_timer)
        self.add_on_set_parameters_callback(self.on_set_parameters)
        self.get_logger().info(f'gaze_controller ready at {rate:g} Hz')

    def on_set_parameters(self, params: list[Parameter]) -> SetParametersResult:
        """``ros2 param set`` on the running controller: the gaze and head settings take effect
        at the next step (a value the configuration refuses is refused with its reason); the
        command rate needs a restart."""
        changes = {p.name: plain_value(p.value) for p in params}
        if 'rate_hz' in changes:
            return SetParametersResult(successful=False, reason='rate_hz: set when the '
                                       'gaze controller starts (restart it with the new value)')
        try:
            new = reconfigured(self._flat, changes, gaze_config_from_parameters)
            settings = node_settings(changes, (self.pan_joint, self.tilt_joint, self.throttle))
        except ConfigError as err:
            return SetParametersResult(successful=False, reason=str(err))
        if new is not None:
            self._flat, (self.controller.config, self.controller.geometry) = new
        self.pan_joint, self.tilt_joint, self.throttle = settings
        self.get_logger().info(f'parameters set: {", ".join(sorted(changes))}')
        return SetParametersResult(successful=True)

    def warn(self, key: str, text: str) -> None:
        now = time.monotonic()
        if now - self._last_warn.get(key, -1e9) >= self.throttle:
            self._last_warn[key] = now
            self.get_logger().warning(text)

    def on_salient(self, msg: String) -> None:
        name = msg.data.strip() or None
        if name != self.salient:
            self.salient = name
            self.controller.clear_target()
            self.get_logger().info(f'looking at: {name or "nothing"}')

    def on_objects(self, msg: MarkerArray) -> None:
        if self.salient is None:
            return
        stamp, observations = conv.markers_to_observations(msg)
        if self.salient in observations:
            try:
                self.controller.set_target(stamp, observations[self.salient][0],
                                           arrival=time.monotonic())
            except ValueError as err:
                self.warn('target', f'target dropped: {err}')

    def on_joint_state(self, msg: JointState) -> None:
        try:
            _, pan, tilt = conv.joint_state_to_head(msg, self.pan_joint, self.tilt_joint)
            self.controller.set_head_state(pan, tilt)
        except (TrackerError, ParameterException) as err:  # bad parameters: one line, exit 2
            self.warn('head', f'head joint state dropped: {err}')

    def on_timer(self) -> None:
        command = self.controller.step(time.monotonic(), self.dt)
        if command is not None and self.controller.target is not None:
            self.pub.publish(conv.head_command_to_msg(*command))


def main(args: list[str] | None = None) -> None:
    try:
        rclpy.init(args=args)
    except RuntimeError as err:  # an unreadable --params-file, a malformed -p: rcl says which
        sys.stderr.write(f'gaze_controller: {err}\n')
        raise SystemExit(2) from None
    node = None
    try:
        node = GazeControllerNode()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # a take that SIGINT/SIGTERM interrupts under load fails in rclpy itself
        # (ros/joint_state_publisher#117): the same shutdown, unless the context is up
        if rclpy.ok():
            raise
    except (TrackerError, ParameterException) as err:  # bad parameters: one line, exit 2
        sys.stderr.write(f'gaze_controller: {err}\n')
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
        raise SystemExit(2) from None
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
