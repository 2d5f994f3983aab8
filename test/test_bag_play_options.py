"""bag_play options behave like ros2 bag play's: rate, start offset, topics, remap, loop, clock."""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest
from std_msgs.msg import Float64MultiArray, String

from ts_rosbag import BagWriter, open_bag

T0 = 1_700_000_000_000_000_000
STEP = 20_000_000  # 50 Hz


def _bag(path: Path) -> Path:
    with BagWriter(path) as bag:
        bag.add_topic('/numbers', 'std_msgs/msg/Float64MultiArray')
        bag.add_topic('/words', 'std_msgs/msg/String')
        for i in range(100):  # 2 s
            bag.write('/numbers', T0 + i * STEP, Float64MultiArray(data=[float(i)]))
            if i % 10 == 0:
                bag.write('/words', T0 + i * STEP, String(data=f'w{i}'))
    return path


def _play_into_recorder(ros_graph, tmp_path, play_args, record_topics) -> dict[str, list]:
    out = tmp_path / 'out'
    ros_graph.start('rec', 'bag_record', '-o', str(out), '--topics', *record_topics)
    ros_graph.wait_log('rec', 'recording to', timeout=20)
    result = ros_graph.run('bag_play', str(_bag(tmp_path / 'src')), *play_args,
                           '--wait-for-subscribers', record_topics[0], timeout=60)
    assert result.returncode == 0, result.stderr
    ros_graph.stop('rec')
    messages: dict[str, list] = {}
    with open_bag(out) as bag:
        for topic, t_ns, msg in bag.messages():
            messages.setdefault(topic, []).append((t_ns, msg))
    return messages


@pytest.mark.timeout(90)
def test_rate_two_halves_the_duration(ros_graph, tmp_path):
    got = _play_into_recorder(ros_graph, tmp_path, ['--rate', '2'], ['/numbers'])
    times = [t for t, _ in got['/numbers']]
    assert len(times) == 100
    assert (times[-1] - times[0]) / 1e9 == pytest.approx(99 * STEP / 1e9 / 2, abs=0.02)


@pytest.mark.timeout(90)
def test_start_offset_topics_and_remap(ros_graph, tmp_path):
    got = _play_into_recorder(
        ros_graph, tmp_path,
        ['--start-offset', '1.0', '--topics', '/numbers', '--remap', '/numbers:=/renamed'],
        ['/renamed', '/words'])
    assert '/words' not in got
    values = [m.data[0] for _, m in got['/renamed']]
    assert values == [float(i) for i in range(50, 100)]


@pytest.mark.timeout(90)
def test_loop_plays_twice_when_stopped_after_two_passes(ros_graph, tmp_path):
    out = tmp_path / 'out'
    ros_graph.start('rec', 'bag_record', '-o', str(out), '--topics', '/words')
    ros_graph.wait_log('rec', 'recording to', timeout=20)
    ros_graph.start('play', 'bag_play', str(_bag(tmp_path / 'src')), '--loop', '--rate', '4',
                    '--topics', '/words', '--wait-for-subscribers', '/words')
    ros_graph.wait_log('rec', 'subscribed to /words', timeout=20)
    import time
    time.sleep(1.6)  # about three passes of 0.5 s
    ros_graph.stop('play')
    ros_graph.stop('rec')
    with open_bag(out) as bag:
        words = [m.data for _, _, m in bag.messages()]
    assert len(words) >= 20 and words[:10] == words[10:20] == [f'w{i}' for i in range(0, 100, 10)]


@pytest.mark.timeout(90)
def test_clock_follows_bag_time(ros_graph, tmp_path):
    got = _play_into_recorder(ros_graph, tmp_path, ['--clock', '50'], ['/numbers', '/clock'])
    clock = [m.clock.sec * 10**9 + m.clock.nanosec for _, m in got['/clock']]
    assert len(clock) >= 50
    assert all(b >= a for a, b in itertools.pairwise(clock))
    assert clock[0] >= T0 and clock[-1] <= T0 + 100 * STEP + 50_000_000


def test_sqlite3_bags_play_too(ros_graph, tmp_path):
    from rosbags.rosbag2 import StoragePlugin, Writer

    from ts_rosbag.types import TYPESTORE

    path = tmp_path / 'sqlite'
    msgtype = 'std_msgs/msg/String'
    with Writer(path, version=9, storage_plugin=StoragePlugin.SQLITE3) as writer:
        conn = writer.add_connection('/words', msgtype, typestore=TYPESTORE)
        for i in range(5):
            msg = TYPESTORE.types[msgtype](data=f'w{i}')
            writer.write(conn, T0 + i * STEP, TYPESTORE.serialize_cdr(msg, msgtype))
    result = ros_graph.run('bag_play', str(path), '--max-speed')
    assert result.returncode == 0, result.stderr
    assert '/words: 5' in result.stdout


@pytest.mark.timeout(120)
def test_a_subscriber_stalled_for_two_seconds_loses_nothing(ros_graph, tmp_path):
    # 8 kB at 100 Hz: a 2 s stall outgrows the transport's buffers, and with the recorded depth
    # of 10 the writer had nothing left to send again (``--history 0``: 19 of these 500 lost,
    # and 172 of figure8's 3902 mocap frames in a 2.5 s stall; docs/robustness.md)
    import signal
    import time

    src = tmp_path / 'src'
    with BagWriter(src) as bag:
        bag.add_topic('/numbers', 'std_msgs/msg/Float64MultiArray')
        for i in range(500):  # 5 s at 100 Hz
            bag.write('/numbers', T0 + i * 10_000_000,
                      Float64MultiArray(data=[float(i)] + [0.5] * 1023))
    out = tmp_path / 'out'
    ros_graph.start('rec', 'bag_record', '-o', str(out), '--topics', '/numbers')
    ros_graph.wait_log('rec', 'recording to', timeout=20)
    ros_graph.start('play', 'bag_play', str(src), '--wait-for-subscribers', '/numbers')
    ros_graph.wait_log('rec', 'subscribed to /numbers', timeout=20)
    time.sleep(1.0)
    ros_graph.signal('rec', signal.SIGSTOP)
    time.sleep(2.0)
    ros_graph.signal('rec', signal.SIGCONT)
    assert ros_graph.wait_exit('play', timeout=60) == 0
    time.sleep(1.0)
    ros_graph.stop('rec')
    with open_bag(out) as bag:
        values = [int(m.data[0]) for _, _, m in bag.messages()]
    assert values == list(range(500)), f'recorded {len(values)} of 500'
