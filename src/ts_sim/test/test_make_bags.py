"""make_bags writes readable, deterministic bags with the agreed topics and layouts."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pytest

from ts_rosbag import open_bag
from ts_sim.make_bags import TOPICS, main, write_scenario_bag
from ts_sim.scenario import load_scenario
from ts_tracker.conversions import (
    camera_info_to_camera,
    compressed_to_bgr,
    joint_state_to_head,
    markers_to_observations,
)


def _digest(folder: Path) -> str:
    h = hashlib.sha256()
    for p in sorted(folder.rglob('*')):
        if p.is_file():
            h.update(p.name.encode())
            h.update(p.read_bytes())
    return h.hexdigest()


@pytest.fixture(scope='module')
def small_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp('bags') / 'leapfrog'
    write_scenario_bag(load_scenario('leapfrog'), out, seed=3, rate_hz=5.0, n_demonstrations=2)
    return out


def test_small_bag_is_readable_with_the_agreed_topics(small_bag: Path) -> None:
    assert (small_bag / 'scenario.yaml').read_text() == load_scenario('leapfrog').to_yaml()
    with open_bag(small_bag) as bag:
        assert set(bag.topics) == set(TOPICS)
        assert bag.topics['/stereo/left/camera_info'].qos.durability == 'transient_local'
        counts = {name: info.count for name, info in bag.topics.items()}
        frames = counts['/stereo/left/image_raw/compressed']
        assert frames == counts['/stereo/right/image_raw/compressed'] == counts['/sim/ground_truth']
        assert counts['/head/joint_states'] == 2 * frames
        indices, heads, truth_stamps, image_stamps = [], [], [], []
        for topic, t_ns, msg in bag.messages():
            if topic == '/demonstration/index':
                indices.append(msg.data)
            elif topic == '/head/joint_states':
                heads.append(joint_state_to_head(msg)[1:])
            elif topic == '/sim/ground_truth':
                stamp, obs = markers_to_observations(msg)
                assert set(obs) == {'red', 'green'}
                assert msg.markers[0].header.frame_id == 'world'
                truth_stamps.append(stamp)
            elif topic == '/stereo/left/image_raw/compressed':
                image = compressed_to_bgr(msg)
                assert image.shape == (480, 640, 3)
                image_stamps.append(msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec)
                assert msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec == t_ns
            elif topic == '/stereo/right/camera_info':
                camera = camera_info_to_camera(msg)
                assert camera.Tx < 0.0
    assert indices == [-1, 0, -1, 1, -1]
    np.testing.assert_allclose(truth_stamps, image_stamps, atol=1e-6)
    pans = np.array(heads)[:, 0]
    assert np.ptp(pans) > 0.05  # the head moves while the teacher demonstrates


def test_bags_are_deterministic(small_bag: Path, tmp_path: Path) -> None:
    again = tmp_path / 'leapfrog'
    write_scenario_bag(load_scenario('leapfrog'), again, seed=3, rate_hz=5.0, n_demonstrations=2)
    assert _digest(again) == _digest(small_bag)


def test_cli_writes_full_resolution_chroma_on_request(tmp_path: Path) -> None:
    assert main(['--out', str(tmp_path), '--scenario', 'place', '--rate', '2', '--demos', '1',
                 '--chroma', '444']) == 0
    with open_bag(tmp_path / 'place') as bag:
        msg = next(m for c, _, m in bag.messages(['/stereo/left/image_raw/compressed']))
    data = bytes(msg.data)
    # the start-of-frame segment's luma sampling factor: 0x11 is 4:4:4 (4:2:0 has 0x22)
    sof = next(i for i in range(2, len(data) - 1) if data[i] == 0xFF and data[i + 1] == 0xC0)
    assert data[sof + 11] == 0x11


def test_cli_bad_input_is_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    assert main(['--out', str(tmp_path / 'missing')]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'does not exist' in err[0]
    assert main(['--out', str(tmp_path), '--scenario', 'nope']) == 2
    assert 'not found' in capsys.readouterr().err
    (tmp_path / 'place').mkdir()
    assert main(['--out', str(tmp_path), '--scenario', 'place']) == 2
    assert '--force' in capsys.readouterr().err
    assert main(['--out', str(tmp_path), '--quality', '0']) == 2
