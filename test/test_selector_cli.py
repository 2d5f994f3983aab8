"""ts_select on bags of object tracks: table, JSON, plot, and the bad-input list (exit 2)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ts_selector.track_bags import write_track_bag
from ts_sim.scenario import load_scenario
from ts_sim.teacher import generate_demonstrations

EXE = str(Path(sys.executable).parent / 'ts_select')


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=120, check=False)


@pytest.fixture(scope='module')
def leapfrog_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    demos = generate_demonstrations(load_scenario('leapfrog'), np.random.default_rng(11),
                                    noise_m=0.002)
    return write_track_bag(tmp_path_factory.mktemp('bags') / 'leapfrog', demos)


def test_table_json_and_plot(leapfrog_bag: Path, tmp_path: Path) -> None:
    table = _run(str(leapfrog_bag))
    assert table.returncode == 0, table.stderr
    assert 'A.5[salient,other]' in table.stdout.splitlines()[2]  # rank 1 row
    assert 'selected: A.5[salient,other]' in table.stdout
    plot = tmp_path / 'fig3.png'
    res = _run(str(leapfrog_bag), '--json', '--plot', str(plot))
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert out['selected'] == ['A.5[salient,other]']
    first = out['task_spaces'][0]
    assert {'name', 'kind', 'objects', 'scores', 'selected'} <= set(first)
    assert first['kind'] == 'A.5' and first['objects'] == ['salient', 'other'] and first['selected']
    assert set(first['scores']) == {'variance', 'attention'}
    assert plot.stat().st_size > 10_000


def _one_line_exit_2(res: subprocess.CompletedProcess[str], pattern: str) -> None:
    assert res.returncode == 2, (res.stdout, res.stderr)
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and 'Traceback' not in res.stderr
    assert pattern in lines[0], lines[0]


def _demos(seed: int = 3, n: int = 3):
    return generate_demonstrations(load_scenario('basket'), np.random.default_rng(seed), n)


def test_bad_inputs_exit_2(tmp_path: Path) -> None:
    one = write_track_bag(tmp_path / 'one', _demos(n=1))
    _one_line_exit_2(_run(str(one)), 'at least 2 demonstrations')

    demos = _demos()
    del demos[1].positions['blue']
    del demos[1].orientations['blue']
    diff = write_track_bag(tmp_path / 'diff', demos)
    _one_line_exit_2(_run(str(diff)), 'different object sets')

    demos = _demos()
    demos[2].salient = 'pink'
    sal = write_track_bag(tmp_path / 'sal', demos)
    _one_line_exit_2(_run(str(sal)), "salient object 'pink' is not among")

    empty = write_track_bag(tmp_path / 'empty', [])
    _one_line_exit_2(_run(str(empty)), 'no /tracker/objects messages')

    _one_line_exit_2(_run(str(tmp_path / 'missing')), 'missing')

    ok = write_track_bag(tmp_path / 'ok', _demos())
    _one_line_exit_2(_run(str(ok), '--objects', 'red,blue,yellow'),
                     "object 'yellow' was never seen")

    demos = _demos()
    demos[0].positions['red'][5:40] = np.nan  # a long tracking gap: demonstration rejected
    gap = write_track_bag(tmp_path / 'gap', demos)
    res = _run(str(gap))
    assert res.returncode == 0
    assert "demonstration 0 rejected: object 'red' unseen" in res.stdout
