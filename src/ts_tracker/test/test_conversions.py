"""Round trips and bad input of ts_tracker.conversions (no DDS)."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest
from sensor_msgs.msg import CameraInfo, Image, JointState
from visualization_msgs.msg import MarkerArray

from ts_tracker import conversions as conv
from ts_tracker.camera_model import StereoRig
from ts_tracker.errors import CameraInfoError, HeadStateError, ImageError
from ts_tracker.geometry import axis_to_quaternion, quaternion_to_axis


def test_markers_round_trip_keeps_names_poses_and_stamp() -> None:
    obs = {
        'red': (np.array([1.0, 0.2, 0.8]), axis_to_quaternion(np.array([0.0, 0.3, 1.0]))),
        'blue': (np.array([1.2, -0.3, 0.75]), np.array([0.0, 0.0, 0.0, 1.0])),
    }
    msg = conv.observations_to_markers(12.25, obs)
    assert [m.ns for m in msg.markers] == ['blue', 'red']
    assert msg.markers[0].header.frame_id == 'world'
    assert msg.markers[0].id == conv.object_id('blue')
    stamp, back = conv.markers_to_observations(msg)
    assert stamp == pytest.approx(12.25)
    for name, (p, q) in obs.items():
        np.testing.assert_allclose(back[name][0], p)
        np.testing.assert_allclose(back[name][1], q / np.linalg.norm(q), atol=1e-12)


def test_markers_skip_non_finite_and_empty_array_has_nan_stamp() -> None:
    msg = conv.observations_to_markers(1.0, {'red': (np.array([math.nan, 0, 0]),
                                                     np.array([0.0, 0, 0, 1]))})
    _, back = conv.markers_to_observations(msg)
    assert back == {}
    stamp, back = conv.markers_to_observations(MarkerArray())
    assert math.isnan(stamp) and back == {}


def test_axis_quaternion_minimal_rotation() -> None:
    for axis in ([0, 0, 1], [1, 0, 0], [0.3, -0.4, 0.8], [0, 0, -1]):
        a = np.asarray(axis, float) / np.linalg.norm(axis)
        np.testing.assert_allclose(quaternion_to_axis(axis_to_quaternion(a)), a, atol=1e-12)


@pytest.mark.parametrize('encoding', ['rgb8', 'bgr8', 'mono8'])
def test_image_decodes_to_bgr(encoding: str) -> None:
    rng = np.random.default_rng(0)
    bgr = rng.integers(0, 255, (4, 6, 3), dtype=np.uint8)
    msg = Image(width=6, height=4, encoding=encoding)
    if encoding == 'rgb8':
        msg.data = bgr[:, :, ::-1].tobytes()
        msg.step = 18
    elif encoding == 'bgr8':
        msg.data = bgr.tobytes()
        msg.step = 18
    else:
        msg.data = bgr[:, :, 0].tobytes()
        msg.step = 6
    out = conv.image_to_bgr(msg)
    assert out.shape == (4, 6, 3)
    if encoding != 'mono8':
        np.testing.assert_array_equal(out, bgr)


def test_bad_images_raise_named_errors() -> None:
    with pytest.raises(ImageError, match='empty'):
        conv.image_to_bgr(Image())
    with pytest.raises(ImageError, match='encoding'):
        conv.image_to_bgr(Image(width=2, height=2, step=8, encoding='32FC1', data=bytes(16)))
    with pytest.raises(ImageError, match='does not fit'):
        conv.image_to_bgr(Image(width=4, height=4, step=12, encoding='rgb8', data=bytes(20)))
    with pytest.raises(ImageError, match='camera info says'):
        conv.check_image_matches(np.zeros((10, 20, 3), np.uint8), 640, 480, 'left')


def test_compressed_round_trip() -> None:
    bgr = np.full((48, 64, 3), (30, 200, 90), np.uint8)
    msg = conv.bgr_to_compressed(bgr, 1.5, 'camera_left')
    out = conv.compressed_to_bgr(msg)
    assert out.shape == bgr.shape
    assert np.abs(out.astype(int) - bgr).max() < 6


def jpeg_sampling_factors(data: bytes) -> list[int]:
    """The (horizontal << 4 | vertical) sampling factor of each component in a baseline or
    progressive JPEG's start-of-frame segment."""
    i = 2
    while i < len(data):
        marker, length = data[i + 1], int.from_bytes(data[i + 2:i + 4], 'big')
        if marker in (0xC0, 0xC1, 0xC2):
            count = data[i + 9]
            return [data[i + 11 + 3 * k] for k in range(count)]
        i += 2 + length
    raise AssertionError('no start-of-frame segment')


def test_compressed_chroma_subsampling() -> None:
    # 4:2:0: luma sampled 2x2 per chroma sample; 4:4:4: all at full resolution
    bgr = np.random.default_rng(0).integers(0, 256, (48, 64, 3), dtype=np.uint8)
    assert jpeg_sampling_factors(bytes(conv.bgr_to_compressed(bgr, 0.0, 'c').data)) == [
        0x22, 0x11, 0x11]
    full = conv.bgr_to_compressed(bgr, 0.0, 'c', 90, '444')
    assert jpeg_sampling_factors(bytes(full.data)) == [0x11, 0x11, 0x11]
    # full-resolution chroma keeps a 1 px colour stripe's hue where 4:2:0 spreads it
    stripes = np.full((48, 64, 3), 128, np.uint8)
    stripes[:, 31] = (0, 0, 255)
    errors = [np.abs(conv.compressed_to_bgr(conv.bgr_to_compressed(stripes, 0.0, 'c', 90, c))
                     .astype(int) - stripes)[:, 31].mean() for c in ('420', '444')]
    assert errors[1] < 0.5 * errors[0]
    with pytest.raises(ImageError, match="one of 420, 444, got '422'"):
        conv.bgr_to_compressed(bgr, 0.0, 'c', 90, '422')


def test_camera_info_round_trip_and_missing_values() -> None:
    rig = StereoRig.default()
    msg = conv.camera_to_camera_info(rig.right, 'camera_right', 3.0)
    camera = conv.camera_info_to_camera(msg)
    np.testing.assert_allclose(camera.P, rig.right.P)
    np.testing.assert_allclose(camera.D, rig.right.D)
    assert msg.header.frame_id == 'camera_right'
    with pytest.raises(CameraInfoError):
        conv.camera_info_to_camera(CameraInfo())



def test_camera_info_with_a_rational_polynomial_lens() -> None:
    msg = conv.camera_to_camera_info(StereoRig.default().left, 'camera_left', 1.0)
    msg.distortion_model = 'rational_polynomial'
    msg.d = [2.1, 0.9, 0.0004, -0.0003, 0.03, 2.4, 1.5, 0.15]
    camera = conv.camera_info_to_camera(msg)
    assert camera.distortion_model == 'rational_polynomial' and camera.D.size == 8
    np.testing.assert_allclose(conv.camera_to_camera_info(camera, 'camera_left', 1.0).d, msg.d)
    msg.distortion_model = 'equidistant'
    with pytest.raises(CameraInfoError, match="'equidistant' is not supported"):
        conv.camera_info_to_camera(msg)

def test_joint_state_rejects_nan_and_missing_joint() -> None:
    stamp, pan, tilt = conv.joint_state_to_head(conv.head_to_joint_state(2.0, 0.1, -0.2))
    assert (stamp, pan, tilt) == (pytest.approx(2.0), pytest.approx(0.1), pytest.approx(-0.2))
    with pytest.raises(HeadStateError, match='nan'):
        conv.joint_state_to_head(conv.head_to_joint_state(2.0, math.nan, 0.0))
    with pytest.raises(HeadStateError, match='head_tilt'):
        conv.joint_state_to_head(JointState(name=['head_pan'], position=[0.0]))


def test_saliency_diagnostics_round_trip() -> None:
    msg = conv.saliency_to_diagnostics(3.0, {'red': 0.9, 'blue': 0.1}, {'red': 1e-3},
                                       {'red': 0.2}, 'red')
    assert [s.name for s in msg.status] == ['saliency/blue', 'saliency/red']
    scores, salient = conv.diagnostics_to_saliency(msg)
    assert salient == 'red' and scores['red'] == pytest.approx(0.9)


def test_head_command_layout() -> None:
    assert conv.msg_to_head_command(conv.head_command_to_msg(0.1, 0.2)) == (0.1, 0.2)


@pytest.mark.parametrize('pattern', ['rggb', 'bggr', 'gbrg', 'grbg'])
def test_bayer_images_are_demosaiced_with_their_pattern(pattern: str) -> None:
    # a camera's raw colour filter array of a flat colour: every interior pixel must come back
    # as that colour (a pattern read as another would swap red and blue)
    bgr = np.array([30, 120, 200], np.uint8)
    channel = {'b': 0, 'g': 1, 'r': 2}
    raw = np.empty((8, 10), np.uint8)
    for dy in (0, 1):
        for dx in (0, 1):
            raw[dy::2, dx::2] = bgr[channel[pattern[2 * dy + dx]]]
    out = conv.image_to_bgr(Image(width=10, height=8, step=10, encoding=f'bayer_{pattern}8',
                                  data=raw.tobytes()))
    assert out.shape == (8, 10, 3)
    np.testing.assert_allclose(out[2:-2, 2:-2].reshape(-1, 3), np.tile(bgr, (24, 1)), atol=1)


@pytest.mark.parametrize('encoding, packed', [('yuv422', 'UYVY'), ('yuv422_yuy2', 'YUY2')])
def test_packed_yuv422_images_decode(encoding: str, packed: str) -> None:
    bgr = np.zeros((4, 8, 3), np.uint8)
    bgr[:, :4] = (30, 120, 200)
    bgr[:, 4:] = (200, 60, 20)
    yuv = cv2.cvtColor(bgr, getattr(cv2, f'COLOR_BGR2YUV_{packed}'))  # (4, 8, 2)
    out = conv.image_to_bgr(Image(width=8, height=4, step=16, encoding=encoding,
                                  data=yuv.tobytes()))
    np.testing.assert_allclose(out.astype(int), bgr.astype(int), atol=4)
    with pytest.raises(ImageError, match='odd width'):
        conv.image_to_bgr(Image(width=7, height=4, step=14, encoding=encoding,
                                data=bytes(56)))


@pytest.mark.parametrize('bigendian', [False, True])
def test_16_bit_images_keep_their_high_byte(bigendian: bool) -> None:
    rng = np.random.default_rng(1)
    bgr = rng.integers(0, 255, (3, 5, 3), dtype=np.uint8)
    wide = (bgr[:, :, ::-1].astype(np.uint16) * 257).astype('>u2' if bigendian else '<u2')
    out = conv.image_to_bgr(Image(width=5, height=3, step=30, encoding='rgb16',
                                  is_bigendian=bigendian, data=wide.tobytes()))
    np.testing.assert_array_equal(out, bgr)
