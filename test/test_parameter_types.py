"""A parameter given with the wrong type (``-p rate_hz:=30`` for a DOUBLE) stops every node with
one line that names it and exit code 2, not rclpy's traceback."""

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
