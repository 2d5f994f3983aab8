import numpy as np
import pytest

from ts_human_model.errors import MocapFileError
from ts_human_model.mocap_io import read_c3d, read_qualisys_tsv, read_recording


def test_tennis_c3d_in_metres(data_dir):
    rec = read_c3d(data_dir / 'kinematics_tennis_serve.c3d')
    assert rec.source_unit == 'm' and rec.rate_hz == 50.0
    assert rec.positions.shape == (1092, 39, 3)
    assert 'Derrick:LFHD' in rec.labels
    head = rec.positions[:, rec.labels.index('Derrick:LFHD'), 2]
    assert 1.3 < np.nanmedian(head) < 2.0  # metres, z up


def test_c3d_in_millimetres_is_converted(data_dir):
    rec = read_c3d(data_dir / 'markers_analogs.c3d')
    assert rec.source_unit == 'mm' and rec.positions.shape == (580, 51, 3)
    assert len(rec.labels) == 51 and rec.labels[0] == 'boite:gauche_ext'
    finite = rec.positions[np.isfinite(rec.positions)]
    assert np.abs(finite).max() < 5.0  # metres, not millimetres
    assert np.isnan(rec.positions).any()  # invalid samples are NaN


def test_same_points_in_mm_and_m_files_agree(tmp_path):
    ezc3d = pytest.importorskip('ezc3d')
    xyz = np.random.default_rng(0).uniform(-1, 1, (3, 2, 10))
    paths = {}
    for unit, scale in (('mm', 1000.0), ('m', 1.0)):
        c = ezc3d.c3d()
        c['parameters']['POINT']['RATE']['value'] = [100.0]
        c['parameters']['POINT']['LABELS']['value'] = ('A', 'B')
        pts = np.ones((4, 2, 10))
        pts[:3] = xyz * scale
        c['data']['points'] = pts
        c.add_parameter('POINT', 'UNITS', [unit])
        paths[unit] = tmp_path / f'{unit}.c3d'
        c.write(str(paths[unit]))
    a, b = read_c3d(paths['mm']), read_c3d(paths['m'])
    assert a.source_unit == 'mm' and b.source_unit == 'm'
    assert np.allclose(a.positions, b.positions, atol=1e-6)
    assert np.allclose(b.positions, xyz.transpose(2, 1, 0), atol=1e-6)


def test_qualisys_tsv(data_dir):
    rec = read_qualisys_tsv(data_dir / 'recording.tsv')
    assert rec.rate_hz == 100.0 and rec.positions.shape == (6000, 21, 3)
    assert rec.labels[0] == 'hand_top' and rec.labels[-1] == 'pillow_right'
    assert np.isnan(rec.positions).any()  # 0.000 samples became NaN
    assert not (rec.positions == 0.0).all(axis=2).any()
    assert np.nanmax(np.abs(rec.positions)) < 5.0


@pytest.mark.parametrize('content,match', [
    (b'', 'empty'),
    (b'not a c3d file at all', 'C3D'),
])
def test_bad_c3d_files(tmp_path, content, match):
    path = tmp_path / 'bad.c3d'
    path.write_bytes(content)
    with pytest.raises(MocapFileError, match=match) as err:
        read_c3d(path)
    assert '\n' not in str(err.value)


def test_bad_tsv_and_unknown_types(tmp_path):
    empty = tmp_path / 'e.tsv'
    empty.write_text('')
    with pytest.raises(MocapFileError, match='empty'):
        read_qualisys_tsv(empty)
    header_only = tmp_path / 'h.tsv'
    header_only.write_text('NO_OF_FRAMES\t0\nFREQUENCY\t100\nMARKER_NAMES\ta\tb\n')
    with pytest.raises(MocapFileError, match='no data rows'):
        read_qualisys_tsv(header_only)
    nan_rows = tmp_path / 'n.tsv'
    nan_rows.write_text('FREQUENCY\t100\nMARKER_NAMES\ta\nnan\tnan\tnan\n1\t2\t3\n')
    rec = read_qualisys_tsv(nan_rows)
    assert np.isnan(rec.positions[0]).all()
    assert np.allclose(rec.positions[1, 0], [0.001, 0.002, 0.003])
    with pytest.raises(MocapFileError, match='unknown file type'):
        read_recording(tmp_path / 'x.trc')
    with pytest.raises(MocapFileError, match='no such file'):
        read_c3d(tmp_path / 'missing.c3d')
