"""bag_play and bag_record: bad input gives one line on stderr, exit code 2, no traceback."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from std_msgs.msg import Float64MultiArray

from ts_rosbag import BagWriter
from ts_rosbag.types import TYPESTORE


def _bag(path: Path, with_unknown_type: bool = False) -> Path:
    with BagWriter(path) as bag:
        bag.add_topic('/numbers', 'std_msgs/msg/Float64MultiArray')
        for i in range(20):
            bag.write('/numbers', 10**18 + i * 10_000_000, Float64MultiArray(data=[float(i)]))
        if with_unknown_type:
            # tf2_msgs has a definition (rosbags knows it) but no Python module on PyPI.
            tf = TYPESTORE.types['tf2_msgs/msg/TFMessage'](transforms=[])
            bag.add_topic('/tf', 'tf2_msgs/msg/TFMessage')
            for i in range(5):
                bag.write_raw('/tf', 10**18 + i * 10_000_000,
                              TYPESTORE.serialize_cdr(tf, 'tf2_msgs/msg/TFMessage'))
    return path


def _one_line_error(result, *needles: str) -> None:
    assert result.returncode == 2, (result.returncode, result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert 'Traceback' not in result.stderr
    for needle in needles:
        assert needle in lines[0], lines[0]


def test_missing_bag_path(ros_graph, tmp_path):
    _one_line_error(ros_graph.run('bag_play', str(tmp_path / 'nope')), 'nope', 'does not exist')


def test_folder_without_metadata(ros_graph, tmp_path):
    (tmp_path / 'empty').mkdir()
    _one_line_error(ros_graph.run('bag_play', str(tmp_path / 'empty')), 'metadata.yaml')


def test_truncated_mcap(ros_graph, tmp_path):
    bag = _bag(tmp_path / 'b')
    mcap = next(bag.glob('*.mcap'))
    data = mcap.read_bytes()
    mcap.write_bytes(data[: len(data) // 2])
    _one_line_error(ros_graph.run('bag_play', str(bag)), str(bag))


def test_unknown_option(ros_graph, tmp_path):
    _one_line_error(ros_graph.run('bag_play', str(_bag(tmp_path / 'b')), '--frobnicate'),
                    '--frobnicate')
    _one_line_error(ros_graph.run('bag_record', '--frobnicate'), 'bag_record')


def test_missing_topic(ros_graph, tmp_path):
    _one_line_error(ros_graph.run('bag_play', str(_bag(tmp_path / 'b')), '--topics', '/x'), '/x')


def test_only_topic_of_uninstalled_type(ros_graph, tmp_path):
    bag = _bag(tmp_path / 'b', with_unknown_type=True)
    _one_line_error(ros_graph.run('bag_play', str(bag), '--topics', '/tf'),
                    'tf2_msgs/msg/TFMessage')


def test_bag_with_one_unknown_type_plays_the_rest_and_warns_once(ros_graph, tmp_path):
    bag = _bag(tmp_path / 'b', with_unknown_type=True)
    result = ros_graph.run('bag_play', str(bag), '--max-speed')
    assert result.returncode == 0, result.stderr
    assert '/numbers: 20' in result.stdout
    assert '/tf' not in result.stdout.split('[')[-1]
    warnings = [line for line in (result.stderr + result.stdout).splitlines()
                if 'tf2_msgs/msg/TFMessage' in line]
    assert len(warnings) == 1, warnings


@pytest.mark.parametrize('args', [['-o'], ['-o', 'x'], ['-o', 'x', '--all', '--topics', '/a'],
                                  ['-o', 'x', '--topics', 'relative']])
def test_record_bad_arguments(ros_graph, tmp_path, args):
    result = ros_graph.run('bag_record', *args)
    assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1, result.stderr


def test_record_never_overwrites(ros_graph, tmp_path):
    bag = _bag(tmp_path / 'b')
    before = sorted(p.name for p in bag.iterdir())
    _one_line_error(ros_graph.run('bag_record', '-o', str(bag), '--all'), 'exists already')
    assert sorted(p.name for p in bag.iterdir()) == before
    shutil.rmtree(bag)
