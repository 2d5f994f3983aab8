"""Kill -9 the selector, and separately the pool, in the middle of a replay and restart it: the
final selection and scores equal ``ts_select --json`` on the same bag (relative difference
<= 1e-6).

The replayed bag holds ``/tracker/objects`` (written from the simulated teacher, with the
tracker's transient-local history QoS), so the tracker is not in the loop. The selector recovers
from the latched pool topics alone; the pool from its restart state (``state_dir``) and the
publishers' histories (object frames, stamped boundaries), killed between two demonstrations
and inside one.
"""

from __future__ import annotations

import json
import signal
import time
from pathlib import Path

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from ts_bringup.node_harness import latched_messages
from ts_selector.conversions import difference_from_offline
from ts_selector.track_bags import write_track_bag
from ts_sim.scenario import load_scenario
from ts_sim.teacher import generate_demonstrations

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
N_DEMOS = 4


def latest_selection(env: dict[str, str], timeout: float = 20.0) -> tuple[DiagnosticArray,
                                                                           String]:
    """The latched scores and selection as a late joiner gets them."""
    got = latched_messages(env, {'scores': ('/task_space_selector/scores', DiagnosticArray),
                                 'selection': ('/task_space_selector/selection', String)},
                           timeout)
    return got['scores'], got['selection']  # type: ignore[return-value]


@pytest.fixture(scope='module')
def track_bag(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    """A leapfrog track bag with 14 s pauses between demonstrations, and its offline result."""
    demos = generate_demonstrations(load_scenario('leapfrog'), np.random.default_rng(33),
                                    N_DEMOS, noise_m=0.002)
    bag = write_track_bag(tmp_path_factory.mktemp('restart') / 'leapfrog_tracks', demos,
                          pause_s=14.0)
    from ts_bringup.node_harness import RosGraph

    graph = RosGraph(log_dir=tmp_path_factory.mktemp('offline'))
    offline = json.loads(graph.run('ts_select', str(bag), '--json', check=True).stdout)
    assert offline['selected'] == ['A.5[salient,other]'], offline['selected']
    return bag, offline


def _play(ros_graph, bag: Path, rate: str) -> None:
    ros_graph.start('play', 'bag_play', str(bag), '--rate', rate, '--wait-for-subscribers',
                    '/tracker/objects', '/demonstration/index')


@pytest.mark.flaky(reruns=1)  # one rerun after a machine stall: docs/robustness.md
@pytest.mark.timeout(120)
def test_selector_killed_and_restarted_mid_replay(ros_graph, track_bag) -> None:
    bag, offline = track_bag
    ros_graph.start('pool', 'pool')
    ros_graph.start('selector', 'selector')
    ros_graph.wait_log('pool', 'pool ready')
    ros_graph.wait_log('selector', 'selector ready')
    _play(ros_graph, bag, '2')
    ros_graph.wait_log('selector', 'from 2 demonstrations', timeout=60)
    ros_graph.signal('selector', signal.SIGKILL)
    assert ros_graph.wait_exit('selector', timeout=5) == -signal.SIGKILL
    ros_graph.start('selector_restarted', 'selector')
    ros_graph.wait_log('selector_restarted', 'selector ready')
    # the latched pool gives the restarted selector what it missed at once
    ros_graph.wait_log('selector_restarted', 'from 2 demonstrations', timeout=15)
    assert ros_graph.wait_exit('play', timeout=60) == 0
    ros_graph.wait_log('selector_restarted', f'from {N_DEMOS} demonstrations', timeout=30)
    worst = difference_from_offline(*latest_selection(ros_graph.env), offline)
    print(f'selector restarted: worst relative score difference {worst:.3g}')
    assert worst <= 1e-6


@pytest.mark.flaky(reruns=1)  # one rerun after a machine stall: docs/robustness.md
@pytest.mark.timeout(120)
def test_pool_killed_and_restarted_mid_replay_recovers_from_its_state(
        ros_graph, track_bag, tmp_path: Path) -> None:
    bag, offline = track_bag
    state = tmp_path / 'pool_state'
    pool_args = ('--ros-args', '-p', f'state_dir:={state}')
    ros_graph.start('pool', 'pool', *pool_args)
    ros_graph.start('selector', 'selector')
    ros_graph.wait_log('pool', 'reloaded 0 demonstrations')
    ros_graph.wait_log('selector', 'selector ready')
    _play(ros_graph, bag, '2')
    # demonstration 1 is on disk once the pool is published with it
    ros_graph.wait_log('pool', 'pool published: 2 demonstrations', timeout=60)
    t_kill = time.monotonic()
    ros_graph.signal('pool', signal.SIGKILL)  # in the (7 s at rate 2) pause after demonstration 1
    assert ros_graph.wait_exit('pool', timeout=5) == -signal.SIGKILL
    ros_graph.start('pool_restarted', 'pool', *pool_args)
    ros_graph.wait_log('pool_restarted', 'reloaded 2 demonstrations', timeout=15)
    ros_graph.wait_log('pool_restarted', 'pool published: 2 demonstrations')
    print(f'pool restarted and re-published in {time.monotonic() - t_kill:.2f} s')
    assert ros_graph.wait_exit('play', timeout=60) == 0
    ros_graph.wait_log('selector', f'from {N_DEMOS} demonstrations', timeout=30)
    assert sorted(p.name.split('_', 1)[1] for p in state.iterdir()) == [
        f'demonstration_{i}' for i in range(N_DEMOS)]
    worst = difference_from_offline(*latest_selection(ros_graph.env), offline)
    print(f'pool restarted: worst relative score difference {worst:.3g}')
    assert worst <= 1e-6


@pytest.mark.flaky(reruns=1)  # one rerun after a machine stall: docs/robustness.md
@pytest.mark.timeout(120)
def test_pool_killed_inside_a_demonstration_recovers_from_the_history(
        ros_graph, tmp_path: Path) -> None:
    """Killed while a demonstration runs: the frames it missed come from the publisher's history
    (``/tracker/objects`` is transient local with a history, as the tracker offers it), the
    boundaries from their latched history, the closed demonstrations from the restart state."""
    demos = generate_demonstrations(load_scenario('leapfrog'), np.random.default_rng(35),
                                    N_DEMOS, noise_m=0.002)
    bag = write_track_bag(tmp_path / 'leapfrog_tracks', demos, pause_s=1.0)
    offline = json.loads(ros_graph.run('ts_select', str(bag), '--json', check=True).stdout)
    state = tmp_path / 'pool_state'
    pool_args = ('--ros-args', '-p', f'state_dir:={state}')
    ros_graph.start('pool', 'pool', *pool_args)
    ros_graph.start('selector', 'selector')
    ros_graph.wait_log('pool', 'reloaded 0 demonstrations')
    ros_graph.wait_log('selector', 'selector ready')
    _play(ros_graph, bag, '1')
    # demonstration 1 is handed out 1 s (boundary_grace_s) after its end, when demonstration 2
    # starts (1 s pauses); 0.8 s later it runs (about 3 s long)
    ros_graph.wait_log('pool', 'pool published: 2 demonstrations', timeout=60)
    time.sleep(0.8)
    ros_graph.signal('pool', signal.SIGKILL)
    assert ros_graph.wait_exit('pool', timeout=5) == -signal.SIGKILL
    ros_graph.start('pool_restarted', 'pool', *pool_args)
    ros_graph.wait_log('pool_restarted', 'reloaded 2 demonstrations', timeout=15)
    assert ros_graph.wait_exit('play', timeout=60) == 0
    ros_graph.wait_log('selector', f'from {N_DEMOS} demonstrations', timeout=30)
    log = ros_graph.processes['pool_restarted'].log()
    assert 'rejected' not in log, log
    worst = difference_from_offline(*latest_selection(ros_graph.env), offline)
    print(f'pool killed inside a demonstration: worst relative score difference {worst:.3g}')
    assert worst <= 1e-6


@pytest.mark.flaky(reruns=1)  # one rerun after a machine stall: docs/robustness.md
@pytest.mark.timeout(120)
def test_pool_restarted_without_state_loses_the_earlier_demonstrations(
        ros_graph, track_bag) -> None:
    """The control: without ``state_dir`` the restarted pool only has what came after (it reads
    no publisher history then: the salient object of past demonstrations is not stamped)."""
    bag, _ = track_bag
    ros_graph.start('pool', 'pool')
    ros_graph.wait_log('pool', 'pool ready')
    _play(ros_graph, bag, '2')
    ros_graph.wait_log('pool', 'demonstration 1 closed', timeout=60)
    ros_graph.signal('pool', signal.SIGKILL)
    ros_graph.wait_exit('pool', timeout=5)
    ros_graph.start('pool_restarted', 'pool')
    ros_graph.wait_log('pool_restarted', 'pool ready')
    ros_graph.wait_log('pool_restarted', 'demonstration 2 closed', timeout=30)
    ros_graph.wait_log('pool_restarted', 'pool published: ', timeout=10)
    log = ros_graph.processes['pool_restarted'].log()
    assert 'pool published: 1 demonstrations' in log, log
