"""Mocap bags through the selector (paper V-C): ``ts_select`` on ``bags/figure8`` keeps the
moving right hand's space and, by the kinetic criterion, the left hand's held position; the live
graph (bag_play -> human_model -> pool, selector) selects the same."""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from ts_bringup.node_harness import latched_messages
from ts_selector.conversions import difference_from_offline
from ts_selector.offline import inputs_from_bags, select_from_bags
from ts_selector.selection import default_criteria, select

BAG = Path(__file__).resolve().parents[1] / 'bags' / 'figure8'
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
# ts_sim.mocap_teacher: the left arm's still phases within each 19 s demonstration (s from start)
PHASE_I = (0.0, 4.0)
PHASES_II_IV = ((5.0, 9.0), (10.0, 14.0), (15.0, 19.0))


@pytest.fixture(scope='module')
def offline():
    demos, traces = inputs_from_bags([BAG])
    pool, result = select_from_bags([BAG])
    return demos, traces, pool, result


def _spaces(result) -> dict:
    return {s.name: s for s in result.spaces}


def test_figure8_offline_selects_right_hand_motion_and_left_hand_hold(offline) -> None:
    demos, traces, pool, result = offline
    assert sorted(pool.objects) == ['left_hand', 'right_hand']
    assert all(d.salient is None for d in demos) and sorted(traces) == [0, 1]
    assert result.criteria == ['variance', 'attention', 'kinetic']
    spaces = _spaces(result)
    # the right hand draws the 8 all the time: the kinetic criterion has no opinion on it
    right = [n for n in result.selected if n.endswith('[right_hand]')]
    assert 'A.3[right_hand]' in right
    assert all(math.isnan(spaces[n].scores['kinetic']) for n in spaces if 'left' not in n)
    # the left arm is held still, mostly in effortful postures (II-IV): important
    left_position = [n for n in result.selected if n in ('A.1[left_hand]', 'A.3[left_hand]')]
    assert len(left_position) == 1
    kinetic = spaces[left_position[0]].scores['kinetic']
    assert kinetic > 0.9
    assert spaces[left_position[0]].scores['variance'] < 0.6  # variance alone would drop it
    # without the kinetic criterion the left hand's position is not kept
    plain = select(pool, default_criteria())
    assert not {'A.1[left_hand]', 'A.3[left_hand]'} & set(plain.selected)
    assert 'A.3[right_hand]' in plain.selected


def test_figure8_kinetic_phases(offline) -> None:
    # phase I (resting at the side) is comfortable, phases II-IV are effortful (Fig. 5)
    from ts_human_model.kinetic_criterion import KineticCriterion

    _, traces, _, _ = offline
    crit = KineticCriterion(traces)
    for trace in traces.values():
        t = trace.times - trace.times[0]

        def still_cost(lo: float, hi: float, trace=trace, t=t) -> float:
            window = (t >= lo + 0.5) & (t <= hi - 0.5) & trace.static['left']
            assert window.sum() > 100
            return float(np.mean(trace.combined['left'][window]))

        assert crit.importance(still_cost(*PHASE_I)) < 0.5
        for phase in PHASES_II_IV:
            assert crit.importance(still_cost(*phase)) > 0.5


def _latest(env: dict[str, str], timeout: float = 20.0) -> tuple[DiagnosticArray, String]:
    got = latched_messages(env, {'scores': ('/task_space_selector/scores', DiagnosticArray),
                                 'selection': ('/task_space_selector/selection', String)},
                           timeout)
    return got['scores'], got['selection']  # type: ignore[return-value]


def _start_mocap_graph(ros_graph) -> dict:
    """``ts_select``'s result on the bag, then human model, pool and selector up and connected."""
    offline = json.loads(ros_graph.run('ts_select', str(BAG), '--json', check=True,
                                       timeout=120.0).stdout)
    ros_graph.start('human_model', 'human_model')
    # on a machine slower than real time the human model's hands lag the bag by seconds; the
    # pool's grace counts from the latest late frame, so live and offline see the same frames
    ros_graph.start('pool', 'pool')
    ros_graph.start('selector', 'selector')
    for name in ('human_model', 'pool', 'selector'):
        ros_graph.wait_log(name, 'ready', timeout=60.0)
    # bag_play waits for its own subscribers only: let the hands and costs connections form too
    for topic in ('/human_model/hands', '/human_model/costs'):
        ros_graph.run('ts_graph_wait', '--topic', topic, '--timeout', '30', check=True,
                      timeout=40.0)
    time.sleep(3.0)
    return offline


def _wait_final_selection(ros_graph, name: str, timeout: float = 60.0) -> None:
    """Wait until selector ``name`` has the last demonstration's cost trace and selected after it:
    the human model sends a trace seconds after its demonstration closes (3.5 s on a loaded
    2-core machine), and that trace re-runs the selection."""
    ros_graph.wait_log(name, 'demonstration 1: cost trace', timeout=timeout)
    deadline = time.monotonic() + 10.0
    while time.monotonic() < deadline:
        log = ros_graph.processes[name].log()
        if 'selected [' in log.split('demonstration 1: cost trace', 1)[1]:
            return
        time.sleep(0.05)
    raise AssertionError(f'{name} did not select after the last cost trace:\n{log}')


@pytest.mark.flaky(reruns=1)  # one rerun after a machine stall: docs/robustness.md
@pytest.mark.timeout(240)
def test_figure8_live_equals_offline(ros_graph) -> None:
    offline = _start_mocap_graph(ros_graph)
    play = ros_graph.run('bag_play', str(BAG), '--wait-for-subscribers', '/mocap/markers',
                         '/demonstration/boundary', timeout=120.0)
    assert play.returncode == 0, play.stderr
    _wait_final_selection(ros_graph, 'selector')
    scores_msg, selection_msg = _latest(ros_graph.env)
    # the bag's stamped /demonstration/boundary: hands and costs are cut by their stamps, so
    # the same frames as offline, whatever the arrival order
    worst = difference_from_offline(scores_msg, selection_msg, offline)
    print(f'figure8 live vs offline: worst relative score difference {worst:.3g}')
    # measured 8.7e-10 (the costs travel as 6 significant digits)
    assert worst <= 1e-6, worst


@pytest.mark.flaky(reruns=1)  # one rerun after a machine stall: docs/robustness.md
@pytest.mark.timeout(300)
def test_figure8_selector_killed_and_restarted_mid_replay(ros_graph) -> None:
    # the restarted selector gets the pool from its latched topics and the cost traces of both
    # demonstrations from the human model's transient-local history
    import signal

    offline = _start_mocap_graph(ros_graph)
    play = ros_graph.start('play', 'bag_play', str(BAG), '--wait-for-subscribers',
                           '/mocap/markers', '/demonstration/boundary')
    ros_graph.wait_log('pool', 'demonstration 0 closed', timeout=60.0)
    time.sleep(3.0)  # inside demonstration 1
    assert play.alive()
    ros_graph.signal('selector', signal.SIGKILL)
    assert ros_graph.wait_exit('selector', timeout=5) == -signal.SIGKILL
    ros_graph.start('selector_restarted', 'selector')
    ros_graph.wait_log('selector_restarted', 'selector ready', timeout=60.0)
    assert ros_graph.wait_exit('play', timeout=90) == 0, play.log()
    _wait_final_selection(ros_graph, 'selector_restarted')
    scores_msg, selection_msg = _latest(ros_graph.env)
    logs = '\n'.join(ros_graph.processes[n].log() for n in ('pool', 'selector_restarted'))
    worst = difference_from_offline(scores_msg, selection_msg, offline)
    print(f'figure8 selector restarted: worst relative score difference {worst:.3g}')
    assert worst <= 1e-6, (worst, logs)
