"""Stereo calibration on the real OpenCV chessboard pairs (test/data/stereo, licence in README)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ts_tracker.calibrate_cli import find_pairs
from ts_tracker.calibration import (
    calibrate_stereo,
    corner_spacing,
    mean_corner_spacing,
    read_stereo_yaml,
    triangulate_corners,
)
from ts_tracker.errors import CalibrationError

DATA = Path(__file__).parent / 'data' / 'stereo'
PATTERN = (9, 6)


@pytest.fixture(scope='module')
def calibration():
    left, right = find_pairs(DATA)
    assert len(left) == 13
    return calibrate_stereo(left, right, PATTERN, 0.025)


def test_real_pairs_calibrate_below_half_a_pixel(calibration) -> None:
    assert len(calibration.pairs) == 13
    assert calibration.rms_px <= 0.5
    assert 0.080 < calibration.rig.baseline < 0.087  # about 83.6 mm for these pairs
    assert 520 < calibration.rig.left.K[0, 0] < 550


def test_triangulated_corner_spacing_within_one_percent(calibration) -> None:
    spacing = mean_corner_spacing(calibration, PATTERN)
    assert abs(spacing - 0.025) / 0.025 < 0.01
    # and per board, not only on average
    for cl, cr in zip(calibration.corners_left, calibration.corners_right, strict=True):
        board = corner_spacing(triangulate_corners(calibration.rig, cl, cr), PATTERN)
        assert abs(np.mean(board) - 0.025) / 0.025 < 0.02


def test_rectified_corners_share_rows(calibration) -> None:
    rig = calibration.rig
    dv = [np.abs(rig.left.rectify_point(cl)[:, 1] - rig.right.rectify_point(cr)[:, 1])
          for cl, cr in zip(calibration.corners_left, calibration.corners_right, strict=True)]
    assert float(np.median(np.concatenate(dv))) < 0.5


def test_cli_writes_yaml_that_reads_back(tmp_path: Path, calibration) -> None:
    result = subprocess.run(
        [sys.executable, '-m', 'ts_tracker.calibrate_cli', str(DATA), '-o', str(tmp_path)],
        capture_output=True, text=True, timeout=60, check=False,
    )
    assert result.returncode == 0, result.stderr
    assert 'rms reprojection error: 0.4' in result.stdout
    rig = read_stereo_yaml(tmp_path / 'left.yaml', tmp_path / 'right.yaml')
    np.testing.assert_allclose(rig.right.P, calibration.rig.right.P, rtol=1e-9)
    np.testing.assert_allclose(rig.left.D, calibration.rig.left.D, rtol=1e-9)


def test_cli_bad_input_is_one_line_exit_2(tmp_path: Path) -> None:
    result = subprocess.run(
        [sys.executable, '-m', 'ts_tracker.calibrate_cli', str(tmp_path), '-o', str(tmp_path)],
        capture_output=True, text=True, timeout=60, check=False,
    )
    assert result.returncode == 2
    assert result.stderr.count('\n') == 1 and 'no left*/right* image pairs' in result.stderr


def test_too_few_boards_is_a_calibration_error(tmp_path: Path) -> None:
    blank = tmp_path / 'blank.png'
    import cv2

    cv2.imwrite(str(blank), np.full((48, 64), 128, np.uint8))
    with pytest.raises(CalibrationError, match='found in both views of only 0 pairs'):
        calibrate_stereo([blank] * 3, [blank] * 3, PATTERN, 0.025)
