"""Record -> play -> record across processes keeps messages, order and timing."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from sensor_msgs.msg import Image
from std_msgs.msg import Float64MultiArray, String

from ts_rosbag import BagWriter, open_bag

T0 = 1_700_000_000_000_000_000


def _write_source_bag(path: Path) -> None:
    rng = np.random.default_rng(7)
    with BagWriter(path) as bag:
        bag.add_topic('/numbers', 'std_msgs/msg/Float64MultiArray')
        bag.add_topic('/note', 'std_msgs/msg/String', 'latched')
        bag.add_topic('/camera/image', 'sensor_msgs/msg/Image', 'sensor')
        bag.write('/note', T0, String(data='demonstration 0'))
        t = T0
        for i in range(150):
            # Irregular spacing (5-25 ms) so a player that ignored timing would be caught.
            t += int(rng.integers(5, 25)) * 1_000_000
            bag.write('/numbers', t, Float64MultiArray(data=rng.normal(size=100).tolist()))
            if i % 10 == 0:
                frame = rng.integers(0, 255, size=(120, 160, 3), dtype=np.uint8)
                img = Image(height=120, width=160, encoding='rgb8', step=480,
                            data=frame.tobytes())
                img.header.frame_id = 'camera_left'
                img.header.stamp.sec, img.header.stamp.nanosec = divmod(t, 1_000_000_000)
                bag.write('/camera/image', t, img)


def _read(path: Path) -> dict[str, list[tuple[int, object]]]:
    out: dict[str, list[tuple[int, object]]] = {}
    with open_bag(path) as bag:
        for topic, t_ns, msg in bag.messages():
            out.setdefault(topic, []).append((t_ns, msg))
    return out


def _replay_and_record(ros_graph, source: Path, target: Path, topics: list[str]) -> None:
    rec = ros_graph.start(f'record_{target.name}', 'bag_record', '-o', str(target),
                          '--topics', *topics)
    ros_graph.wait_log(rec.name, 'recording to', timeout=20)
    play = ros_graph.run('bag_play', str(source), '--rate', '1.0',
                         '--wait-for-subscribers', *topics, '--wait-timeout', '20', timeout=60)
    assert play.returncode == 0, play.stderr
    assert 'bag_play: played' in play.stdout
    assert ros_graph.stop(rec.name) == 0
    assert 'wrote' in rec.log()


def _assert_same(a: dict, b: dict, tolerance_ns: int) -> None:
    assert set(a) == set(b)
    for topic in a:
        assert len(a[topic]) == len(b[topic]), topic
        for (_, ma), (_, mb) in zip(a[topic], b[topic], strict=True):
            assert ma == mb, topic  # rclpy messages compare field by field
        ta = np.array([t for t, _ in a[topic]], dtype=np.int64)
        tb = np.array([t for t, _ in b[topic]], dtype=np.int64)
        if len(ta) > 1:
            # the timing is kept: 95 % of the messages within the tolerance; a single message
            # may be late by an OS scheduling hiccup of a shared CI machine (one clean-clone run:
            # 19 ms), never by 40 ms (a player that ignored the timing drifts by up to 1.5 s)
            drift = np.abs((ta - ta[0]) - (tb - tb[0]))
            assert np.percentile(drift, 95) <= tolerance_ns, (topic, drift.max() / 1e6)
            assert drift.max() <= max(tolerance_ns, 40_000_000), (topic, drift.max() / 1e6)


@pytest.mark.flaky(reruns=1)  # one rerun after a machine stall: docs/robustness.md
@pytest.mark.timeout(180)
def test_record_play_record_keeps_messages_order_and_timing(ros_graph, tmp_path):
    source = tmp_path / 'source'
    _write_source_bag(source)
    topics = ['/numbers', '/note', '/camera/image']
    first, second = tmp_path / 'first', tmp_path / 'second'
    _replay_and_record(ros_graph, source, first, topics)
    _replay_and_record(ros_graph, first, second, topics)
    original, once, twice = _read(source), _read(first), _read(second)
    _assert_same(original, once, tolerance_ns=5_000_000)
    _assert_same(once, twice, tolerance_ns=5_000_000)
    with open_bag(first) as bag:
        assert bag.topics['/note'].qos.durability == 'transient_local'
        assert bag.topics['/camera/image'].qos.reliability == 'best_effort'


@pytest.mark.timeout(120)
def test_sigkilled_recorder_leaves_a_recoverable_bag(ros_graph, tmp_path):
    import signal

    source = tmp_path / 'source'
    _write_source_bag(source)
    out = tmp_path / 'killed'
    rec = ros_graph.start('record', 'bag_record', '-o', str(out), '--topics', '/numbers',
                          '--flush-interval', '0.2')
    ros_graph.wait_log('record', 'recording to', timeout=20)
    play = ros_graph.run('bag_play', str(source), '--wait-for-subscribers', '/numbers',
                         timeout=60)
    assert play.returncode == 0, play.stderr
    import time
    time.sleep(0.6)
    ros_graph.signal(rec.name, signal.SIGKILL)
    ros_graph.wait_exit(rec.name)
    info = ros_graph.run('bag_info', str(out))
    assert info.returncode == 2 and 'bag_reindex' in info.stderr
    assert len(info.stderr.strip().splitlines()) == 1
    fixed = ros_graph.run('bag_reindex', str(out))
    assert fixed.returncode == 0, fixed.stderr
    recovered = _read(out)
    assert len(recovered['/numbers']) == 150
    again = ros_graph.run('bag_record', '-o', str(out), '--topics', '/numbers')
    assert again.returncode == 2 and 'exists already' in again.stderr
