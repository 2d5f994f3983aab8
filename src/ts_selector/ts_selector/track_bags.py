"""Writing bags of object tracks (``/tracker/objects``, ``/attention/salient_object``,
``/demonstration/boundary`` and ``/demonstration/index``) from demonstrations, for tests and
benchmarks of the pool and selector.

Per demonstration: the salient object is announced, the boundary and index = j, then one
``MarkerArray`` per sample (stamped with its time), then index -1 and a pause. Messages are
logged at their stamp; the index changes lie half a sample away from the nearest frame.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from std_msgs.msg import Int32, String

from ts_pool.conversions import BOUNDARY_DEPTH, BOUNDARY_TOPIC, BOUNDARY_TYPE, boundary_message
from ts_rosbag import BagWriter, QosSpec
from ts_tracker.conversions import observations_to_markers

OBJECTS = '/tracker/objects'
SALIENT = '/attention/salient_object'
INDEX = '/demonstration/index'


def write_track_bag(path: str | Path, demonstrations: Sequence[Any], pause_s: float = 0.6,
                    extra: Mapping[str, str] | None = None) -> Path:
    """Write ``demonstrations`` (objects with ``index``, ``times``, ``positions``,
    ``orientations``, ``salient``, like ts_sim's SimDemonstration or a RawDemonstration) into a
    rosbag2 folder at ``path``; NaN samples of an object are left out of that frame."""
    out = Path(path)
    t0 = 1.0
    with BagWriter(out) as w:
        # as the tracker offers it: transient local with a history (late joiners catch up)
        w.add_topic(OBJECTS, 'visualization_msgs/msg/MarkerArray',
                    QosSpec(durability='transient_local', depth=600))
        w.add_topic(SALIENT, 'std_msgs/msg/String',
                    QosSpec(durability='transient_local', depth=10))
        w.add_topic(INDEX, 'std_msgs/msg/Int32', 'latched')
        w.add_topic(BOUNDARY_TOPIC, BOUNDARY_TYPE,
                    QosSpec(durability='transient_local', depth=BOUNDARY_DEPTH))

        def index(t_s: float, value: int) -> None:
            t_ns = int(t_s * 1e9)
            w.write(BOUNDARY_TOPIC, t_ns, boundary_message(t_ns, value))
            w.write(INDEX, t_ns, Int32(data=value))

        index(t0, -1)
        t = t0 + 0.1
        for demo in demonstrations:
            times = np.asarray(demo.times, dtype=float) - float(demo.times[0])
            dt = float(np.median(np.diff(times))) if times.size > 1 else 0.05
            if demo.salient:
                w.write(SALIENT, int(t * 1e9), String(data=str(demo.salient)))
            t += 0.1
            index(t, int(demo.index))
            start = t + dt / 2
            for k, tk in enumerate(times):
                obs = {}
                for name, p in demo.positions.items():
                    q = demo.orientations[name][k]
                    if np.all(np.isfinite(p[k])) and np.all(np.isfinite(q)):
                        obs[name] = (p[k], q)
                stamp = start + float(tk)
                w.write(OBJECTS, int(stamp * 1e9), observations_to_markers(stamp, obs))
            t = start + float(times[-1]) + dt / 2
            index(t, -1)
            t += pause_s
    return out
