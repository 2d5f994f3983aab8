"""Node process start-up: spawn -> rclpy imported -> init + node -> first publish.

Compared in the same run with a bare ``python -c pass`` process (the interpreter's own floor).

    .venv/bin/python bench/bench_node_startup.py [--runs 10]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_env import ros_bench_env

CHILD = r'''
import json, sys, time
t_spawn = float(sys.argv[1])
import rclpy
from std_msgs.msg import String
t_import = time.time()
rclpy.init()
node = rclpy.create_node('startup_probe')
pub = node.create_publisher(String, '/startup_probe', 10)
t_init = time.time()
pub.publish(String(data='up'))
t_pub = time.time()
print(json.dumps({'import': t_import - t_spawn, 'init': t_init - t_import,
                  'first_publish': t_pub - t_spawn}))
node.destroy_node(); rclpy.try_shutdown()
'''


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument('--runs', type=int, default=10)
    args = parser.parse_args()
    env = ros_bench_env()
    samples = []
    bare = []
    for _ in range(args.runs):
        t0 = time.time()
        out = subprocess.run([sys.executable, '-c', CHILD, repr(t0)], capture_output=True,
                             text=True, env=env, check=True)
        samples.append(json.loads(out.stdout.strip().splitlines()[-1]))
        t1 = time.monotonic()
        subprocess.run([sys.executable, '-c', 'pass'], env=env, check=True)
        bare.append(time.monotonic() - t1)
    med = {k: statistics.median(s[k] for s in samples) * 1000 for k in samples[0]}
    bare_ms = statistics.median(bare) * 1000
    print('| step | median ms |')
    print('|---|---|')
    print(f"| spawn -> rclpy + std_msgs imported | {med['import']:.0f} |")
    print(f"| rclpy.init + node + publisher | {med['init']:.0f} |")
    print(f"| spawn -> first publish | {med['first_publish']:.0f} |")
    print(f'| bare `python -c pass` (same run) | {bare_ms:.0f} |')
    print(f"ratio first publish / bare interpreter: {med['first_publish'] / bare_ms:.1f}")


if __name__ == '__main__':
    main()
