"""The ``/demonstration/boundary`` subscription shared by the nodes that cut by it (pool,
selector, human model): QoS of docs/topics.md, parsing, and the throttled warning for a malformed
message, so each node only says what a boundary does to it."""

from __future__ import annotations

from collections.abc import Callable

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.subscription import Subscription
from std_msgs.msg import Header

from .conversions import BOUNDARY_DEPTH, BOUNDARY_TOPIC, boundary_from_message
from .errors import PoolError

BoundaryCallback = Callable[[float, int], None]
HistoryAwareCallback = Callable[[float, int, int | None], None]


def boundary_qos() -> QoSProfile:
    """Reliable, transient local, the recent boundaries for late joiners."""
    return QoSProfile(depth=BOUNDARY_DEPTH, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def on_boundary_message(node: Node, msg: Header, callback: BoundaryCallback) -> None:
    """Parse one boundary and pass (stamp_s, index) on; a malformed one is dropped with a
    throttled warning."""
    try:
        stamp, index = boundary_from_message(msg)
    except PoolError as err:
        node.get_logger().warning(f'dropped {BOUNDARY_TOPIC} message: {err}',
                                  throttle_duration_sec=5.0)
        return
    callback(stamp, index)


def subscribe_boundaries(node: Node, callback: BoundaryCallback) -> Subscription:
    """Subscribe ``node`` to ``/demonstration/boundary``; ``callback(stamp_s, index)``."""
    return node.create_subscription(Header, BOUNDARY_TOPIC,
                                    lambda msg: on_boundary_message(node, msg, callback),
                                    boundary_qos())


def source_ns(info: object) -> int | None:
    """The publisher's send time (wall clock, ns) of a received message's info, if known."""
    sent = info.get('source_timestamp') if isinstance(info, dict) else getattr(
        info, 'source_timestamp', None)
    return int(sent) if sent else None


def subscribe_boundaries_with_history(node: Node, callback: HistoryAwareCallback,
                                      ) -> Subscription:
    """Like :func:`subscribe_boundaries`; ``callback(stamp_s, index, sent_ns)`` with the
    publisher's send time (None if unknown), so a node can tell its latched history apart."""

    def on_message(msg: Header, info: object) -> None:
        sent = source_ns(info)
        on_boundary_message(node, msg, lambda stamp, index: callback(stamp, index, sent))

    return node.create_subscription(Header, BOUNDARY_TOPIC, on_message, boundary_qos())
