"""Conversion between ROS messages and ts_tracker core types (the only module that knows layouts).

Shared with ts_sim (``/sim/ground_truth``) and ts_pool (reading ``/tracker/objects``). Layouts are
those of docs/topics.md. Message classes are plain rclpy message classes; nothing here needs
``rclpy.init``.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Mapping, Sequence

import cv2
import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from numpy.typing import NDArray
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, JointState
from std_msgs.msg import Float64MultiArray, Header, MultiArrayDimension, String
from visualization_msgs.msg import Marker, MarkerArray

from ts_tracker.camera_model import PinholeCamera
from ts_tracker.errors import HeadStateError, ImageError

Observation = tuple[NDArray[np.float64], NDArray[np.float64]]
"""(position (3,) metres in the frame of the message, quaternion (x, y, z, w) (4,))."""

DEFAULT_COLOURS: dict[str, tuple[float, float, float, float]] = {
    'red': (0.9, 0.1, 0.1, 1.0),
    'green': (0.1, 0.8, 0.2, 1.0),
    'blue': (0.1, 0.3, 0.9, 1.0),
    'yellow': (0.95, 0.85, 0.1, 1.0),
    'orange': (1.0, 0.5, 0.0, 1.0),
    'magenta': (0.9, 0.1, 0.8, 1.0),
    'cyan': (0.1, 0.8, 0.9, 1.0),
}
DEFAULT_SCALE = (0.06, 0.06, 0.12)


# ----------------------------------------------------------------------------- time stamps
def stamp_to_seconds(stamp: Time) -> float:
    """builtin_interfaces/Time -> float seconds."""
    return float(stamp.sec) + 1e-9 * float(stamp.nanosec)


def seconds_to_stamp(t: float) -> Time:
    """Float seconds (>= 0) -> builtin_interfaces/Time."""
    ns = round(float(t) * 1e9)
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def object_id(name: str) -> int:
    """Stable marker id of an object name (same in every process and run)."""
    return zlib.crc32(name.encode()) & 0x7FFFFFFF


# ----------------------------------------------------------------------------- object tracks
def markers_to_observations(msg: MarkerArray) -> tuple[float, dict[str, Observation]]:
    """``/tracker/objects`` (or ``/sim/ground_truth``) -> (stamp_s, {name: (position, quat)}).

    The stamp is that of the first marker (all markers of one array share the image stamp); an
    empty array gives stamp NaN. Markers with action other than ADD, an empty ``ns`` or a
    non-finite pose are skipped.
    """
    observations: dict[str, Observation] = {}
    stamp_s = math.nan
    for marker in msg.markers:
        if math.isnan(stamp_s):
            stamp_s = stamp_to_seconds(marker.header.stamp)
        if marker.action != Marker.ADD or not marker.ns:
            continue
        p = marker.pose.position
        o = marker.pose.orientation
        position = np.array([p.x, p.y, p.z], dtype=float)
        quaternion = np.array([o.x, o.y, o.z, o.w], dtype=float)
        norm = float(np.linalg.norm(quaternion))
        if not (np.all(np.isfinite(position)) and np.isfinite(norm) and norm > 0.0):
            continue
        observations[marker.ns] = (position, quaternion / norm)
    return stamp_s, observations


def markers_to_scales(msg: MarkerArray) -> dict[str, NDArray[np.float64]]:
    """{object name: marker scale (3,) in metres} of a MarkerArray (object extents)."""
    return {m.ns: np.array([m.scale.x, m.scale.y, m.scale.z], dtype=float)
            for m in msg.markers if m.ns}


def observations_to_markers(
    stamp: float | Time,
    observations: Mapping[str, Observation],
    frame_id: str = 'world',
    colours: Mapping[str, Sequence[float]] | None = None,
    scales: Mapping[str, Sequence[float]] | None = None,
    marker_type: int = Marker.CYLINDER,
) -> MarkerArray:
    """{name: (position, quat)} at ``stamp`` (seconds or Time) -> MarkerArray, one per object."""
    stamp_msg = stamp if isinstance(stamp, Time) else seconds_to_stamp(float(stamp))
    out = MarkerArray()
    for name in sorted(observations):
        position, quaternion = observations[name]
        marker = Marker()
        marker.header = Header(stamp=stamp_msg, frame_id=frame_id)
        marker.ns = name
        marker.id = object_id(name)
        marker.type = marker_type
        marker.action = Marker.ADD
        marker.pose.position.x, marker.pose.position.y, marker.pose.position.z = (
            float(v) for v in position
        )
        q = np.asarray(quaternion, dtype=float)
        q = q / np.linalg.norm(q)
        (marker.pose.orientation.x, marker.pose.orientation.y, marker.pose.orientation.z,
         marker.pose.orientation.w) = (float(v) for v in q)
        sx, sy, sz = (scales or {}).get(name, DEFAULT_SCALE)
        marker.scale.x, marker.scale.y, marker.scale.z = float(sx), float(sy), float(sz)
        r, g, b, a = (colours or {}).get(name, DEFAULT_COLOURS.get(name, (0.5, 0.5, 0.5, 1.0)))
        marker.color.r, marker.color.g, marker.color.b, marker.color.a = (
            float(r), float(g), float(b), float(a)
        )
        out.markers.append(marker)
    return out


# ----------------------------------------------------------------------------- images
# encoding -> (channels, bytes per channel); names as in sensor_msgs/image_encodings.hpp
_LAYOUT = {'rgb8': (3, 1), 'bgr8': (3, 1), 'rgba8': (4, 1), 'bgra8': (4, 1), 'mono8': (1, 1),
           '8uc1': (1, 1), '8uc3': (3, 1), 'rgb16': (3, 2), 'bgr16': (3, 2), 'mono16': (1, 2),
           # packed 4:2:2 (USB cameras): yuv422 is UYVY, yuv422_yuy2 is YUYV
           'yuv422': (2, 1), 'uyvy': (2, 1), 'yuv422_yuy2': (2, 1), 'yuyv': (2, 1),
           'bayer_rggb8': (1, 1), 'bayer_bggr8': (1, 1), 'bayer_gbrg8': (1, 1),
           'bayer_grbg8': (1, 1)}
_TO_BGR = {'rgb8': cv2.COLOR_RGB2BGR, 'rgb16': cv2.COLOR_RGB2BGR,
           'rgba8': cv2.COLOR_RGBA2BGR, 'bgra8': cv2.COLOR_BGRA2BGR,
           'mono8': cv2.COLOR_GRAY2BGR, '8uc1': cv2.COLOR_GRAY2BGR, 'mono16': cv2.COLOR_GRAY2BGR,
           'yuv422': cv2.COLOR_YUV2BGR_UYVY, 'uyvy': cv2.COLOR_YUV2BGR_UYVY,
           'yuv422_yuy2': cv2.COLOR_YUV2BGR_YUY2, 'yuyv': cv2.COLOR_YUV2BGR_YUY2,
           # the raw colour filter array of the camera, demosaiced (bilinear)
           'bayer_rggb8': cv2.COLOR_BayerRGGB2BGR, 'bayer_bggr8': cv2.COLOR_BayerBGGR2BGR,
           'bayer_gbrg8': cv2.COLOR_BayerGBRG2BGR, 'bayer_grbg8': cv2.COLOR_BayerGRBG2BGR}


def image_to_bgr(msg: Image) -> NDArray[np.uint8]:
    """sensor_msgs/Image -> (H, W, 3) uint8 BGR array. Encodings: rgb8, bgr8, rgba8, bgra8,
    mono8, rgb16, bgr16, mono16 (the high byte kept), yuv422 (UYVY), yuv422_yuy2 (YUYV) and
    bayer_{rggb,bggr,gbrg,grbg}8 (demosaiced).

    Raises ImageError for an empty image, an unsupported encoding or a data size that does not
    match width, height and step.
    """
    encoding = msg.encoding.lower()
    if msg.width == 0 or msg.height == 0 or len(msg.data) == 0:
        raise ImageError(f'empty image ({msg.width}x{msg.height}, {len(msg.data)} bytes)')
    if encoding not in _LAYOUT:
        raise ImageError(f'unsupported image encoding {msg.encoding!r} (use one of '
                         f'{", ".join(sorted(_LAYOUT))})')
    channels, depth = _LAYOUT[encoding]
    if channels == 2 and msg.width % 2:  # 4:2:2 shares each chroma pair between two pixels
        raise ImageError(f'{msg.encoding} image of odd width {msg.width}')
    row = msg.width * channels * depth
    if msg.step < row or len(msg.data) < msg.step * msg.height:
        raise ImageError(
            f'image data of {len(msg.data)} bytes (step {msg.step}) does not fit '
            f'{msg.width}x{msg.height} {msg.encoding}'
        )
    buf = np.frombuffer(msg.data, dtype=np.uint8, count=msg.step * msg.height)
    rows = buf.reshape(msg.height, msg.step)[:, :row]
    if depth == 2:  # 16 bit: the high byte is the 8-bit value
        high = 0 if msg.is_bigendian else 1
        rows = np.ascontiguousarray(rows.reshape(msg.height, -1, 2)[:, :, high])
    pixels = rows.reshape(msg.height, msg.width, channels)
    code = _TO_BGR.get(encoding)
    if code is None:
        return np.ascontiguousarray(pixels)
    return cv2.cvtColor(np.ascontiguousarray(pixels if channels > 1 else pixels[:, :, 0]),
                        code)


def compressed_to_bgr(msg: CompressedImage) -> NDArray[np.uint8]:
    """sensor_msgs/CompressedImage (JPEG or PNG) -> (H, W, 3) uint8 BGR array."""
    if len(msg.data) == 0:
        raise ImageError('empty compressed image')
    image = cv2.imdecode(np.frombuffer(bytes(msg.data), dtype=np.uint8), cv2.IMREAD_COLOR)
    if image is None:
        raise ImageError(
            f'compressed image ({msg.format!r}, {len(msg.data)} bytes) does not decode'
        )
    return image


def bgr_to_image(image: NDArray[np.uint8], stamp: float | Time, frame_id: str) -> Image:
    """(H, W, 3) uint8 BGR array -> sensor_msgs/Image with encoding bgr8."""
    image = np.ascontiguousarray(image, dtype=np.uint8)
    stamp_msg = stamp if isinstance(stamp, Time) else seconds_to_stamp(float(stamp))
    msg = Image()
    msg.header = Header(stamp=stamp_msg, frame_id=frame_id)
    msg.height, msg.width = int(image.shape[0]), int(image.shape[1])
    msg.encoding = 'bgr8'
    msg.is_bigendian = 0
    msg.step = msg.width * 3
    msg.data = image.tobytes()
    return msg


# JPEG chroma subsampling: 4:2:0 (OpenCV's and libjpeg's default, what camera drivers and
# compressed_image_transport produce) or 4:4:4 (chroma at full resolution)
JPEG_CHROMA_SUBSAMPLING = ('420', '444')


def bgr_to_compressed(
    image: NDArray[np.uint8], stamp: float | Time, frame_id: str, quality: int = 90,
    chroma: str = '420',
) -> CompressedImage:
    """(H, W, 3) uint8 BGR array -> JPEG sensor_msgs/CompressedImage with ``chroma`` one of
    :data:`JPEG_CHROMA_SUBSAMPLING`."""
    params = [cv2.IMWRITE_JPEG_QUALITY, int(quality)]
    if chroma == '444':
        params += [cv2.IMWRITE_JPEG_SAMPLING_FACTOR, cv2.IMWRITE_JPEG_SAMPLING_FACTOR_444]
    elif chroma != '420':
        raise ImageError(f'JPEG chroma subsampling must be one of '
                         f'{", ".join(JPEG_CHROMA_SUBSAMPLING)}, got {chroma!r}')
    ok, buf = cv2.imencode('.jpg', image, params)
    if not ok:
        raise ImageError('JPEG encoding failed')
    stamp_msg = stamp if isinstance(stamp, Time) else seconds_to_stamp(float(stamp))
    msg = CompressedImage()
    msg.header = Header(stamp=stamp_msg, frame_id=frame_id)
    msg.format = 'jpeg'
    msg.data = buf.tobytes()
    return msg


def check_image_matches(image: NDArray[np.uint8], width: int, height: int, what: str) -> None:
    """Raise ImageError if ``image`` is not ``width`` x ``height`` (its camera info size)."""
    if image.shape[1] != width or image.shape[0] != height:
        raise ImageError(
            f'{what} image is {image.shape[1]}x{image.shape[0]} but its camera info says '
            f'{width}x{height}'
        )


# ----------------------------------------------------------------------------- camera info
def camera_info_to_camera(msg: CameraInfo) -> PinholeCamera:
    """sensor_msgs/CameraInfo -> PinholeCamera; CameraInfoError names a missing or bad field."""
    return PinholeCamera.from_camera_info_arrays(
        width=msg.width,
        height=msg.height,
        distortion_model=msg.distortion_model,
        d=list(msg.d),
        k=list(msg.k),
        r=list(msg.r),
        p=list(msg.p),
    )


def camera_to_camera_info(
    camera: PinholeCamera, frame_id: str, stamp: float | Time = 0.0
) -> CameraInfo:
    """PinholeCamera -> sensor_msgs/CameraInfo with ``frame_id`` (an optical frame)."""
    stamp_msg = stamp if isinstance(stamp, Time) else seconds_to_stamp(float(stamp))
    fields = camera.to_camera_info_arrays()
    msg = CameraInfo()
    msg.header = Header(stamp=stamp_msg, frame_id=frame_id)
    msg.width, msg.height = fields['width'], fields['height']
    msg.distortion_model = fields['distortion_model']
    msg.d, msg.k, msg.r, msg.p = fields['d'], fields['k'], fields['r'], fields['p']
    return msg


# ----------------------------------------------------------------------------- head joints
def joint_state_to_head(
    msg: JointState, pan_joint: str = 'head_pan', tilt_joint: str = 'head_tilt'
) -> tuple[float, float, float]:
    """``/head/joint_states`` -> (stamp_s, pan, tilt) radians; HeadStateError when a joint is
    missing or its position is not finite."""
    names = list(msg.name)
    positions = list(msg.position)
    values = []
    for joint in (pan_joint, tilt_joint):
        if joint not in names:
            raise HeadStateError(f'joint state has no {joint!r} (joints: {names})')
        i = names.index(joint)
        if i >= len(positions):
            raise HeadStateError(f'joint state has no position for {joint!r}')
        value = float(positions[i])
        if not math.isfinite(value):
            raise HeadStateError(f'joint state position of {joint!r} is {value}')
        values.append(value)
    return stamp_to_seconds(msg.header.stamp), values[0], values[1]


def head_to_joint_state(
    stamp: float | Time, pan: float, tilt: float, velocities: Sequence[float] | None = None
) -> JointState:
    """(pan, tilt) radians -> sensor_msgs/JointState with joints head_pan, head_tilt."""
    stamp_msg = stamp if isinstance(stamp, Time) else seconds_to_stamp(float(stamp))
    msg = JointState()
    msg.header = Header(stamp=stamp_msg, frame_id='head_base')
    msg.name = ['head_pan', 'head_tilt']
    msg.position = [float(pan), float(tilt)]
    if velocities is not None:
        msg.velocity = [float(v) for v in velocities]
    return msg


def head_command_to_msg(pan: float, tilt: float) -> Float64MultiArray:
    """[pan, tilt] -> ``/head_controller/commands`` (ros2_control forward command layout)."""
    msg = Float64MultiArray()
    msg.layout.dim = [MultiArrayDimension(label='head_pan,head_tilt', size=2, stride=2)]
    msg.data = [float(pan), float(tilt)]
    return msg


def msg_to_head_command(msg: Float64MultiArray) -> tuple[float, float]:
    """``/head_controller/commands`` -> (pan, tilt); HeadStateError if not 2 finite values."""
    data = [float(v) for v in msg.data]
    if len(data) != 2 or not all(math.isfinite(v) for v in data):
        raise HeadStateError(f'head command must be 2 finite values [pan, tilt], got {data}')
    return data[0], data[1]


# ----------------------------------------------------------------------------- attention
def salient_to_msg(name: str | None) -> String:
    """Salient object name (None = none) -> ``/attention/salient_object``."""
    return String(data=name or '')


def saliency_to_diagnostics(
    stamp: float | Time,
    saliency: Mapping[str, float],
    position_variance: Mapping[str, float],
    orientation_variance: Mapping[str, float],
    salient: str | None,
) -> DiagnosticArray:
    """Per-object saliency -> ``/attention/saliency`` (one DiagnosticStatus per object)."""
    stamp_msg = stamp if isinstance(stamp, Time) else seconds_to_stamp(float(stamp))
    out = DiagnosticArray()
    out.header = Header(stamp=stamp_msg, frame_id='world')
    for name in sorted(saliency):
        status = DiagnosticStatus()
        status.name = f'saliency/{name}'
        status.hardware_id = name
        is_salient = name == salient
        status.level = DiagnosticStatus.OK if is_salient else DiagnosticStatus.WARN
        status.message = 'salient' if is_salient else 'not salient'
        status.values = [
            KeyValue(key='saliency', value=f'{saliency[name]:.6g}'),
            KeyValue(key='position_variance', value=f'{position_variance.get(name, 0.0):.6g}'),
            KeyValue(key='orientation_variance',
                     value=f'{orientation_variance.get(name, 0.0):.6g}'),
            KeyValue(key='salient', value='true' if is_salient else 'false'),
        ]
        out.status.append(status)
    return out


def diagnostics_to_saliency(msg: DiagnosticArray) -> tuple[dict[str, float], str | None]:
    """``/attention/saliency`` -> ({object: saliency}, salient object or None)."""
    scores: dict[str, float] = {}
    salient = None
    for status in msg.status:
        values = {kv.key: kv.value for kv in status.values}
        name = status.hardware_id or status.name.removeprefix('saliency/')
        try:
            scores[name] = float(values.get('saliency', 'nan'))
        except ValueError:
            continue
        if values.get('salient') == 'true':
            salient = name
    return scores, salient
