"""ts_reproduce on a bag of simulated teacher tracks: JSON fields, generalisation, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ts_selector.track_bags import write_track_bag
from ts_sim.scenario import load_scenario
from ts_sim.teacher import generate_demonstrations


@pytest.fixture(scope='module')
def leapfrog_bag(tmp_path_factory) -> Path:
    demos = generate_demonstrations(load_scenario('leapfrog'), np.random.default_rng(21),
                                    noise_m=0.002)
    return write_track_bag(tmp_path_factory.mktemp('rep') / 'leapfrog_tracks', demos)


def test_reproduce_json(ros_graph, leapfrog_bag: Path) -> None:
    out = ros_graph.run('ts_reproduce', str(leapfrog_bag), '--placements', '3', '--json',
                        check=True, timeout=240.0)
    rep = json.loads(out.stdout)
    assert rep['selected'] == ['A.5[salient,other]']
    assert rep['robot'] == 'talos'
    assert rep['placements'] == 3
    assert rep['joint_limit_violations'] == 0
    for key in ('endpoint_error_m', 'baseline_endpoint_error_m'):
        assert set(rep[key]) >= {'median', 'p95', 'max'}
    assert rep['endpoint_error_m']['max'] <= 0.01
    assert rep['baseline_endpoint_error_m']['median'] > 0.05


@pytest.mark.parametrize('args, message', [
    (['/nonexistent/bag'], 'does not exist'),
    (['BAG', '--placements', '0'], '--placements must be >= 1'),
    (['BAG', '--urdf', '/nonexistent.urdf', '--placements', '1'], 'does not exist'),
])
def test_bad_input_is_one_line(ros_graph, leapfrog_bag: Path, args, message) -> None:
    args = [str(leapfrog_bag) if a == 'BAG' else a for a in args]
    out = ros_graph.run('ts_reproduce', *args, timeout=240.0)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], out.stderr
    assert 'Traceback' not in out.stderr
