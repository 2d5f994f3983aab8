"""Nodes that read their parameters once at start refuse ``ros2 param set`` (before, a set was
accepted and changed nothing); the tracker and the gaze controller take them live
(test_tracker_replay.py)."""

from __future__ import annotations

import pytest
import rclpy
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient

from ts_bringup.node_harness import in_process_ros


@pytest.mark.timeout(120)
@pytest.mark.parametrize('node, executable, parameter, value', [
    ('pool', 'pool', 'dt', 0.1),
    ('selector', 'selector', 'min_score', 0.5),
])
def test_a_parameter_read_at_start_cannot_be_set_later(ros_graph, node, executable, parameter,
                                                       value) -> None:
    in_process_ros(ros_graph.env)
    context = rclpy.Context()
    rclpy.init(context=context)
    probe = rclpy.create_node('parameter_probe', context=context)
    executor = rclpy.executors.SingleThreadedExecutor(context=context)
    executor.add_node(probe)
    try:
        ros_graph.start(node, executable)
        ros_graph.wait_log(node, 'ready', timeout=60.0)
        client = AsyncParameterClient(probe, node)
        assert client.wait_for_services(timeout_sec=15.0)
        future = client.set_parameters([Parameter(parameter, value=value)])
        executor.spin_until_future_complete(future, timeout_sec=15.0)
        (result,) = future.result().results
    finally:
        probe.destroy_node()
        rclpy.try_shutdown(context=context)
    assert not result.successful and 'read-only' in result.reason, result.reason
