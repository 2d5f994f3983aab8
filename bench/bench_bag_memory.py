"""Peak resident memory of bag_play and bag_record on a 10 MB and a >= 1 GB image bag.

Both tools stream, so their peak RSS should not grow with the bag's size. bag_play replays a
30 Hz 640x480 rgb8 bag at ``--rate`` (default 3: 90 images/s, 83 MB/s) into bag_record. Each
tool runs under its own wrapper process that reads ``RUSAGE_CHILDREN.ru_maxrss``.

    .venv/bin/python bench/bench_bag_memory.py [--big-frames 1100]
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_env import ros_bench_env

# Runs the tool, forwards SIGTERM to it as SIGINT, prints the tool's peak RSS in KiB.
MAXRSS = ('import resource, signal, subprocess, sys; p = subprocess.Popen(sys.argv[1:]); '
          'signal.signal(signal.SIGTERM, lambda *a: p.send_signal(signal.SIGINT)); p.wait(); '
          'print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); sys.exit(p.returncode)')


def write_image_bag(path: Path, frames: int) -> int:
    from sensor_msgs.msg import Image

    from ts_rosbag import BagWriter

    rng = np.random.default_rng(1)
    base = rng.integers(0, 255, size=(480, 640, 3), dtype=np.uint8)
    with BagWriter(path, compression='none') as bag:
        bag.add_topic('/bench', 'sensor_msgs/msg/Image')
        for i in range(frames):
            img = Image(height=480, width=640, encoding='rgb8', step=1920,
                        data=np.roll(base, i, axis=0).tobytes())
            bag.write('/bench', 10**18 + i * 33_333_333, img)
    return sum(f.stat().st_size for f in path.iterdir())


def measured(cmd: list[str], env: dict) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, '-c', MAXRSS, *cmd], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)


def peak_kib(proc: subprocess.Popen) -> int:
    out, err = proc.communicate(timeout=900)
    lines = [line for line in out.splitlines() if line.strip().isdigit()]
    if not lines:
        raise RuntimeError(err)
    return int(lines[-1])


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument('--big-frames', type=int, default=1100)
    parser.add_argument('--rate', type=float, default=3.0,
                        help='playback rate (the bag is 30 Hz): 3.0 streams 90 images/s')
    args = parser.parse_args()
    bin_dir = Path(sys.executable).parent
    rows = []
    with tempfile.TemporaryDirectory(dir='/tmp') as tmp:
        for label, frames in (('10 MB', 11), ('500 MB', args.big_frames // 2),
                              ('1 GB', args.big_frames)):
            bag = Path(tmp) / f'bag_{frames}'
            size = write_image_bag(bag, frames)
            env = ros_bench_env()
            out = Path(tmp) / f'rec_{frames}'
            rec = measured([str(bin_dir / 'bag_record'), '-o', str(out), '--topics', '/bench',
                            '--compression', 'none', '--max-duration', '600'], env)
            time.sleep(2.0)
            t0 = time.monotonic()
            play = measured([str(bin_dir / 'bag_play'), str(bag), '--rate', str(args.rate),
                             '--wait-for-subscribers', '/bench'], env)
            play_kib = peak_kib(play)
            wall = time.monotonic() - t0
            time.sleep(1.0)
            rec.terminate()
            rec_kib = peak_kib(rec)
            recorded = sum(f.stat().st_size for f in out.iterdir())
            rows.append((label, size, play_kib, rec_kib, recorded, wall))
            shutil.rmtree(bag)
            shutil.rmtree(out)
    print('| bag | bag size (MB) | bag_play peak RSS (MB) | bag_record peak RSS (MB) '
          '| recorded (MB) | play wall (s) |')
    print('|---|---|---|---|---|---|')
    for label, size, play_kib, rec_kib, recorded, wall in rows:
        print(f'| {label} | {size / 1e6:.0f} | {play_kib / 1024:.0f} | {rec_kib / 1024:.0f} '
              f'| {recorded / 1e6:.0f} | {wall:.1f} |')
    small, big = rows[0], rows[-1]
    print(f'recorded / played bytes: 10 MB bag {small[4] / small[1]:.3f}, '
          f'1 GB bag {big[4] / big[1]:.3f}')
    print(f'RSS ratio 1 GB / 10 MB: bag_play {big[2] / small[2]:.2f}, '
          f'bag_record {big[3] / small[3]:.2f}')


if __name__ == '__main__':
    main()
