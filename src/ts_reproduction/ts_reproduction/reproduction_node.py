"""``reproduction`` node: learns the selected task spaces and reproduces them on the robot.

Subscribes to the pool (``/task_space_pool/demonstrations``, ``/task_space_pool/description``),
the selection (``/task_space_selector/selection``), the Task Blending Matrix
(``/task_space_selector/blending``), the current objects (``/tracker/objects``) and the salient
object; publishes ``/reproduction/joint_trajectory`` and ``/reproduction/task_path``. The model
is (re)learned when its inputs change; a reproduction is planned when the model changes or an
object moved by more than ``replan_threshold_m``. All science is in the core modules.
"""

from __future__ import annotations

import sys
import time

import numpy as np
import rclpy
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Header, String
from trajectory_msgs.msg import JointTrajectory
from visualization_msgs.msg import MarkerArray

from ts_reproduction.conversions import (
    blending_from_message,
    joint_trajectory,
    scene_from_markers,
    task_path,
)
from ts_reproduction.errors import ReproductionError
from ts_reproduction.generalisation import Scene, reproduce_in_scene
from ts_reproduction.learning import learn_movement
from ts_reproduction.offline import (
    learning_input_from_selection,
    prepare_robot,
    reference_scene,
    selection_from_topics,
)
from ts_reproduction.optimisation import OptimisationConfig
from ts_reproduction.robot import robot_config


def latched(depth: int) -> QoSProfile:
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def reliable(depth: int = 10) -> QoSProfile:
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


class ReproductionNode(Node):
    """Thin node around :func:`learn_movement` and :func:`reproduce_in_scene`."""

    def __init__(self) -> None:
        super().__init__('reproduction')

        # read only: read once at start (``ros2 param set`` is refused, not silently ignored)
        def param(name: str, default: object, text: str) -> object:
            return self.declare_parameter(
                name, default, ParameterDescriptor(description=text, read_only=True)).value

        self.urdf = str(param('urdf', '', 'robot URDF path; empty = TALOS of '
                              'example-robot-data'))
        self.auto_place = bool(param('auto_place', True, 'stand the robot in front of the '
                                     'demonstration scene (else base_position/base_yaw)'))
        self.base_position = [float(v) for v in param(
            'base_position', [0.0, 0.0, 0.0], 'robot root position in world (m)')]
        self.base_yaw = float(param('base_yaw', 0.0, 'robot root yaw in world (rad)'))
        self.active_joints = [str(v) for v in param(
            'active_joints', [''], 'joints the controller moves; [""] = TALOS defaults') if v]
        self.hands = [str(v) for v in param(
            'hands', [''], 'hand frames as name=frame; [""] = TALOS grippers') if v]
        self.replan_period = float(param('replan_period_s', 1.0,
                                         'how often to check for a new plan (s)'))
        self.replan_threshold = float(param('replan_threshold_m', 0.01,
                                            'replan when an object moved more than this (m)'))
        self.n_attractors = int(param('n_attractors', 12, 'attractors of the trajectory'))
        self.max_iterations = int(param('max_iterations', 40, 'L-BFGS iterations'))
        self.seed = int(param('seed', 0, 'random seed of the GMM fit'))
        self.pool_trajectories: dict[int, JointTrajectory] = {}
        self.description: String | None = None
        self.selected: list[str] | None = None
        self.blending: tuple[list[str], np.ndarray] | None = None
        self.objects: dict[str, np.ndarray] = {}
        self.salient: str | None = None
        self.model_dirty = False
        self.model = None
        self.moving: set[str] = set()
        self.robot = None
        self.robot_failed = False
        self.planned_scene: dict[str, np.ndarray] | None = None
        self._warned: dict[str, float] = {}
        self.pub_traj = self.create_publisher(JointTrajectory, '/reproduction/joint_trajectory',
                                              reliable())
        from nav_msgs.msg import Path

        self.pub_path = self.create_publisher(Path, '/reproduction/task_path', reliable())
        self.create_subscription(JointTrajectory, '/task_space_pool/demonstrations',
                                 self.on_pool_trajectory, latched(100))
        self.create_subscription(String, '/task_space_pool/description', self.on_description,
                                 latched(1))
        self.create_subscription(String, '/task_space_selector/selection', self.on_selection,
                                 latched(1))
        self.create_subscription(JointTrajectory, '/task_space_selector/blending',
                                 self.on_blending, latched(1))
        self.create_subscription(MarkerArray, '/tracker/objects', self.on_objects, reliable(50))
        self.create_subscription(String, '/attention/salient_object', self.on_salient,
                                 latched(1))
        self.timer = self.create_timer(self.replan_period, self.on_timer)
        self.get_logger().info('reproduction node ready')

    def warn(self, key: str, text: str) -> None:
        """Warning throttled per kind of problem (5 s), so one kind never hides another."""
        now = time.monotonic()
        if now - self._warned.get(key, -1e9) >= 5.0:
            self._warned[key] = now
            self.get_logger().warning(text)

    # -- inputs ---------------------------------------------------------------------------
    def on_pool_trajectory(self, msg: JointTrajectory) -> None:
        from ts_pool.conversions import trajectory_index
        from ts_pool.errors import PoolError

        try:
            self.pool_trajectories[trajectory_index(msg)] = msg
        except PoolError as err:
            self.warn('pool', f'dropped pool trajectory: {err}')
            return
        self.model_dirty = True

    def on_description(self, msg: String) -> None:
        self.description = msg
        self.model_dirty = True

    def on_selection(self, msg: String) -> None:
        from ts_selector.conversions import selection_from_message

        try:
            self.selected = selection_from_message(msg)
        except Exception as err:  # YAML errors of any kind: drop the message
            self.warn('selection', f'dropped selection message: {err}')
            return
        self.model_dirty = True

    def on_blending(self, msg: JointTrajectory) -> None:
        try:
            self.blending = blending_from_message(msg)
        except ReproductionError as err:
            self.warn('blending', f'dropped blending message: {err}')
            return
        self.model_dirty = True

    def on_objects(self, msg: MarkerArray) -> None:
        try:
            _stamp, positions = scene_from_markers(msg)
        except Exception as err:  # malformed markers: drop the message
            self.warn('objects', f'dropped /tracker/objects message: {err}')
            return
        self.objects.update(positions)

    def on_salient(self, msg: String) -> None:
        self.salient = msg.data or None

    # -- work -----------------------------------------------------------------------------
    def _learn(self) -> None:
        from ts_pool.conversions import messages_to_pool

        if self.description is None or self.selected is None or self.blending is None:
            return
        self.model_dirty = False
        try:
            pool = messages_to_pool(self.pool_trajectories, self.description)
            view = selection_from_topics(pool, self.selected, *self.blending)
            self.model = learn_movement(learning_input_from_selection(pool, view),
                                        seed=self.seed)
            ref = reference_scene(pool, view)
        except Exception as err:  # bad or incomplete inputs: keep running, wait for more
            self.model = None
            self.warn('learn', f'cannot learn the movement yet: {err}')
            return
        self.moving = ref.moving
        if self.salient is None:
            self.salient = ref.scene.salient
        if self.robot is None and not self.robot_failed:
            try:
                self.robot = prepare_robot(
                    robot_config(self.urdf, self.active_joints, self.hands,
                                 base_position=tuple(self.base_position),
                                 base_yaw=self.base_yaw), ref.scene, self.auto_place)
            except ReproductionError as err:
                self.robot_failed = True
                self.get_logger().error(f'robot model: {err}')
                return
        self.planned_scene = None
        self.get_logger().info(
            f'learned {", ".join(self.selected)} with K={self.model.order.n_components}')

    def _scene_moved(self) -> bool:
        if self.planned_scene is None:
            return True
        for name, p in self.objects.items():
            old = self.planned_scene.get(name)
            if old is None or np.linalg.norm(p - old) > self.replan_threshold:
                return True
        return False

    def on_timer(self) -> None:
        if self.model_dirty:
            self._learn()
        if self.model is None or self.robot is None or not self.objects:
            return
        if not self._scene_moved():
            return
        scene = Scene({k: v.copy() for k, v in self.objects.items()}, self.salient)
        self.planned_scene = scene.positions
        cfg = OptimisationConfig(n_attractors=self.n_attractors,
                                 max_iterations=self.max_iterations)
        try:
            rep = reproduce_in_scene(self.robot, self.model, scene, self.moving, cfg)
        except ReproductionError as err:
            self.warn('reproduce', f'cannot reproduce in this scene: {err}')
            return
        header = Header(frame_id='world', stamp=self.get_clock().now().to_msg())
        dt = float(np.median(np.diff(self.model.times)))
        self.pub_traj.publish(joint_trajectory(self.robot.joint_names, rep.result.rollout.q, dt,
                                               header))
        self.pub_path.publish(task_path(rep.result.rollout.y[:, 0], header))
        self.get_logger().info(
            f'reproduced: endpoint error {1000 * rep.endpoint_error_m:.1f} mm, grasp residual '
            f'{1000 * rep.grasp_residual_m:.1f} mm, joint limit violations '
            f'{rep.joint_limit_violations}, {rep.result.seconds:.2f} s')


def main(args: list[str] | None = None) -> None:
    try:
        rclpy.init(args=args)
    except RuntimeError as err:  # an unreadable --params-file, a malformed -p: rcl says which
        sys.stderr.write(f'reproduction: {err}\n')
        raise SystemExit(2) from None
    node = None
    try:
        node = ReproductionNode()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # a take that SIGINT/SIGTERM interrupts under load fails in rclpy itself
        # (ros/joint_state_publisher#117): the same shutdown, unless the context is up
        if rclpy.ok():
            raise
    except ParameterException as err:  # a parameter of the wrong type: one line, exit 2
        sys.stderr.write(f'reproduction: {err}\n')
        raise SystemExit(2) from None
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
