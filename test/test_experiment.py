"""The main job end to end, and how it copes with bad bags and interruptions."""

from __future__ import annotations

import json
import os
import shutil
import signal
import time
from pathlib import Path

import pytest
import yaml

from ts_bringup.node_harness import WORKSPACE

EXPERIMENT = WORKSPACE / 'src' / 'ts_bringup' / 'launch' / 'experiment.sh'
BAGS = WORKSPACE / 'bags'


def _runs(results: Path) -> list[Path]:
    return sorted(p for p in results.iterdir() if p.is_dir())


def _expected_names(scenario: Path) -> list[str]:
    spec = yaml.safe_load(scenario.read_text())
    return [f'{e["kind"]}[{",".join(e["objects"])}]' for e in spec['expected_task_spaces']]


@pytest.mark.timeout(240)
def test_leapfrog_end_to_end(ros_graph, tmp_path):
    results = tmp_path / 'results'
    run = ros_graph.run(str(EXPERIMENT), str(BAGS / 'leapfrog'), '--results', str(results),
                        '--placements', '5', timeout=220)
    assert run.returncode == 0, run.stdout + run.stderr
    (folder,) = _runs(results)
    assert not folder.name.endswith('.partial') and not (folder / 'PARTIAL').exists()
    summary = json.loads((folder / 'summary.json').read_text())
    # what the live graph did, for a failure that only a loaded machine shows (once in CI,
    # 2026-12-22: A.3[salient] selected besides A.5, demonstration 0's salient object green;
    # lost head states give exactly that, docs/robustness.md "Lost head states")
    logs = folder / 'logs'
    seen = ' | '.join(
        [line.split(']: ', 1)[-1] for line in (logs / 'pool.log').read_text().splitlines()
         if 'closed:' in line or 'rejected' in line]
        + [line.split(']: ', 1)[-1] for line in (logs / 'tracker.log').read_text().splitlines()
           if '[WARN' in line and 'matches nothing' not in line][-5:]
        + [f'scores {summary.get("scores")}', f'offline {summary.get("offline_check")}'])
    assert summary['selected'] == _expected_names(BAGS / 'leapfrog' / 'scenario.yaml'), seen
    assert summary['status'] == 'complete', summary['problems']
    assert summary['wall_s'] > 0
    assert summary['offline_check']['same_selection'], seen
    assert summary['reproduction']['endpoint_error_m']['median'] < 0.01
    assert summary['reproduction']['joint_limit_violations'] == 0
    assert (folder / 'bag' / 'metadata.yaml').exists()
    report = (folder / 'report.md').read_text()
    for figure in ('fig2_demonstrations.png', 'fig3_task_spaces.png', 'blending.png',
                   'reproduction.png'):
        assert (folder / 'figures' / figure).stat().st_size > 10_000
        assert f'figures/{figure}' in report
    assert 'selected:' in run.stdout and 'A.5[salient,other]' in run.stdout


def _one_line_failure(run, results: Path, needle: str) -> dict:
    assert run.returncode == 2, run.stdout + run.stderr
    lines = [line for line in run.stderr.splitlines() if line.startswith('experiment:')]
    assert lines and needle in lines[0], run.stderr
    assert 'Traceback' not in run.stderr
    (folder,) = _runs(results)
    summary = json.loads((folder / 'summary.json').read_text())
    assert summary['status'] == 'incomplete' and summary['problems']
    assert 'could not be done' in (folder / 'report.md').read_text()
    return summary


def test_truncated_bag(ros_graph, tmp_path):
    bag = tmp_path / 'leapfrog'
    shutil.copytree(BAGS / 'leapfrog', bag)
    mcap = next(bag.glob('*.mcap'))
    mcap.write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 3])
    results = tmp_path / 'results'
    run = ros_graph.run(str(EXPERIMENT), str(bag), '--results', str(results), timeout=60)
    _one_line_failure(run, results, str(bag))


def test_bag_without_images(ros_graph, tmp_path):
    from std_msgs.msg import Int32

    from ts_rosbag import BagWriter

    bag = tmp_path / 'indices_only'
    with BagWriter(bag) as writer:
        writer.add_topic('/demonstration/index', 'std_msgs/msg/Int32', 'latched')
        for i, value in enumerate([0, -1, 1, -1]):
            writer.write('/demonstration/index', 10**18 + i * 10**9, Int32(data=value))
    results = tmp_path / 'results'
    run = ros_graph.run(str(EXPERIMENT), str(bag), '--results', str(results), timeout=60)
    _one_line_failure(run, results, 'nothing to learn from')


def test_missing_bag_and_bad_option(ros_graph, tmp_path):
    run = ros_graph.run(str(EXPERIMENT), str(tmp_path / 'nope'), '--results', str(tmp_path / 'r'))
    assert run.returncode == 2 and 'does not exist' in run.stderr
    run = ros_graph.run(str(EXPERIMENT), '--frobnicate')
    assert run.returncode == 2 and 'unknown option --frobnicate' in run.stderr


@pytest.mark.timeout(200)
def test_unknown_object_colours(ros_graph, tmp_path):
    spec = yaml.safe_load((WORKSPACE / 'src/ts_sim/scenarios/leapfrog.yaml').read_text())
    renamed = {'red': 'magenta', 'green': 'cyan'}
    text = (WORKSPACE / 'src/ts_sim/scenarios/leapfrog.yaml').read_text()
    for old, new in renamed.items():
        text = text.replace(old, new)
    assert set(yaml.safe_load(text)['objects']) == set(renamed.values()), spec['objects']
    scenario = tmp_path / 'purple.yaml'
    scenario.write_text(text)
    (tmp_path / 'bags').mkdir()
    made = ros_graph.run('make_bags', '--out', str(tmp_path / 'bags'), '--scenario',
                         str(scenario), '--demos', '2', '--rate', '10', timeout=120)
    assert made.returncode == 0, made.stderr
    (bag,) = [p for p in (tmp_path / 'bags').iterdir() if p.is_dir()]
    results = tmp_path / 'results'
    run = ros_graph.run(str(EXPERIMENT), str(bag), '--results', str(results),
                        '--placements', '0', timeout=150)
    assert run.returncode == 0, run.stdout + run.stderr
    (folder,) = _runs(results)
    summary = json.loads((folder / 'summary.json').read_text())
    assert summary['status'] == 'incomplete'
    assert any('no object of the bag was tracked' in p for p in summary['problems'])
    assert 'not done:' in run.stdout


@pytest.mark.timeout(150)
def test_interrupted_run_leaves_a_marked_partial_folder(ros_graph, tmp_path):
    results = tmp_path / 'results'
    earlier = results / 'leapfrog-earlier'
    earlier.mkdir(parents=True)
    (earlier / 'summary.json').write_text('{"selected": []}')
    run = ros_graph.start('experiment', str(EXPERIMENT), str(BAGS / 'leapfrog'), '--results',
                          str(results))
    ros_graph.wait_log('experiment', 'replaying', timeout=90)
    time.sleep(2.0)
    os.kill(run.popen.pid, signal.SIGINT)
    assert run.popen.wait(timeout=30) != 0
    partial = [p for p in _runs(results) if p.name.endswith('.partial')]
    assert len(partial) == 1 and (partial[0] / 'PARTIAL').exists()
    assert (earlier / 'summary.json').read_text() == '{"selected": []}'
    import psutil

    leftovers = [p for p in psutil.process_iter(['cmdline'])
                 if str(partial[0]) in ' '.join(p.info['cmdline'] or [])]
    assert not leftovers, [p.info['cmdline'] for p in leftovers]
