import subprocess
import sys

import numpy as np
import pytest

from ts_human_model.c3d_to_bag import main
from ts_human_model.conversions import markers_to_frame
from ts_human_model.mocap_io import read_c3d, read_qualisys_tsv
from ts_rosbag import deserialize, open_bag


def _read_back(path):
    """(stamp ns, CDR bytes, type) of every /mocap/markers message; decode only what is checked."""
    with open_bag(path) as bag:
        return [(t, cdr, msgtype) for _topic, t, cdr, msgtype in
                bag.raw_messages(['/mocap/markers'])]


@pytest.mark.parametrize('name', ['kinematics_tennis_serve.c3d', 'markers_analogs.c3d'])
def test_every_frame_and_label_in_metres(data_dir, tmp_path, name, capsys):
    out = tmp_path / 'bag'
    assert main([str(data_dir / name), str(out)]) == 0
    assert 'frames' in capsys.readouterr().out
    rec = read_c3d(data_dir / name)
    messages = _read_back(out)
    assert len(messages) == rec.n_frames
    stamps = np.array([m[0] for m in messages]) * 1e-9
    assert np.allclose(np.diff(stamps), 1.0 / rec.rate_hz, atol=1e-6)
    seen = set()
    for k in (0, rec.n_frames // 2, rec.n_frames - 1):
        t, labels, xyz = markers_to_frame(deserialize(messages[k][1], messages[k][2]))
        assert t == pytest.approx(stamps[k])
        visible = [i for i, lb in enumerate(rec.labels) if np.isfinite(rec.positions[k, i]).all()]
        assert labels == [rec.labels[i] for i in visible]  # every visible label, as recorded
        assert np.allclose(xyz, rec.positions[k, visible], atol=1e-9)  # metres
        seen.update(labels)
    assert all(':' in label for label in seen)  # the subject prefix is kept


def test_qualisys_tsv_and_demonstration_index(data_dir, tmp_path):
    # the first 500 frames of the real export (the reader itself is tested on the whole file)
    lines = (data_dir / 'recording.tsv').read_text().splitlines(keepends=True)
    start = next(i for i, line in enumerate(lines) if line.startswith('Frame')) + 1
    short = tmp_path / 'short.tsv'
    short.write_text(''.join(lines[:start + 500]))
    out = tmp_path / 'tsv'
    assert main([str(short), str(out), '--demonstration', '3']) == 0
    rec = read_qualisys_tsv(short)
    assert rec.n_frames == 500
    with open_bag(out) as bag:
        assert bag.topics['/mocap/markers'].count == rec.n_frames
        index = [msg.data for _topic, _t, msg in bag.messages(['/demonstration/index'])]
    assert index == [3, -1]


@pytest.mark.parametrize('setup,match', [
    (lambda p: None, 'no such file'),
    (lambda p: p.write_bytes(b''), 'empty'),
    (lambda p: p.write_bytes(b'\x00' * 600), 'C3D'),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, setup, match):
    src = tmp_path / 'in.c3d'
    setup(src)
    result = subprocess.run([sys.executable, '-m', 'ts_human_model.c3d_to_bag', str(src),
                             str(tmp_path / 'out')], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert len(result.stderr.strip().splitlines()) == 1 and match in result.stderr
    assert 'Traceback' not in result.stderr


def test_existing_output_is_not_overwritten(data_dir, tmp_path, capsys):
    out = tmp_path / 'exists'
    out.mkdir()
    assert main([str(data_dir / 'kinematics_tennis_serve.c3d'), str(out)]) == 2
    assert 'exists' in capsys.readouterr().err
