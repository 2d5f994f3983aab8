"""Stereo calibration from chessboard image pairs and CameraInfo-style YAML files (no ROS).

The calibrated pair is returned as a rectified :class:`~ts_tracker.camera_model.StereoRig` (K, D,
R, P per camera as in CameraInfo), so the tracker triangulates through exactly the same code with
a real calibration as with the simulated head. YAML files use the layout of ROS'
``camera_calibration_parsers`` (``image_width``, ``camera_matrix: {rows, cols, data}``, ...).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
import yaml
from numpy.typing import NDArray

from ts_tracker.camera_model import PinholeCamera, StereoRig
from ts_tracker.errors import CalibrationError, CameraInfoError

Array = NDArray[np.float64]

_SUBPIX_CRITERIA = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 1e-3)
_STEREO_CRITERIA = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 100, 1e-6)


@dataclass(frozen=True)
class StereoCalibration:
    """Result of :func:`calibrate_stereo`.

    ``rms_px`` is the RMS reprojection error of the joint stereo optimisation (both views, all
    corners), ``rig`` the rectified pair, ``R`` and ``T`` the pose of the left camera in the
    right camera's frame (OpenCV convention), ``pairs`` the names of the pairs that were used.
    """

    rig: StereoRig
    rms_px: float
    rms_left_px: float
    rms_right_px: float
    R: Array
    T: Array
    pairs: tuple[str, ...]
    corners_left: tuple[Array, ...]
    corners_right: tuple[Array, ...]


def chessboard_object_points(pattern: tuple[int, int], square_m: float) -> NDArray[np.float32]:
    """Corner coordinates (cols*rows, 3) in the board plane, metres, row-major as OpenCV finds."""
    cols, rows = pattern
    grid = np.zeros((rows * cols, 3), np.float32)
    grid[:, :2] = np.mgrid[0:cols, 0:rows].T.reshape(-1, 2) * square_m
    return grid


def find_corners(gray: NDArray[np.uint8], pattern: tuple[int, int]) -> Array | None:
    """Sub-pixel chessboard corners (N, 2) of a grey image, or None when the board is not found."""
    found, corners = cv2.findChessboardCorners(
        gray, pattern, flags=cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE
    )
    if not found:
        return None
    corners = cv2.cornerSubPix(gray, corners, (11, 11), (-1, -1), _SUBPIX_CRITERIA)
    return corners.reshape(-1, 2).astype(np.float64)


def _read_grey(path: Path) -> NDArray[np.uint8]:
    image = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    if image is None:
        raise CalibrationError(f'cannot read image {path}')
    return image


def calibrate_stereo(
    left_images: Sequence[Path | str],
    right_images: Sequence[Path | str],
    pattern: tuple[int, int] = (9, 6),
    square_m: float = 0.025,
    alpha: float = 0.0,
) -> StereoCalibration:
    """Calibrate a stereo pair from matching chessboard images.

    Each camera is calibrated alone first (intrinsics K, D with k3 fixed to 0), then the pair is
    refined jointly (``cv2.stereoCalibrate`` starting from those intrinsics) and rectified
    (``cv2.stereoRectify`` with ``alpha``; 0 keeps only valid pixels). Pairs where the board is
    not found in both views are skipped; fewer than 3 usable pairs is a CalibrationError.
    """
    if len(left_images) != len(right_images):
        raise CalibrationError(
            f'{len(left_images)} left but {len(right_images)} right images: they must pair up'
        )
    if square_m <= 0.0 or min(pattern) < 2:
        raise CalibrationError(f'bad chessboard: pattern {pattern}, square {square_m} m')
    object_points = chessboard_object_points(pattern, square_m)
    obj, img_l, img_r, names = [], [], [], []
    size: tuple[int, int] | None = None
    for left_path, right_path in zip(left_images, right_images, strict=True):
        gray_l, gray_r = _read_grey(Path(left_path)), _read_grey(Path(right_path))
        if gray_l.shape != gray_r.shape:
            raise CalibrationError(f'{left_path} and {right_path} differ in size')
        if size is None:
            size = (gray_l.shape[1], gray_l.shape[0])
        elif size != (gray_l.shape[1], gray_l.shape[0]):
            raise CalibrationError(f'{left_path} is not {size[0]}x{size[1]} like the others')
        corners_l = find_corners(gray_l, pattern)
        corners_r = find_corners(gray_r, pattern)
        if corners_l is None or corners_r is None:
            continue
        obj.append(object_points)
        img_l.append(corners_l.astype(np.float32).reshape(-1, 1, 2))
        img_r.append(corners_r.astype(np.float32).reshape(-1, 1, 2))
        names.append(Path(left_path).name)
    if size is None or len(obj) < 3:
        raise CalibrationError(
            f'the {pattern[0]}x{pattern[1]} chessboard was found in both views of only '
            f'{len(obj)} pairs; at least 3 are needed'
        )
    flags = cv2.CALIB_FIX_K3
    rms_l, K_l, D_l, _, _ = cv2.calibrateCamera(obj, img_l, size, None, None, flags=flags)
    rms_r, K_r, D_r, _, _ = cv2.calibrateCamera(obj, img_r, size, None, None, flags=flags)
    rms, K_l, D_l, K_r, D_r, R, T, _, _ = cv2.stereoCalibrate(
        obj, img_l, img_r, K_l, D_l, K_r, D_r, size,
        criteria=_STEREO_CRITERIA, flags=cv2.CALIB_USE_INTRINSIC_GUESS | cv2.CALIB_FIX_K3,
    )
    R1, R2, P1, P2, _, _, _ = cv2.stereoRectify(
        K_l, D_l, K_r, D_r, size, R, T, flags=cv2.CALIB_ZERO_DISPARITY, alpha=alpha
    )
    if abs(P2[1, 3]) > 1e-9 * abs(P2[0, 3]) or P2[0, 3] >= 0.0:
        raise CalibrationError('the calibrated pair is not a horizontal left-right pair')
    width, height = size
    left = PinholeCamera(width, height, K_l, D_l.ravel()[:5], R1, P1)
    right = PinholeCamera(width, height, K_r, D_r.ravel()[:5], R2, P2)
    return StereoCalibration(
        rig=StereoRig(left, right),
        rms_px=float(rms),
        rms_left_px=float(rms_l),
        rms_right_px=float(rms_r),
        R=np.asarray(R, dtype=float),
        T=np.asarray(T, dtype=float).ravel(),
        pairs=tuple(names),
        corners_left=tuple(c.reshape(-1, 2).astype(float) for c in img_l),
        corners_right=tuple(c.reshape(-1, 2).astype(float) for c in img_r),
    )


def triangulate_corners(rig: StereoRig, corners_left: Array, corners_right: Array) -> Array:
    """Chessboard corners (N, 3) in the left rectified frame from raw corner pixels (N, 2)."""
    return rig.points_from_rectified(
        rig.left.rectify_point(corners_left), rig.right.rectify_point(corners_right)
    )


def corner_spacing(points: Array, pattern: tuple[int, int]) -> Array:
    """Distances (m) between horizontally and vertically adjacent corners (row-major points)."""
    cols, rows = pattern
    grid = points.reshape(rows, cols, 3)
    horizontal = np.linalg.norm(np.diff(grid, axis=1), axis=2).ravel()
    vertical = np.linalg.norm(np.diff(grid, axis=0), axis=2).ravel()
    return np.concatenate([horizontal, vertical])


def mean_corner_spacing(calibration: StereoCalibration, pattern: tuple[int, int]) -> float:
    """Mean triangulated adjacent-corner distance (m) over every pair used by the calibration."""
    spacings = [
        corner_spacing(triangulate_corners(calibration.rig, cl, cr), pattern)
        for cl, cr in zip(calibration.corners_left, calibration.corners_right, strict=True)
    ]
    return float(np.mean(np.concatenate(spacings)))


# ----------------------------------------------------------------------------- YAML files
def _matrix(rows: int, cols: int, values: Array) -> dict[str, object]:
    return {'rows': rows, 'cols': cols, 'data': [float(v) for v in np.asarray(values).ravel()]}


def camera_to_yaml_dict(camera: PinholeCamera, camera_name: str) -> dict[str, object]:
    """A camera as the YAML mapping ROS' camera_calibration_parsers writes."""
    return {
        'image_width': int(camera.width),
        'image_height': int(camera.height),
        'camera_name': camera_name,
        'camera_matrix': _matrix(3, 3, camera.K),
        'distortion_model': camera.distortion_model,
        'distortion_coefficients': _matrix(1, len(camera.D), camera.D),
        'rectification_matrix': _matrix(3, 3, camera.R),
        'projection_matrix': _matrix(3, 4, camera.P),
    }


def camera_from_yaml_dict(data: object, source: str = 'camera YAML') -> PinholeCamera:
    """Inverse of :func:`camera_to_yaml_dict`; CalibrationError names a missing key."""
    if not isinstance(data, dict):
        raise CalibrationError(f'{source} is not a YAML mapping')
    try:
        return PinholeCamera.from_camera_info_arrays(
            width=int(data['image_width']),
            height=int(data['image_height']),
            distortion_model=str(data.get('distortion_model', 'plumb_bob')),
            d=data['distortion_coefficients']['data'],
            k=data['camera_matrix']['data'],
            r=data['rectification_matrix']['data'],
            p=data['projection_matrix']['data'],
        )
    except (KeyError, TypeError) as err:
        raise CalibrationError(f'{source} lacks the key {err}') from err
    except CameraInfoError as err:
        raise CalibrationError(f'{source}: {err}') from err


def write_camera_yaml(path: Path | str, camera: PinholeCamera, camera_name: str) -> None:
    """Write one camera as a CameraInfo-style YAML file."""
    Path(path).write_text(yaml.safe_dump(camera_to_yaml_dict(camera, camera_name),
                                         sort_keys=False))


def read_camera_yaml(path: Path | str) -> PinholeCamera:
    """Read a CameraInfo-style YAML file written by :func:`write_camera_yaml` (or ROS)."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as err:
        raise CalibrationError(f'cannot read camera YAML {path}: {err}') from err
    return camera_from_yaml_dict(data, str(path))


def read_stereo_yaml(left_path: Path | str, right_path: Path | str) -> StereoRig:
    """A rectified rig from two CameraInfo-style YAML files."""
    try:
        return StereoRig(read_camera_yaml(left_path), read_camera_yaml(right_path))
    except ValueError as err:
        raise CalibrationError(
            f'{left_path} and {right_path} are not a stereo pair: {err}'
        ) from err
