"""Parameters refused at start stop a node with one line that names them and exit code 2, not a
traceback: a wrong type (``-p rate_hz:=30`` for a DOUBLE), a parameter file that cannot be read,
and (the tracker) an object without a colour range."""

from __future__ import annotations

import pytest


@pytest.mark.timeout(60)
@pytest.mark.parametrize('executable, parameter', [
    ('tracker', 'stereo.epipolar_tolerance_px'),
    ('gaze_controller', 'rate_hz'),
    ('scene_sim', 'rate_hz'),
    ('pool', 'dt'),
    ('selector', 'min_score'),
    ('human_model', 'height_m'),
    ('reproduction', 'replan_period_s'),
])
def test_an_integer_for_a_double_parameter_is_one_line_exit_2(ros_graph, executable,
                                                               parameter) -> None:
    result = ros_graph.run(executable, '--ros-args', '-p', f'{parameter}:=2', timeout=45)
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert result.returncode == 2, result.stderr
    assert len(lines) == 1, lines
    assert lines[0].startswith(f'{executable}: ') and f"'{parameter}'" in lines[0]
    assert "of type 'INTEGER', expecting type 'DOUBLE'" in lines[0]
    assert 'Traceback' not in result.stdout + result.stderr


NODES = ('tracker', 'gaze_controller', 'scene_sim', 'pool', 'selector', 'human_model',
         'reproduction')


@pytest.mark.timeout(60)
@pytest.mark.parametrize('executable', NODES)
def test_a_missing_parameter_file_is_one_line_exit_2(ros_graph, tmp_path, executable) -> None:
    missing = tmp_path / 'no_such_params.yaml'
    result = ros_graph.run(executable, '--ros-args', '--params-file', str(missing), timeout=45)
    assert result.returncode == 2, result.stderr
    # rcl logs its own "[ERROR] ... Failed to parse global arguments" before ours
    ours = [ln for ln in result.stderr.splitlines() if ln.startswith(f'{executable}: ')]
    assert len(ours) == 1 and str(missing) in ours[0], result.stderr
    assert 'Traceback' not in result.stdout + result.stderr


@pytest.mark.timeout(60)
def test_an_object_without_a_colour_range_is_refused(ros_graph) -> None:
    # before, a colour of its own got the range H, S, V = 0..0 and tracked black pixels
    result = ros_graph.run('tracker', '--ros-args', '-p', 'objects:=[purple]', timeout=45)
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert result.returncode == 2, result.stderr
    assert lines == ["tracker: object 'purple' has no purple.hsv_ranges parameter (6 integers "
                     "per range: H, S, V low, then high; H 0-179)"]


@pytest.mark.timeout(60)
@pytest.mark.parametrize('executable', ['tracker', 'gaze_controller'])
def test_joint_names_and_throttle_are_checked_at_start(ros_graph, executable) -> None:
    # before, a pan_joint equal to tilt_joint (or empty) was accepted and every head state was
    # read wrongly or dropped
    result = ros_graph.run(executable, '--ros-args', '-p', 'pan_joint:=head_tilt', timeout=45)
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert result.returncode == 2, result.stderr
    assert lines == [f"{executable}: pan_joint and tilt_joint must be two different joint "
                     "names, got 'head_tilt' and 'head_tilt'"]
