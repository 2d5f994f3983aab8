"""``tracker`` node: stereo images + camera info + head joint states -> object tracks, saliency.

Subscribes ``/stereo/{left,right}/image_raw`` (and/or ``.../compressed``, parameter
``image_transport``: auto, raw or compressed), ``/stereo/{left,right}/camera_info`` and
``/head/joint_states``; publishes ``/tracker/objects``, ``/attention/salient_object`` and
``/attention/saliency`` (docs/topics.md). All tracking is :class:`TrackingPipeline`, the same
code as the offline ``track_bag``. Bad input gives a throttled warning and is dropped.
"""

from __future__ import annotations

import sys
import time
from typing import Any

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, JointState
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from ts_tracker import conversions as conv
from ts_tracker.config import (
    NODE_SETTINGS,
    default_parameters,
    describe,
    node_settings,
    object_parameters,
    pipeline_config_from_parameters,
    plain_value,
    reconfigured,
)
from ts_tracker.errors import ConfigError, TrackerError
from ts_tracker.pipeline import PipelineOutput, TrackingPipeline

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL, history=HistoryPolicy.KEEP_LAST)
RELIABLE_50 = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE,
                         history=HistoryPolicy.KEEP_LAST)
RELIABLE_10 = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                         history=HistoryPolicy.KEEP_LAST)
SENSOR = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT,
                    durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)
# head states are small and each one counts (a lost one during a head turn leaves the pose of
# the pairs there unknown): a busy tracker keeps 3 s of them at 30 Hz instead of 0.17 s
HEAD_STATES = QoSProfile(depth=100, reliability=ReliabilityPolicy.BEST_EFFORT,
                         durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)

# parameters that shape the subscriptions, the publishers or the declared object parameters
RESTART_PARAMETERS = frozenset({'objects', 'image_transport', 'history_depth'})


NODE_PARAMETERS = {
    'image_transport': ('auto', 'images to use: auto (raw if it arrives, else compressed), raw, '
                                'compressed'),
    **NODE_SETTINGS,
    'history_depth': (600, '/tracker/objects frames kept for late joiners (transient local): a '
                           'pool restarted within this many frames gets what it missed'),
}


class TrackerNode(Node):
    def __init__(self) -> None:
        super().__init__('tracker')
        for name, (value, text) in NODE_PARAMETERS.items():
            self.declare_parameter(name, value, ParameterDescriptor(description=text))
        flat: dict[str, Any] = {}
        for name, value in default_parameters().items():
            if name.startswith('gaze.'):
                continue
            flat[name] = self.declare_parameter(
                name, value, ParameterDescriptor(description=describe(name))).value
        names = self.declare_parameter(
            'objects', object_parameters()['objects'],
            ParameterDescriptor(description='names of the tracked objects (colour names)')).value
        defaults = object_parameters()
        flat['objects'] = list(names)
        for obj in names:
            for key in ('hsv_ranges', 'min_area_px', 'max_area_px', 'min_elongation', 'rgba',
                        'shape', 'size_m', 'profile'):
                full = f'{obj}.{key}'
                default = defaults.get(full)
                descriptor = ParameterDescriptor(description=describe(full))
                if default is None and key == 'hsv_ranges':
                    # a colour of its own has no default range: without one the configuration
                    # refuses it, as offline (a made-up range would track something else)
                    value = self.declare_parameter(full, Parameter.Type.INTEGER_ARRAY,
                                                   descriptor).value
                    if value is not None:
                        flat[full] = value
                    continue
                if default is None:
                    default = {'min_area_px': 40.0, 'max_area_px': 80000.0,
                               'min_elongation': 2.0, 'rgba': [0.5, 0.5, 0.5, 1.0],
                               'shape': 'none', 'size_m': [0.0, 0.0, 0.0],
                               'profile': [1.0, 0.0, 1.0, 1.0]}[key]
                flat[full] = self.declare_parameter(full, default, descriptor).value
        self.config = pipeline_config_from_parameters(flat)
        self.pipeline = TrackingPipeline(self.config)
        self._flat = flat
        self.transport = str(self.get_parameter('image_transport').value)
        if self.transport not in ('auto', 'raw', 'compressed'):
            raise TrackerError(f'image_transport must be auto, raw or compressed, '
                               f'got {self.transport!r}')
        self.pan_joint, self.tilt_joint, self.throttle = node_settings(
            {name: self.get_parameter(name).value for name in NODE_SETTINGS})
        history_depth = int(self.get_parameter('history_depth').value)
        if history_depth < 1:
            raise TrackerError(f'history_depth must be >= 1 frame, got {history_depth}')
        self._colours = {o.name: o.rgba for o in self.config.tracker.objects}
        self._source: dict[str, str] = {}
        self._last_warn: dict[str, float] = {}
        self._last_stamp: dict[str, int] = {}
        self._period: dict[str, int] = {}
        self._skipped: dict[str, int] = {}
        self._arrival: dict[int, float] = {}  # image stamp (ns) -> wall time of its first view
        self._rate_ref: tuple[int, float] | None = None
        self._stamp_rate = 1.0  # image stamp seconds per wall-clock second (replay rate)
        self.frames = 0
        self._restarts = 0

        # transient local with a history: volatile readers match as before, and a restarted
        # pool gets the frames it missed (docs/robustness.md)
        self.pub_objects = self.create_publisher(
            MarkerArray, '/tracker/objects',
            QoSProfile(depth=history_depth,
                       reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.TRANSIENT_LOCAL,
                       history=HistoryPolicy.KEEP_LAST))
        # latched with the last 10 changes: a restarted pool can tell which object was salient
        # when a demonstration it recovers started (docs/topics.md)
        self.pub_salient = self.create_publisher(
            String, '/attention/salient_object',
            QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.pub_saliency = self.create_publisher(DiagnosticArray, '/attention/saliency',
                                                  RELIABLE_10)
        self._salient: str | None = None
        self.pub_salient.publish(conv.salient_to_msg(None))
        for side in ('left', 'right'):
            self.create_subscription(CameraInfo, f'/stereo/{side}/camera_info',
                                     lambda m, s=side: self.on_camera_info(s, m), LATCHED)
            if self.transport in ('auto', 'raw'):
                self.create_subscription(Image, f'/stereo/{side}/image_raw',
                                         lambda m, s=side: self.on_image(s, 'raw', m), SENSOR)
            if self.transport in ('auto', 'compressed'):
                self.create_subscription(
                    CompressedImage, f'/stereo/{side}/image_raw/compressed',
                    lambda m, s=side: self.on_image(s, 'compressed', m), SENSOR)
        self.create_subscription(JointState, '/head/joint_states', self.on_joint_state,
                                 HEAD_STATES)
        self.add_on_set_parameters_callback(self.on_set_parameters)
        self.get_logger().info(
            f'tracker ready: objects {", ".join(self.config.tracker.names)}, '
            f'images {self.transport}'
        )

    # ------------------------------------------------------------------ helpers
    def warn(self, key: str, text: str) -> None:
        """Throttled warning per problem kind (rclpy's throttle is per call site only)."""
        now = time.monotonic()
        if now - self._last_warn.get(key, -1e9) >= self.throttle:
            self._last_warn[key] = now
            self.get_logger().warning(text)

    def on_set_parameters(self, params: list[Parameter]) -> SetParametersResult:
        """``ros2 param set`` on the running tracker: colour ranges, sizes, shapes and every
        segmentation, stereo, saliency, head and pipeline setting take effect from the next
        pair (the pipeline is reconfigured; a value the configuration refuses is refused with
        its reason); what shapes the subscriptions or the publishers needs a restart."""
        changes = {p.name: plain_value(p.value) for p in params}
        fixed = sorted(set(changes) & RESTART_PARAMETERS)
        if fixed:
            return SetParametersResult(
                successful=False, reason=f'{", ".join(fixed)}: set when the tracker starts '
                                         '(restart it with the new value)')
        try:
            new = reconfigured(self._flat, changes, pipeline_config_from_parameters)
            settings = node_settings(changes, (self.pan_joint, self.tilt_joint, self.throttle))
        except ConfigError as err:
            return SetParametersResult(successful=False, reason=str(err))
        if new is not None:
            self._flat, self.config = new
            self.pipeline.reconfigure(self.config)
            self._colours = {o.name: o.rgba for o in self.config.tracker.objects}
        self.pan_joint, self.tilt_joint, self.throttle = settings
        self.get_logger().info(f'parameters set: {", ".join(sorted(changes))}')
        return SetParametersResult(successful=True)

    def on_camera_info(self, side: str, msg: CameraInfo) -> None:
        try:
            self.pipeline.set_camera(side, conv.camera_info_to_camera(msg))
        except TrackerError as err:
            self.warn(f'info-{side}', f'{side} camera info dropped: {err}')

    def on_joint_state(self, msg: JointState) -> None:
        try:
            stamp, pan, tilt = conv.joint_state_to_head(msg, self.pan_joint, self.tilt_joint)
            self.publish(self.pipeline.add_head_state(stamp, pan, tilt))
        except TrackerError as err:
            self.warn('head', f'head joint state dropped: {err}')

    def on_image(self, side: str, transport: str, msg: Image | CompressedImage) -> None:
        if self.transport == 'auto':
            source = self._source.setdefault(side, transport)
            if source != transport:
                return
        try:
            image = conv.image_to_bgr(msg) if transport == 'raw' else conv.compressed_to_bgr(msg)
            stamp_ns = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
            self.check_skipped(side, stamp_ns)
            jump_ns = self.pipeline.config.pair_timeout_s * 1e9  # the pipeline's restart rule
            if self._arrival and stamp_ns < max(self._arrival) - jump_ns:
                self._arrival.clear()  # stamps jumped back (a bag restarted): a new stream
                self._rate_ref = None
            self._arrival.setdefault(stamp_ns, time.monotonic())
            self.publish(self.pipeline.add_image(side, stamp_ns, image))
        except TrackerError as err:
            self.warn(f'image-{side}', f'{side} image dropped: {err}')

    def check_skipped(self, side: str, stamp_ns: int) -> None:
        """Warn when images of a camera are skipped: the stamp gap to the previous image is
        more than 1.5 image periods (the period is the smallest gap seen). Sensor-data QoS drops
        the images a busy tracker cannot take in time (e.g. a bag replayed too fast)."""
        last = self._last_stamp.get(side)
        self._last_stamp[side] = stamp_ns
        if last is None or stamp_ns <= last:  # first image, or time jumped back (bag loop)
            return
        gap = stamp_ns - last
        period = min(gap, self._period.get(side, gap))
        self._period[side] = period
        if gap * 2 > period * 3:
            self._skipped[side] = self._skipped.get(side, 0) + round(gap / period) - 1
            self.warn(f'behind-{side}', f'{side} images skipped: {self._skipped[side]} so far '
                                        f'(stamp gap {gap * 1e-9:.3f} s, period '
                                        f'{period * 1e-9:.3f} s); the tracker falls behind the '
                                        'image rate, replay slower')

    def check_lag(self, stamp_s: float) -> None:
        """Warn when the output of a pair lags its images by more than half an image period
        of stamp time (wall latency times the stamp rate): consumers that cut
        ``/tracker/objects`` by unstamped topics such as ``/demonstration/index`` then see the
        frames too late (e.g. a bag replayed faster than the tracker runs)."""
        now = time.monotonic()
        stamps = sorted(self._arrival)
        if self._rate_ref is None:
            self._rate_ref = (stamps[-1], self._arrival[stamps[-1]])
        elif self._arrival[stamps[-1]] - self._rate_ref[1] >= 1.0:
            self._stamp_rate = ((stamps[-1] - self._rate_ref[0]) * 1e-9
                                / (self._arrival[stamps[-1]] - self._rate_ref[1]))
            self._rate_ref = (stamps[-1], self._arrival[stamps[-1]])
        nearest = min(stamps, key=lambda s: abs(s * 1e-9 - stamp_s))
        arrival = self._arrival[nearest]
        for old in stamps:  # forget stamps more than 2 s older than this pair
            if old < nearest - 2_000_000_000:
                del self._arrival[old]
        period = min(self._period.values(), default=0) * 1e-9
        lag = (now - arrival) * self._stamp_rate
        if period > 0 and lag > period / 2:
            self.warn('lag', f'output lags its images by {lag:.3f} s of stamp time '
                             f'({1000 * (now - arrival):.0f} ms wall at {self._stamp_rate:.1f}x), '
                             f'more than half an image period ({period / 2:.3f} s): the tracker '
                             'falls behind; a consumer that cuts by the unstamped '
                             '/demonstration/index (no /demonstration/boundary) gets these '
                             'frames after index changes they belong before; replay slower')

    def publish(self, outputs: list[PipelineOutput]) -> None:
        if self.pipeline.restarts != self._restarts:
            self._restarts = self.pipeline.restarts
            self.get_logger().info(
                f'the input stamps jumped back by more than '
                f'{self.pipeline.config.pair_timeout_s:g} s (a bag restarted?): tracking and '
                'saliency start over')
        for err in self.pipeline.take_errors():
            self.warn(type(err).__name__, str(err))
        for out in outputs:
            frame = out.frame
            self.frames += 1
            if self._arrival:
                self.check_lag(frame.stamp)
            stamp = conv.seconds_to_stamp(frame.stamp)
            self.pub_objects.publish(
                conv.observations_to_markers(stamp, frame.observations(), 'world', self._colours)
            )
            s = out.saliency
            self.pub_saliency.publish(conv.saliency_to_diagnostics(
                stamp, s.saliency, s.position_variance, s.orientation_variance, s.salient))
            if s.salient != self._salient:
                self._salient = s.salient
                self.pub_salient.publish(conv.salient_to_msg(s.salient))
                self.get_logger().info(f'salient object: {s.salient or "none"}')
            for name, reason in frame.missing.items():
                if reason.startswith('colour matches nothing'):
                    self.warn(f'colour-{name}', f'object {name!r}: {reason} (check its '
                                                f'{name}.hsv_ranges)')


def main(args: list[str] | None = None) -> None:
    try:
        rclpy.init(args=args)
    except RuntimeError as err:  # an unreadable --params-file, a malformed -p: rcl says which
        sys.stderr.write(f'tracker: {err}\n')
        raise SystemExit(2) from None
    node = None
    try:
        node = TrackerNode()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # a take that SIGINT/SIGTERM interrupts under load fails in rclpy itself
        # (ros/joint_state_publisher#117): the same shutdown, unless the context is up
        if rclpy.ok():
            raise
    except (TrackerError, ParameterException) as err:  # bad parameters: one line, exit 2
        sys.stderr.write(f'tracker: {err}\n')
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
