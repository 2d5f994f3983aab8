"""Offline tracking of a small synthetic image bag (the path ts_select uses), with bad input."""

from __future__ import annotations

import numpy as np
import pytest

from ts_tracker.errors import BagInputError, HeadStateError, ImageError
from ts_tracker.offline import TrackedBag, track_bag
from ts_tracker.synthetic import write_synthetic_bag

EPOCH = 1_000_000_000_000


def test_track_bag_gives_tracks_salient_object_and_segments(tmp_path) -> None:
    bag = tmp_path / 'bag'
    write_synthetic_bag(bag)
    result = track_bag(bag)
    assert len(result.frames) == 45
    assert not result.dropped
    truth = dict(result.ground_truth)
    errors = [np.linalg.norm(obs[n][0] - truth[t][n][0]) for t, obs in result.frames for n in obs]
    assert len(errors) == 90
    assert float(np.sqrt(np.mean(np.square(errors)))) < 0.005
    assert [s.index for s in result.segments] == [0]
    assert result.segments[0].start_s == pytest.approx(EPOCH * 1e-9 + 1.5, abs=0.07)
    assert result.salient_at(EPOCH * 1e-9 + 0.3) is None
    assert result.salient_per_segment() == {0: 'red'}


def test_bad_image_in_a_bag_is_dropped_and_counted(tmp_path) -> None:
    bag = tmp_path / 'bag'
    write_synthetic_bag(bag, frames=10, bad_frame=4)
    result = track_bag(bag)
    assert len(result.frames) == 9
    assert sum(result.dropped.values()) == 1
    assert 'left image is 320x240 but its camera info says 640x480' in next(iter(result.dropped))


def test_bag_without_camera_info_is_refused(tmp_path) -> None:
    bag = tmp_path / 'bag'
    write_synthetic_bag(bag, frames=2, with_info=False)
    with pytest.raises(BagInputError, match='no camera info topic'):
        track_bag(bag)


def test_missing_bag_is_a_one_line_error(tmp_path) -> None:
    with pytest.raises(BagInputError):
        track_bag(tmp_path / 'nothing')


def test_ts_track_cli_evaluates_and_refuses_bad_input(tmp_path) -> None:
    import subprocess
    import sys

    bag = tmp_path / 'bag'
    write_synthetic_bag(bag, frames=20)
    ok = subprocess.run([sys.executable, '-m', 'ts_tracker.track_cli', str(bag), '--evaluate',
                         '--csv', str(tmp_path / 'tracks.csv')],
                        capture_output=True, text=True, timeout=120, check=False)
    assert ok.returncode == 0, ok.stderr
    assert '20 stereo pairs tracked' in ok.stdout and 'rmse_mm' in ok.stdout
    assert (tmp_path / 'tracks.csv').read_text().count('\n') == 1 + 40
    bad = subprocess.run([sys.executable, '-m', 'ts_tracker.track_cli', str(tmp_path / 'none')],
                         capture_output=True, text=True, timeout=60, check=False)
    assert bad.returncode == 2
    assert bad.stderr.startswith('ts_track: ') and bad.stderr.count('\n') == 1


def test_dropped_inputs_are_counted_by_kind_under_their_first_full_message() -> None:
    result = TrackedBag()
    result.count_dropped(HeadStateError('pair at t=1.067 dropped: one head joint state only'))
    result.count_dropped(HeadStateError('pair at t=2.133 dropped: one head joint state only'))
    result.count_dropped(ImageError('left image is 320x240 but its camera info says 640x480'))
    assert result.dropped == {'pair at t=1.067 dropped: one head joint state only': 2,
                              'left image is 320x240 but its camera info says 640x480': 1}
