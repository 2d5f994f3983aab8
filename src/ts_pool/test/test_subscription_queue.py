"""take_queued hands over what a subscription holds and the executor has not taken yet."""

from __future__ import annotations

import time

from ts_bringup.node_harness import in_process_ros
from ts_pool.subscription_queue import take_queued


def test_take_queued_yields_every_queued_message_in_order_then_stops(ros_graph) -> None:
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from std_msgs.msg import Int32

    in_process_ros(ros_graph.env)
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node('queue_probe', context=context)
        qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        called: list[int] = []
        sub = node.create_subscription(Int32, '/queue_probe', lambda m: called.append(m.data),
                                       qos)
        pub = node.create_publisher(Int32, '/queue_probe', qos)
        deadline = time.monotonic() + 10.0
        while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        for i in range(30):
            pub.publish(Int32(data=i))
        taken: list[int] = []
        while len(taken) < 30 and time.monotonic() < deadline:  # intra-host delivery is async
            taken += [msg.data for msg, _info in take_queued(sub)]
            time.sleep(0.02)
        assert taken == list(range(30))
        assert called == []  # nothing left for the executor, nothing taken twice
        assert list(take_queued(sub)) == []
    finally:
        rclpy.try_shutdown(context=context)
