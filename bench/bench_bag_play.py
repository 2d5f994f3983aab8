"""bag_play throughput between two processes, against a plain rclpy publisher in the same run.

For small messages (Float64MultiArray of 100 doubles) and 640x480 rgb8 images, a bag is played
with ``bag_play --max-speed`` (reliable QoS, acknowledgement every ``--ack-window`` messages) into
a separate subscriber process that counts what it receives. The baseline is a minimal rclpy
publisher process sending the same serialized messages with the same acknowledgement scheme.
Prints a Markdown table; nothing is asserted.

    .venv/bin/python bench/bench_bag_play.py [--small N] [--images N]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_env import ros_bench_env

SUBSCRIBER = r'''
import json, sys, time
import rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy, HistoryPolicy
from ts_rosbag import message_class
topic, msgtype, expected, timeout = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
rclpy.init()
node = rclpy.create_node('bench_subscriber')
stamps = []
def on_msg(data):
    stamps.append(time.monotonic())
qos = QoSProfile(depth=1000, history=HistoryPolicy.KEEP_LAST,
                 reliability=ReliabilityPolicy.RELIABLE)
node.create_subscription(message_class(msgtype), topic, on_msg, qos, raw=True)
from rclpy.executors import SingleThreadedExecutor
executor = SingleThreadedExecutor()
executor.add_node(node)
print('ready', flush=True)
deadline = time.monotonic() + timeout
while len(stamps) < expected and time.monotonic() < deadline:
    executor.spin_once(timeout_sec=0.1)
span = stamps[-1] - stamps[0] if len(stamps) > 1 else 0.0
print(json.dumps({'received': len(stamps), 'span_s': span}), flush=True)
'''

BASELINE = r'''
import sys, time
import rclpy
from rclpy.duration import Duration
from rclpy.qos import QoSProfile, ReliabilityPolicy
from ts_rosbag import open_bag, message_class
bag_path, topic, window = sys.argv[1], sys.argv[2], int(sys.argv[3])
with open_bag(bag_path) as bag:
    payloads = [bytes(d) for _, _, d, _ in bag.raw_messages([topic])]
    msgtype = bag.topics[topic].msgtype
rclpy.init()
node = rclpy.create_node('bench_baseline')
pub = node.create_publisher(message_class(msgtype), topic,
                            QoSProfile(depth=2 * window, reliability=ReliabilityPolicy.RELIABLE))
while node.count_subscribers(topic) < 1:
    time.sleep(0.05)
time.sleep(0.3)
for i, data in enumerate(payloads, 1):
    pub.publish(data)
    if i % window == 0:
        pub.wait_for_all_acked(Duration(seconds=5.0))
pub.wait_for_all_acked(Duration(seconds=5.0))
'''


def write_bag(path: Path, kind: str, count: int) -> str:
    from sensor_msgs.msg import Image
    from std_msgs.msg import Float64MultiArray

    from ts_rosbag import BagWriter

    rng = np.random.default_rng(0)
    with BagWriter(path, compression='none') as bag:
        if kind == 'small':
            bag.add_topic('/bench', 'std_msgs/msg/Float64MultiArray')
            for i in range(count):
                bag.write('/bench', 10**18 + i * 1_000_000,
                          Float64MultiArray(data=rng.normal(size=100).tolist()))
            return 'std_msgs/msg/Float64MultiArray'
        bag.add_topic('/bench', 'sensor_msgs/msg/Image')
        frame = rng.integers(0, 255, size=(480, 640, 3), dtype=np.uint8)
        for i in range(count):
            img = Image(height=480, width=640, encoding='rgb8', step=1920,
                        data=np.roll(frame, i, axis=1).tobytes())
            bag.write('/bench', 10**18 + i * 33_000_000, img)
        return 'sensor_msgs/msg/Image'


def run_case(bag: Path, msgtype: str, count: int, publisher: list[str], env: dict) -> dict:
    sub = subprocess.Popen([sys.executable, '-c', SUBSCRIBER, '/bench', msgtype, str(count), '120'],
                           stdout=subprocess.PIPE, text=True, env=env)
    assert sub.stdout is not None
    sub.stdout.readline()  # ready
    t0 = time.monotonic()
    pub = subprocess.run(publisher, capture_output=True, text=True, env=env, check=False)
    wall = time.monotonic() - t0
    result = json.loads(sub.stdout.readline())
    sub.wait(timeout=30)
    if pub.returncode != 0:
        raise RuntimeError(pub.stderr)
    span = result['span_s']
    return {'received': result['received'], 'sent': count,
            'rate': (result['received'] - 1) / span if span > 0 else float('nan'),
            'wall_s': wall}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument('--small', type=int, default=20000)
    parser.add_argument('--images', type=int, default=600)
    parser.add_argument('--window', type=int, default=20)
    args = parser.parse_args()
    bin_dir = Path(sys.executable).parent
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for kind, count in (('small', args.small), ('image', args.images)):
            bag = Path(tmp) / kind
            msgtype = write_bag(bag, kind, count)
            for name, cmd in (
                ('bag_play --max-speed', [str(bin_dir / 'bag_play'), str(bag), '--max-speed',
                                          '--ack-window', str(args.window),
                                          '--wait-for-subscribers', '/bench']),
                ('rclpy publisher (baseline)', [sys.executable, '-c', BASELINE, str(bag), '/bench',
                                                str(args.window)]),
            ):
                env = ros_bench_env()
                r = run_case(bag, msgtype, count, cmd, env)
                rows.append((kind, name, r))
    print('| messages | publisher | sent | received | lost | received msg/s |')
    print('|---|---|---|---|---|---|')
    for kind, name, r in rows:
        print(f"| {kind} | {name} | {r['sent']} | {r['received']} | {r['sent'] - r['received']} "
              f"| {r['rate']:.0f} |")
    for kind in ('small', 'image'):
        play = next(r for k, n, r in rows if k == kind and n.startswith('bag_play'))
        base = next(r for k, n, r in rows if k == kind and n.startswith('rclpy'))
        print(f'{kind}: bag_play / baseline rate = {play["rate"] / base["rate"]:.2f}')


if __name__ == '__main__':
    os.environ.setdefault('PYTHONUNBUFFERED', '1')
    main()
