import numpy as np
import pytest

from ts_human_model.errors import MarkerMapError
from ts_human_model.ik import IKSettings, MarkerIK
from ts_human_model.markers import load_marker_map


def _target_posture(model, **angles):
    q = model.configuration(position=(1.0, 0.2, model.body.pelvis_height_m), yaw=np.pi)
    return model.set_angles(q, angles)


@pytest.mark.parametrize('map_name', ['plug_in_gait_upper_body', 'paper_relative'])
def test_markers_generated_from_the_model_are_fitted(model, map_name):
    ik = MarkerIK(model, load_marker_map(map_name))
    qt = _target_posture(model, r_shoulder_flexion=1.2, r_elbow_flexion=1.0,
                         l_shoulder_abduction=1.4, lumbar_flexion=0.2)
    result = ik.solve(ik.marker_positions(qt))
    assert not result.held
    assert result.residual_rms < 1e-3
    assert np.all(result.q[7:] >= model.lower - 1e-12)
    assert np.all(result.q[7:] <= model.upper + 1e-12)


def test_warm_started_tracking_of_a_moving_arm(model):
    ik = MarkerIK(model, load_marker_map())
    rms, elbow_err = [], []
    for k in range(100):  # 1 s at 100 Hz, the arm raised sideways and bent
        s = k / 99
        qt = _target_posture(model, r_shoulder_abduction=0.1 + 1.3 * s, r_elbow_flexion=0.2 + s)
        r = ik.solve(ik.marker_positions(qt))
        assert r.iterations <= ik.settings.iterations or k == 0
        rms.append(r.residual_rms)
        elbow_err.append(abs(r.q[model.v_index['r_elbow_flexion'] + 1] - (0.2 + s)))
    assert np.median(rms) < 2e-3
    assert np.max(elbow_err[10:]) < np.radians(3)


def test_missing_markers_hold_the_last_solution(model):
    ik = MarkerIK(model, load_marker_map(), IKSettings(min_markers=6))
    qt = _target_posture(model, r_elbow_flexion=1.0)
    targets = ik.marker_positions(qt)
    first = ik.solve(targets)
    occluded = np.full_like(targets, np.nan)
    occluded[:3] = targets[:3]
    held = ik.solve(occluded)
    assert held.held and held.n_markers == 3
    assert np.array_equal(held.q, first.q)
    assert np.all(np.isnan(held.residuals))
    # a few NaN markers only: solved from the rest
    partial = targets.copy()
    partial[[0, 5, 9]] = np.nan
    r = ik.solve(partial)
    assert not r.held and r.n_markers == len(targets) - 3
    assert np.isnan(r.residuals[[0, 5, 9]]).all()


def test_wrong_target_shape_is_an_error(model):
    ik = MarkerIK(model, load_marker_map())
    with pytest.raises(MarkerMapError, match='targets'):
        ik.solve(np.zeros((3, 3)))


def test_null_space_keeps_the_hand_out_of_the_trunk(model):
    """Only the hand marker of the right arm is seen and it sits at the belly: the redundant
    elbow is moved by the collision term so that the capsules keep clear."""
    mm = load_marker_map()
    qt = _target_posture(model, r_shoulder_flexion=0.3, r_elbow_flexion=1.9,
                         r_shoulder_rotation=1.2)
    with_avoidance = MarkerIK(model, mm, IKSettings(collision_gain=3.0, collision_margin=0.02))
    without = MarkerIK(model, mm, IKSettings(collision_gain=0.0))
    targets = with_avoidance.marker_positions(qt)
    hidden = [mm.labels.index(n) for n in ('RUPA', 'RELB', 'RFRM', 'RWRA', 'RWRB')]
    targets[hidden] = np.nan
    a = b = None
    for _ in range(40):
        a = with_avoidance.solve(targets)
        b = without.solve(targets)
    assert b.clearance < 0.0
    assert a.clearance > b.clearance + 0.01
    assert a.residuals[mm.labels.index('RFIN')] < 0.01  # the hand still reaches its marker


def test_calibration_recovers_subject_marker_offsets(model):
    truth = MarkerIK(model, load_marker_map())
    rng = np.random.default_rng(4)
    truth.points.offsets += rng.normal(0, 0.02, truth.points.offsets.shape)  # the subject
    frames = np.array([truth.marker_positions(_target_posture(
        model, r_elbow_flexion=0.3 + 0.01 * k, l_shoulder_abduction=0.2)) for k in range(20)])
    ik = MarkerIK(model, load_marker_map())
    before = ik.solve(frames[0]).residual_rms
    ik.calibrate(frames)
    after = ik.solve(frames[0]).residual_rms
    assert before > 0.01
    assert after < 0.3 * before


@pytest.mark.parametrize('kwargs', [{'iterations': 0}, {'damping': 0.0}, {'min_markers': 0}])
def test_bad_ik_settings(kwargs):
    from ts_human_model.errors import ModelError

    with pytest.raises(ModelError):
        IKSettings(**kwargs)
