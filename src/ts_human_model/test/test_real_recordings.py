"""The human model on the real recordings (test data copied from ../shared/data/mocap)."""

import numpy as np
import pytest

from ts_human_model.mocap_io import read_c3d
from ts_human_model.pipeline import HumanModelPipeline


@pytest.mark.parametrize('file,map_name,max_median_mm', [
    ('kinematics_tennis_serve.c3d', 'plug_in_gait_upper_body', 25.0),
    ('markers_analogs.c3d', 'pyomeca_right_arm', 25.0),
])
def test_calibrated_ik_fits_real_markers(data_dir, model, file, map_name, max_median_mm):
    rec = read_c3d(data_dir / file)
    pipeline = HumanModelPipeline(model, map_name)
    frames = np.array([pipeline.targets(rec.labels, rec.positions[k]) for k in range(0, 100, 2)])
    pipeline.ik.calibrate(frames)
    seq = pipeline.process_recording(rec, 0, 200)
    assert not seq.held.any()
    assert np.nanmedian(seq.residual_rms) * 1e3 < max_median_mm
    for side in ('left', 'right'):
        assert np.all(np.isfinite(seq.effort[side])) and np.all(seq.discomfort[side] >= 0)


def test_tennis_serve_raises_effort(data_dir, model):
    rec = read_c3d(data_dir / 'kinematics_tennis_serve.c3d')
    seq = HumanModelPipeline(model).process_recording(rec, 0, 220)  # standing, then serve 1
    t = seq.times
    standing = seq.effort['right'][t < 2.0].mean()
    assert seq.effort['right'][(t > 3.0) & (t < 4.4)].max() > 5 * standing
