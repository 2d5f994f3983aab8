import numpy as np

from ts_human_model.crosscheck import POSTURES, cross_check


def test_arm_gravity_moments_agree_with_human_description_within_20_percent(model):
    rows = cross_check(model)
    assert len(rows) == len(POSTURES)
    checked = 0
    for r in rows:
        for ratio in (r.shoulder_ratio, r.elbow_ratio):
            if np.isfinite(ratio):
                assert 0.8 <= ratio <= 1.2, r
                checked += 1
    assert checked >= 12
    # the moments are physical: straight arm sideways = forward, hanging forearm moment = elbow's
    by_name = {r.posture: r for r in rows}
    a, f = by_name['abducted 90 deg, straight'], by_name['flexed 90 deg, straight']
    assert abs(a.shoulder_ours - f.shoulder_ours) < 1e-6
    assert by_name['flexed 90 deg, forearm up'].elbow_ours < 1e-6
