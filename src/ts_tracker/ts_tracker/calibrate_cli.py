"""``ts_calibrate_stereo``: calibrate a stereo pair from chessboard images, write CameraInfo YAML.

    ts_calibrate_stereo IMAGE_DIR --output OUT_DIR [--pattern 9x6] [--square 0.025]

Pairs are ``left*.{jpg,png}`` / ``right*.{jpg,png}`` matched by the rest of the file name. Writes
``OUT_DIR/left.yaml`` and ``OUT_DIR/right.yaml`` (camera_calibration_parsers layout, rectified
K, D, R, P) and prints the RMS reprojection error and the triangulated corner spacing.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from ts_tracker.calibration import calibrate_stereo, mean_corner_spacing, write_camera_yaml
from ts_tracker.errors import TrackerError


def find_pairs(directory: Path) -> tuple[list[Path], list[Path]]:
    """Matching ``left<key>`` / ``right<key>`` image files of a directory, sorted by key."""
    def keyed(prefix: str) -> dict[str, Path]:
        files = [p for p in directory.iterdir() if p.suffix.lower() in ('.jpg', '.jpeg', '.png')]
        return {p.name[len(prefix):]: p for p in files if p.name.startswith(prefix)}

    left, right = keyed('left'), keyed('right')
    keys = sorted(set(left) & set(right))
    return [left[k] for k in keys], [right[k] for k in keys]


def parse_pattern(text: str) -> tuple[int, int]:
    try:
        cols, rows = (int(v) for v in text.lower().split('x'))
    except ValueError as err:
        raise argparse.ArgumentTypeError(f'pattern must look like 9x6, got {text!r}') from err
    return cols, rows


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit code 2
        sys.stderr.write(f'ts_calibrate_stereo: {message}\n')
        raise SystemExit(2)


def main(argv: list[str] | None = None) -> int:
    parser = _Parser(prog='ts_calibrate_stereo', description=__doc__.splitlines()[0])
    parser.add_argument('images', type=Path, help='directory with left*/right* chessboard images')
    parser.add_argument('--output', '-o', type=Path, required=True, help='output directory')
    parser.add_argument('--pattern', type=parse_pattern, default=(9, 6),
                        help='inner corners as COLSxROWS (default 9x6)')
    parser.add_argument('--square', type=float, default=0.025, help='square size in m')
    parser.add_argument('--alpha', type=float, default=0.0, help='stereoRectify alpha (0..1)')
    args = parser.parse_args(argv)
    if not args.images.is_dir():
        parser.error(f'{args.images} is not a directory')
    left, right = find_pairs(args.images)
    if not left:
        parser.error(f'no left*/right* image pairs in {args.images}')
    try:
        calibration = calibrate_stereo(left, right, args.pattern, args.square, args.alpha)
        args.output.mkdir(parents=True, exist_ok=True)
        write_camera_yaml(args.output / 'left.yaml', calibration.rig.left, 'stereo/left')
        write_camera_yaml(args.output / 'right.yaml', calibration.rig.right, 'stereo/right')
    except (TrackerError, OSError) as err:
        parser.error(str(err))
    spacing = mean_corner_spacing(calibration, args.pattern)
    print(f'pairs used: {len(calibration.pairs)} of {len(left)}')
    print(f'rms reprojection error: {calibration.rms_px:.4f} px (left alone '
          f'{calibration.rms_left_px:.4f}, right alone {calibration.rms_right_px:.4f})')
    print(f'baseline: {calibration.rig.baseline * 1000:.2f} mm, |T| '
          f'{np.linalg.norm(calibration.T) * 1000:.2f} mm')
    print(f'mean triangulated corner spacing: {spacing * 1000:.3f} mm '
          f'({100 * (spacing - args.square) / args.square:+.3f} % of {args.square * 1000:g} mm)')
    print(f'wrote {args.output / "left.yaml"} and {args.output / "right.yaml"}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
