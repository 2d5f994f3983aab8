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


def _cmdline(process: psutil.Process) -> str:
    try:
        return ' '.join(process.cmdline())
    except psutil.Error:
        return ''


def _running(process: psutil.Process) -> bool:
    try:
        return process.is_running() and process.status() != psutil.STATUS_ZOMBIE
    except psutil.Error:
        return False


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
@pytest.mark.timeout(90)
def test_interrupted_launch_script_leaves_no_child(ros_graph, tmp_path, sig):
    bag = tmp_path / 'long'
    _long_bag(bag)
    launch_logs = tmp_path / 'launch_logs'
    script = ros_graph.start('replay', str(LAUNCH / 'replay.sh'), str(bag),
                             '--record', str(tmp_path / 'out'), '/numbers',
                             '--', '--wait-for-subscribers', '/numbers',
                             extra_env={'TS_LOG_DIR': str(launch_logs)})
    recorder_log = launch_logs / 'recorder.log'
    deadline = time.monotonic() + 40
    while time.monotonic() < deadline:
        if recorder_log.exists() and 'subscribed to /numbers' in recorder_log.read_text():
            break
        time.sleep(0.1)
    else:
        pytest.fail(f'recorder never subscribed:\n{script.log()}')
    time.sleep(1.0)  # the player is now publishing
    children = _descendants(script.popen.pid)
    commands = ' '.join(_cmdline(c) for c in children)
    assert 'bag_play' in commands and 'bag_record' in commands, commands
    os.kill(script.popen.pid, sig)  # the script itself, as a user's Ctrl-C or a supervisor would
    script.popen.wait(timeout=20)
    time.sleep(0.3)
    alive = [c for c in children if _running(c)]
    assert not alive, [_cmdline(c) for c in alive]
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
