"""Messages of the simulated world (the only ts_sim module that knows message layouts).

Ground truth uses ts_tracker's ``observations_to_markers``, so ``/sim/ground_truth`` has exactly
the ``/tracker/objects`` layout of docs/topics.md; images, camera info and head joint states use
ts_tracker's converters too. Nothing here needs ``rclpy.init``.
"""

from __future__ import annotations

from builtin_interfaces.msg import Time
from std_msgs.msg import Int32
from visualization_msgs.msg import Marker, MarkerArray

from ts_sim.scenario import Scenario
from ts_sim.world import WorldState
from ts_tracker.conversions import (
    DEFAULT_COLOURS,
    JPEG_CHROMA_SUBSAMPLING,
    bgr_to_compressed,
    bgr_to_image,
    camera_to_camera_info,
    head_to_joint_state,
    msg_to_head_command,
    observations_to_markers,
    seconds_to_stamp,
)

__all__ = [
    'JPEG_CHROMA_SUBSAMPLING',
    'bgr_to_compressed',
    'bgr_to_image',
    'camera_to_camera_info',
    'ground_truth_markers',
    'head_to_joint_state',
    'index_msg',
    'msg_to_head_command',
    'seconds_to_stamp',
    'stamp_from_ns',
]


def stamp_from_ns(t_ns: int) -> Time:
    """builtin_interfaces/Time of integer nanoseconds (exact; float seconds near 1.8e9 s are
    only good to about 240 ns)."""
    t_ns = int(t_ns)
    return Time(sec=t_ns // 1_000_000_000, nanosec=t_ns % 1_000_000_000)


def ground_truth_markers(
    stamp: float | Time, state: WorldState, scenario: Scenario
) -> MarkerArray:
    """``/sim/ground_truth``: every object of ``state`` as one Marker (``/tracker/objects``).

    ``stamp`` is float seconds or a Time."""
    observations = {
        name: (state.positions[name], state.orientations[name]) for name in scenario.objects
    }
    colours = {
        name: DEFAULT_COLOURS.get(spec.color, (0.5, 0.5, 0.5, 1.0))
        for name, spec in scenario.objects.items()
    }
    scales = {name: spec.size for name, spec in scenario.objects.items()}
    msg = observations_to_markers(stamp, observations, 'world', colours, scales)
    for marker in msg.markers:
        if scenario.objects[marker.ns].shape in ('box', 'basket'):
            marker.type = Marker.CUBE
    return msg


def index_msg(index: int) -> Int32:
    """``/demonstration/index``: the demonstration number, -1 between demonstrations."""
    return Int32(data=int(index))
