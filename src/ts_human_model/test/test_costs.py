import numpy as np
import pinocchio as pin
import pytest

from ts_human_model.costs import CostModel, CostSettings


@pytest.fixture(scope='module')
def costs(model):
    return CostModel(model)


def test_effort_equals_generalized_gravity_on_arm_joints(model, costs):
    rng = np.random.default_rng(0)
    data = model.model.createData()
    for _ in range(20):
        q = model.configuration(position=rng.normal(0, 1, 3), yaw=rng.uniform(-3, 3))
        q[3:7] = pin.Quaternion(pin.exp3(rng.normal(0, 0.3, 3))).coeffs()
        q[7:] = rng.uniform(model.lower, model.upper)
        g = pin.computeGeneralizedGravity(model.model, data, q)
        for side in ('left', 'right'):
            M = costs.effort_torque(q, side)  # eq. 9 with S of eq. 11
            assert np.allclose(M, g[model.arm_v[side]], atol=1e-9)
            assert costs.effort(q, side) == pytest.approx(float(g[model.arm_v[side]] @
                                                               g[model.arm_v[side]]))  # eq. 10


def test_effort_is_low_hanging_and_high_abducted(model, costs):
    rest = model.configuration()
    out = model.set_angles(rest, {'l_shoulder_abduction': np.pi / 2, 'l_elbow_flexion': 0.0})
    assert costs.effort(out, 'left') > 20 * costs.effort(rest, 'left')
    assert costs.effort(out, 'right') == pytest.approx(costs.effort(rest, 'right'))
    # the static torque of a horizontal straight arm: m g (lever arms) from the segment table
    lever = (costs.model.segment_mass('l_upper_arm') * 0.5772 * model.body.lengths['upper_arm']
             + costs.model.segment_mass('l_forearm_distal') * (model.body.lengths['upper_arm'] +
                                                             0.4574 * model.body.lengths['forearm'])
             + costs.model.segment_mass('l_hand') * (model.body.lengths['upper_arm'] +
                                                     model.body.lengths['forearm'] +
                                                     0.79 * model.body.lengths['hand']))
    M = costs.effort_torque(out, 'left')
    assert np.linalg.norm(M) == pytest.approx(9.81 * lever, rel=0.02)


def test_discomfort_equations_12_13(model, costs):
    rest = model.configuration()
    assert costs.discomfort(rest, 'left') == 0.0
    names = model.arm_joint_names['left']
    i = names.index('l_shoulder_flexion')
    lo, hi = model.lower[model.v_index['l_shoulder_flexion'] - 6], model.upper[
        model.v_index['l_shoulder_flexion'] - 6]
    q0 = model.rest[model.v_index['l_shoulder_flexion'] - 6]
    for value, expected in [(hi, 1.0), (lo, 1.0), (q0 + 0.5 * (hi - q0), 0.25),
                            (q0 - 0.5 * (q0 - lo), 0.25), (hi + 1.0, 1.0)]:
        q = model.set_angles(rest, {'l_shoulder_flexion': value})
        terms = costs.discomfort_terms(q, 'left')
        assert terms[i] == pytest.approx(expected)
        assert costs.discomfort(q, 'left') == pytest.approx(expected)
        assert costs.discomfort(q, 'right') == 0.0
    # every joint at its upper limit: one per joint (eq. 13)
    q = model.set_angles(rest, {n: model.upper[model.v_index[n] - 6] for n in names})
    assert costs.discomfort(q, 'left') == pytest.approx(len(names))


def test_combined_cost_and_importance_threshold(model):
    costs = CostModel(model, CostSettings(important_threshold=0.25))
    rest = model.configuration()
    tiring = model.set_angles(rest, {'l_shoulder_abduction': np.pi / 2, 'l_elbow_flexion': 0.0})
    c = costs.arm_costs(tiring, static={'left': True, 'right': True})
    assert c['left'].important and not c['right'].important
    assert c['left'].combined > 0.25 > c['right'].combined
    moving = costs.arm_costs(tiring, static={'left': False, 'right': False})
    assert not moving['left'].important  # only a still arm is judged by its posture


@pytest.mark.parametrize('kwargs', [{'effort_weight': -1.0}, {'important_threshold': 0.0},
                                    {'static_speed': -0.1},
                                    {'effort_weight': 0.0, 'discomfort_weight': 0.0}])
def test_bad_cost_settings(kwargs):
    from ts_human_model.errors import ModelError

    with pytest.raises(ModelError):
        CostSettings(**kwargs)
