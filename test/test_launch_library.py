"""Launch scripts end every child they started, also when they are interrupted."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import psutil
import pytest
from std_msgs.msg import Float64MultiArray

from ts_bringup.node_harness import WORKSPACE
from ts_rosbag import BagWriter

LAUNCH = WORKSPACE / 'src' / 'ts_bringup' / 'launch'


def _long_bag(path: Path, seconds: float = 30.0) -> None:
    with BagWriter(path) as bag:
        bag.add_topic('/numbers', 'std_msgs/msg/Float64MultiArray')
        for i in range(int(seconds * 10)):
            bag.write('/numbers', 10**18 + i * 100_000_000, Float64MultiArray(data=[float(i)]))


def _descendants(pid: int) -> list[psutil.Process]:
    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
@pytest.mark.timeout(90)
def test_interrupted_launch_script_leaves_no_child(ros_graph, tmp_path, sig):
    bag = tmp_path / 'long'
    _long_bag(bag)
    script = ros_graph.start('replay', str(LAUNCH / 'replay.sh'), str(bag),
                             '--record', str(tmp_path / 'out'), '/numbers',
                             '--', '--wait-for-subscribers', '/numbers')
    deadline = time.monotonic() + 30
    children: list[psutil.Process] = []
    while time.monotonic() < deadline:
        children = _descendants(script.popen.pid)
        names = ' '.join(' '.join(c.cmdline()) for c in children if c.is_running())
        if 'bag_play' in names and 'bag_record' in names:
            break
        time.sleep(0.1)
    assert any('bag_play' in ' '.join(c.cmdline()) for c in children), script.log()
    time.sleep(2.0)
    os.kill(script.popen.pid, sig)  # the script itself, as a user's Ctrl-C or a supervisor would
    script.popen.wait(timeout=20)
    time.sleep(0.3)
    alive = [c for c in children if c.is_running() and c.status() != psutil.STATUS_ZOMBIE]
    assert not alive, [c.cmdline() for c in alive]
    # What was recorded before the interruption is a complete, readable bag.
    info = subprocess.run([str(Path(os.sys.executable).parent / 'bag_info'),
                           str(tmp_path / 'out')], capture_output=True, text=True,
                          env=ros_graph.env, check=False)
    assert info.returncode == 0, info.stderr
    assert '/numbers' in info.stdout


def test_lib_sets_loopback_and_private_domain(tmp_path):
    env = {k: v for k, v in os.environ.items()
           if k not in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE')}
    out = subprocess.run(
        ['bash', '-c', f'source {LAUNCH / "lib.sh"}; echo "$ROS_AUTOMATIC_DISCOVERY_RANGE '
                       '$ROS_DOMAIN_ID $FASTRTPS_DEFAULT_PROFILES_FILE"'],
        capture_output=True, text=True, env=env, check=True)
    rng, domain, profile = out.stdout.split()
    assert rng == 'LOCALHOST'
    assert 1 <= int(domain) <= 101
    assert Path(profile).name == 'fastdds.xml' and Path(profile).exists()
    env['ROS_DOMAIN_ID'] = '42'
    out = subprocess.run(['bash', '-c', f'source {LAUNCH / "lib.sh"}; echo $ROS_DOMAIN_ID'],
                         capture_output=True, text=True, env=env, check=True)
    assert out.stdout.strip() == '42'
