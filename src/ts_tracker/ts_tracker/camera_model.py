"""Pinhole camera and rectified stereo rig in the sensor_msgs/CameraInfo convention (numpy only).

Conventions (as in CameraInfo and image_geometry):

- A camera's *optical frame* has z forward, x right, y down. ``K`` (3x3) maps normalised,
  distorted coordinates of that frame to raw image pixels; ``D`` holds the ``plumb_bob``
  coefficients (k1, k2, p1, p2, k3) or the ``rational_polynomial`` ones (k1, k2, p1, p2, k3,
  k4, k5, k6: the radial factor (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 +
  k6 r^6), as OpenCV's 8-coefficient model; wide-angle depth cameras publish it).
- ``R`` (3x3) rotates points of the camera's optical frame into its *rectified* frame; ``P`` (3x4)
  projects points given in the rectified frame of the LEFT camera onto the rectified image. For
  the right camera of a horizontal pair ``P[0, 3] = Tx = -fx' * B`` with ``B`` the baseline (m).
- Pixel coordinates are (u, v) = (column, row), the centre of the top-left pixel at (0, 0).

Everything works on arrays of points: ``(N, 3)`` points and ``(N, 2)`` pixels.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ts_tracker.errors import CameraInfoError

Array = NDArray[np.float64]

PLUMB_BOB = 'plumb_bob'
RATIONAL_POLYNOMIAL = 'rational_polynomial'
# coefficients of each supported distortion model (CameraInfo.d)
DISTORTION_COEFFICIENTS = {PLUMB_BOB: 5, RATIONAL_POLYNOMIAL: 8}

# Fixed-point iterations of the inverse distortion; small lens distortion converges in < 10.
_UNDISTORT_ITERATIONS = 20


def _points(points: ArrayLike, width: int) -> Array:
    a = np.asarray(points, dtype=float)
    if a.ndim == 1:
        a = a.reshape(1, -1)
    if a.ndim != 2 or a.shape[1] != width:
        raise ValueError(f'expected an array of shape (N, {width}), got shape {np.shape(points)}')
    return a


def distort_normalized(xy: ArrayLike, D: ArrayLike) -> Array:
    """Apply the lens distortion ``D`` (plumb_bob, or rational_polynomial with 8 coefficients)
    to normalised image coordinates ``xy`` (N, 2)."""
    xy = _points(xy, 2)
    k1, k2, p1, p2, k3, k4, k5, k6 = _coefficients(D)
    x, y = xy[:, 0], xy[:, 1]
    r2 = x * x + y * y
    radial = 1.0 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2
    if k4 or k5 or k6:
        radial = radial / (1.0 + k4 * r2 + k5 * r2 * r2 + k6 * r2 * r2 * r2)
    x_d = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x)
    y_d = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y
    return np.column_stack([x_d, y_d])


def undistort_normalized(xy_d: ArrayLike, D: ArrayLike) -> Array:
    """Invert :func:`distort_normalized` by fixed-point iteration (as cv2.undistortPoints)."""
    xy_d = _points(xy_d, 2)
    k1, k2, p1, p2, k3, k4, k5, k6 = _coefficients(D)
    rational = bool(k4 or k5 or k6)
    x, y = xy_d[:, 0].copy(), xy_d[:, 1].copy()
    for _ in range(_UNDISTORT_ITERATIONS):
        r2 = x * x + y * y
        radial = 1.0 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2
        if rational:
            radial = radial / (1.0 + k4 * r2 + k5 * r2 * r2 + k6 * r2 * r2 * r2)
        dx = 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x)
        dy = p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y
        x = (xy_d[:, 0] - dx) / radial
        y = (xy_d[:, 1] - dy) / radial
    return np.column_stack([x, y])


def _coefficients(D: ArrayLike) -> tuple[float, float, float, float, float, float, float, float]:
    """(k1, k2, p1, p2, k3, k4, k5, k6) of ``D`` (missing ones 0)."""
    d = np.zeros(8)
    values = np.asarray(D, dtype=float).ravel()
    if values.size > 8 and np.any(values[8:] != 0.0):
        raise ValueError(f'distortion takes at most 8 coefficients (rational_polynomial), got '
                         f'{values.size}')
    d[: min(8, values.size)] = values[:8]
    return tuple(float(v) for v in d)  # type: ignore[return-value]


@dataclass(frozen=True)
class PinholeCamera:
    """One calibrated camera: image size, K, D (plumb_bob or rational_polynomial), R and P as in
    CameraInfo."""

    width: int
    height: int
    K: Array
    D: Array = field(default_factory=lambda: np.zeros(5))
    R: Array = field(default_factory=lambda: np.eye(3))
    P: Array | None = None
    distortion_model: str = PLUMB_BOB

    def __post_init__(self) -> None:
        if self.distortion_model not in DISTORTION_COEFFICIENTS:
            raise ValueError(f'unsupported distortion model {self.distortion_model!r}')
        K = np.asarray(self.K, dtype=float).reshape(3, 3)
        D = np.zeros(DISTORTION_COEFFICIENTS[self.distortion_model])
        d = np.asarray(self.D, dtype=float).ravel()
        if d.size > D.size and np.any(d[D.size:] != 0.0):
            raise ValueError(f'{self.distortion_model} takes {D.size} coefficients, got {d.size}')
        D[: min(D.size, d.size)] = d[:D.size]
        R = np.asarray(self.R, dtype=float).reshape(3, 3)
        if self.P is None:
            P = np.hstack([K, np.zeros((3, 1))])
        else:
            P = np.asarray(self.P, dtype=float).reshape(3, 4)
        object.__setattr__(self, 'K', K)
        object.__setattr__(self, 'D', D)
        object.__setattr__(self, 'R', R)
        object.__setattr__(self, 'P', P)
        if self.width <= 0 or self.height <= 0:
            raise ValueError(f'image size must be positive, got {self.width}x{self.height}')
        if K[0, 0] <= 0.0 or K[1, 1] <= 0.0:
            raise ValueError(f'focal lengths must be positive, got fx={K[0, 0]}, fy={K[1, 1]}')

    # --- intrinsics ---------------------------------------------------------------------------
    @property
    def fx(self) -> float:
        return float(self.P[0, 0])

    @property
    def fy(self) -> float:
        return float(self.P[1, 1])

    @property
    def cx(self) -> float:
        return float(self.P[0, 2])

    @property
    def cy(self) -> float:
        return float(self.P[1, 2])

    @property
    def Tx(self) -> float:
        """``P[0, 3]`` = -fx' * B for the right camera of a horizontal pair, 0 for the left."""
        return float(self.P[0, 3])

    # --- raw (distorted) image --------------------------------------------------------------
    def project_raw(self, points_camera: ArrayLike) -> Array:
        """Raw-image pixels (N, 2) of points (N, 3) in this camera's optical frame.

        Points at or behind the image plane (z <= 0) give NaN.
        """
        p = _points(points_camera, 3)
        z = p[:, 2]
        with np.errstate(divide='ignore', invalid='ignore'):
            xy = p[:, :2] / z[:, None]
        xy[z <= 0.0] = np.nan
        xy_d = distort_normalized(xy, self.D)
        u = self.K[0, 0] * xy_d[:, 0] + self.K[0, 1] * xy_d[:, 1] + self.K[0, 2]
        v = self.K[1, 1] * xy_d[:, 1] + self.K[1, 2]
        return np.column_stack([u, v])

    def raw_to_normalized(self, uv_raw: ArrayLike) -> Array:
        """Undistorted normalised coordinates (N, 2) in the optical frame of raw pixels."""
        uv = _points(uv_raw, 2)
        y_d = (uv[:, 1] - self.K[1, 2]) / self.K[1, 1]
        x_d = (uv[:, 0] - self.K[0, 2] - self.K[0, 1] * y_d) / self.K[0, 0]
        return undistort_normalized(np.column_stack([x_d, y_d]), self.D)

    def ray_camera(self, uv_raw: ArrayLike) -> Array:
        """Unit rays (N, 3) in the optical frame through raw pixels."""
        xy = self.raw_to_normalized(uv_raw)
        rays = np.column_stack([xy, np.ones(len(xy))])
        return rays / np.linalg.norm(rays, axis=1, keepdims=True)

    # --- rectified image ---------------------------------------------------------------------
    def rectify_point(self, uv_raw: ArrayLike) -> Array:
        """Rectified pixels (N, 2) of raw pixels (N, 2) (image_geometry's rectifyPoint)."""
        xy = self.raw_to_normalized(uv_raw)
        rays = np.column_stack([xy, np.ones(len(xy))]) @ self.R.T
        uvw = rays @ self.P[:, :3].T
        return uvw[:, :2] / uvw[:, 2:3]

    def unrectify_point(self, uv_rect: ArrayLike) -> Array:
        """Raw pixels (N, 2) of rectified pixels (N, 2) (image_geometry's unrectifyPoint)."""
        uv = _points(uv_rect, 2)
        # Inverse of rectify_point: the 3x3 part of P only (a pixel is a ray, Tx does not apply).
        x = (uv[:, 0] - self.cx) / self.fx
        y = (uv[:, 1] - self.cy) / self.fy
        rays_rect = np.column_stack([x, y, np.ones(len(uv))])
        return self.project_raw(rays_rect @ self.R)  # R^T maps rectified -> optical frame

    def project_rectified(self, points_rectified: ArrayLike) -> Array:
        """Rectified pixels (N, 2) of points (N, 3) in the left camera's rectified frame (P)."""
        p = _points(points_rectified, 3)
        uvw = np.column_stack([p, np.ones(len(p))]) @ self.P.T
        with np.errstate(divide='ignore', invalid='ignore'):
            uv = uvw[:, :2] / uvw[:, 2:3]
        uv[p[:, 2] <= 0.0] = np.nan
        return uv

    def in_image(self, uv: ArrayLike, margin: float = 0.0) -> NDArray[np.bool_]:
        """Which pixels (N, 2) lie inside the image, ``margin`` pixels away from the border."""
        uv = _points(uv, 2)
        return (
            np.isfinite(uv).all(axis=1)
            & (uv[:, 0] >= -0.5 + margin)
            & (uv[:, 0] <= self.width - 0.5 - margin)
            & (uv[:, 1] >= -0.5 + margin)
            & (uv[:, 1] <= self.height - 0.5 - margin)
        )

    # --- CameraInfo ----------------------------------------------------------------------------
    def to_camera_info_arrays(self) -> dict[str, Any]:
        """The CameraInfo fields: width, height, distortion_model, d, k, r, p (flat lists)."""
        return {
            'width': int(self.width),
            'height': int(self.height),
            'distortion_model': self.distortion_model,
            'd': [float(v) for v in self.D],
            'k': [float(v) for v in self.K.ravel()],
            'r': [float(v) for v in self.R.ravel()],
            'p': [float(v) for v in self.P.ravel()],
        }

    @classmethod
    def from_camera_info_arrays(
        cls,
        width: int,
        height: int,
        distortion_model: str,
        d: ArrayLike,
        k: ArrayLike,
        r: ArrayLike,
        p: ArrayLike,
    ) -> PinholeCamera:
        """Build a camera from CameraInfo fields; raises CameraInfoError naming a bad field."""
        arrays = {}
        for name, value, size in (('k', k, 9), ('r', r, 9), ('p', p, 12)):
            a = np.asarray(value, dtype=float).ravel()
            if a.size != size or not np.all(np.isfinite(a)):
                raise CameraInfoError(
                    f'camera info field {name} must hold {size} finite numbers, got {a.size}'
                )
            arrays[name] = a
        d_arr = np.asarray(d, dtype=float).ravel()
        if not np.all(np.isfinite(d_arr)):
            raise CameraInfoError('camera info field d holds non-finite numbers')
        if int(width) <= 0 or int(height) <= 0:
            raise CameraInfoError(f'camera info image size {width}x{height} is not positive')
        if arrays['k'][0] <= 0.0 or arrays['k'][4] <= 0.0:
            raise CameraInfoError('camera info field k has no positive focal length (k[0], k[4])')
        if arrays['p'][0] <= 0.0 or arrays['p'][5] <= 0.0:
            raise CameraInfoError('camera info field p has no positive focal length (p[0], p[5])')
        model = distortion_model or PLUMB_BOB
        if model not in DISTORTION_COEFFICIENTS:
            raise CameraInfoError(f'camera info distortion model {model!r} is not supported '
                                  f'(plumb_bob, rational_polynomial)')
        try:
            return cls(
                width=int(width),
                height=int(height),
                K=arrays['k'].reshape(3, 3),
                D=d_arr,
                R=arrays['r'].reshape(3, 3),
                P=arrays['p'].reshape(3, 4),
                distortion_model=model,
            )
        except ValueError as err:  # more coefficients than the model has
            raise CameraInfoError(f'camera info field d: {err}') from err


@dataclass(frozen=True)
class StereoRig:
    """A rectified horizontal stereo pair: left and right :class:`PinholeCamera`."""

    left: PinholeCamera
    right: PinholeCamera

    def __post_init__(self) -> None:
        if (self.left.width, self.left.height) != (self.right.width, self.right.height):
            raise ValueError('left and right images must have the same size')
        if self.baseline <= 0.0:
            raise ValueError(
                f'the right camera must have P[0, 3] = -fx * B < 0, got {self.right.Tx}'
            )

    @property
    def baseline(self) -> float:
        """B in metres, from the right camera's P (Tx = -fx' * B)."""
        return -self.right.Tx / self.right.fx

    @classmethod
    def default(
        cls,
        width: int = 640,
        height: int = 480,
        focal_px: float = 550.0,
        baseline_m: float = 0.1,
        distortion_left: ArrayLike = (-0.02, 0.006, 0.0004, -0.0003, 0.0),
        distortion_right: ArrayLike = (-0.018, 0.005, -0.0003, 0.0002, 0.0),
    ) -> StereoRig:
        """The simulated head's rig: parallel cameras, small lens distortion, R = identity.

        The two K differ slightly (principal points a pixel apart) as in a real calibration; the
        rectified P share one focal length and principal point as a rectified pair must.
        """
        cx, cy = (width - 1) / 2.0, (height - 1) / 2.0
        K_left = np.array([[focal_px, 0.0, cx], [0.0, focal_px, cy], [0.0, 0.0, 1.0]])
        K_right = np.array(
            [[focal_px * 1.002, 0.0, cx + 1.2], [0.0, focal_px * 1.002, cy - 0.8], [0, 0, 1.0]]
        )
        # Rectified image: same focal length and centre for both views.
        P_left = np.array([[focal_px, 0.0, cx, 0.0], [0.0, focal_px, cy, 0.0], [0, 0, 1.0, 0]])
        P_right = P_left.copy()
        P_right[0, 3] = -focal_px * baseline_m
        # With parallel optical frames, rectification only changes the intrinsics (R = I).
        left = PinholeCamera(width, height, K_left, np.asarray(distortion_left), np.eye(3), P_left)
        right = PinholeCamera(
            width, height, K_right, np.asarray(distortion_right), np.eye(3), P_right
        )
        return cls(left, right)

    # --- geometry ------------------------------------------------------------------------------
    def project_world(
        self, points_world: ArrayLike, T_world_left: ArrayLike, T_world_right: ArrayLike
    ) -> tuple[Array, Array, Array, Array]:
        """Raw pixels and depths of world points (N, 3) seen from the two camera poses.

        ``T_world_left`` / ``T_world_right`` are 4x4 poses of the optical frames in world (as
        from ``head_kinematics.camera_poses``). Returns ``(uv_left, uv_right, z_left, z_right)``
        with pixels (N, 2) and depths (N,) along each optical axis.
        """
        p = _points(points_world, 3)
        pl = transform_points(invert_transform(T_world_left), p)
        pr = transform_points(invert_transform(T_world_right), p)
        return self.left.project_raw(pl), self.right.project_raw(pr), pl[:, 2], pr[:, 2]

    def rectified_pixels(self, points_rectified: Array) -> Array:
        """Rectified pixels (2, ..., 2) in the left and the right view of points (..., 3) in the
        left rectified frame: the two views share a row and differ by the disparity fx B / z.
        For model points in front of the cameras (a depth below 1 um counts as 1 um; no NaN
        test: the candidates of a fit, many small arrays per frame)."""
        left = self.left
        inverse_z = 1.0 / np.maximum(points_rectified[..., 2], 1e-6)
        out = np.empty((2, *points_rectified.shape[:-1], 2))
        out[0, ..., 0] = left.fx * points_rectified[..., 0] * inverse_z + left.cx
        out[:, ..., 1] = left.fy * points_rectified[..., 1] * inverse_z + left.cy
        out[1, ..., 0] = out[0, ..., 0] - (left.fx * self.baseline) * inverse_z
        return out

    def disparity_to_depth(self, disparity: ArrayLike) -> Array:
        """Depth Z (m) of rectified disparities d = u_left - u_right: Z = fx * B / d."""
        d = np.asarray(disparity, dtype=float)
        with np.errstate(divide='ignore', invalid='ignore'):
            return np.where(d > 0.0, self.left.fx * self.baseline / d, np.nan)

    def points_from_rectified(self, uv_left: ArrayLike, uv_right: ArrayLike) -> Array:
        """Points (N, 3) in the left rectified frame from matched rectified pixels (N, 2).

        Depth from the horizontal disparity; the rows of the two views are averaged.
        """
        ul = _points(uv_left, 2)
        ur = _points(uv_right, 2)
        Z = self.disparity_to_depth(ul[:, 0] - ur[:, 0])
        v = 0.5 * (ul[:, 1] + ur[:, 1])
        X = (ul[:, 0] - self.left.cx) * Z / self.left.fx
        Y = (v - self.left.cy) * Z / self.left.fy
        return np.column_stack([X, Y, Z])

    def to_camera_info_arrays(self) -> tuple[dict[str, Any], dict[str, Any]]:
        """CameraInfo fields of the left and right camera."""
        return self.left.to_camera_info_arrays(), self.right.to_camera_info_arrays()

    @classmethod
    def from_camera_info_arrays(cls, left: dict[str, Any], right: dict[str, Any]) -> StereoRig:
        """Rig from two CameraInfo field dicts (keys as ``to_camera_info_arrays``)."""
        cams = []
        for side, info in (('left', left), ('right', right)):
            try:
                cams.append(PinholeCamera.from_camera_info_arrays(**info))
            except TypeError as err:
                raise CameraInfoError(f'{side} camera info is incomplete: {err}') from err
        try:
            return cls(cams[0], cams[1])
        except ValueError as err:
            raise CameraInfoError(f'camera infos are not a rectified stereo pair: {err}') from err


def invert_transform(T: ArrayLike) -> Array:
    """Inverse of a 4x4 rigid transform."""
    T = np.asarray(T, dtype=float)
    R, t = T[:3, :3], T[:3, 3]
    out = np.eye(4)
    out[:3, :3] = R.T
    out[:3, 3] = -R.T @ t
    return out


def transform_points(T: ArrayLike, points: ArrayLike) -> Array:
    """Apply a 4x4 transform to points (N, 3)."""
    T = np.asarray(T, dtype=float)
    p = _points(points, 3)
    return p @ T[:3, :3].T + T[:3, 3]
