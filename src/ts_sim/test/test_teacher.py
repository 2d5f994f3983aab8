"""Scenario files and the scripted teacher (no rendering, no ROS)."""

from __future__ import annotations

import numpy as np
import pytest
from dtaidistance import dtw_ndim

from ts_sim.errors import ScenarioError
from ts_sim.scenario import load_scenario, parse_scenario, scenario_names
from ts_sim.teacher import generate_demonstrations, time_warp

BUNDLED = ('basket', 'gesture', 'leapfrog', 'place', 'pour')


def test_bundled_scenarios_load_with_expected_answers() -> None:
    assert set(BUNDLED) <= set(scenario_names())
    for name in BUNDLED:
        scenario = load_scenario(name)
        assert scenario.expected_task_spaces
        assert scenario.to_yaml().startswith('name:')
    kinds = {e['kind'] for n in BUNDLED for e in load_scenario(n).expected_task_spaces}
    assert kinds == {'A.1', 'A.2', 'A.3', 'A.4', 'A.5'}


def test_time_warp_is_monotonic_and_fixes_the_ends() -> None:
    rng = np.random.default_rng(0)
    u = np.linspace(0.0, 1.0, 2001)
    for _ in range(200):
        w = time_warp(u, rng.uniform(-0.32, 0.32, size=3))
        assert w[0] == 0.0 and w[-1] == pytest.approx(1.0)
        assert np.all(np.diff(w) > 0.0)
    assert np.abs(time_warp(u, np.array([0.3, 0.0, 0.0])) - u).max() > 0.05  # non-linear


def test_same_seed_same_demonstrations_other_seed_other_placements() -> None:
    scenario = load_scenario('basket')
    a = generate_demonstrations(scenario, np.random.default_rng(3))
    b = generate_demonstrations(scenario, np.random.default_rng(3))
    c = generate_demonstrations(scenario, np.random.default_rng(4))
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x.positions['red'], y.positions['red'])
    assert not np.allclose(a[0].placements['blue'], c[0].placements['blue'])
    baskets = np.array([d.placements['blue'] for d in a])
    assert np.ptp(baskets[:, :2], axis=0).max() > 0.05  # the container moves between demos
    durations = [d.duration_s for d in a]
    assert np.ptp(durations) > 0.0  # duration jitter


def test_shaking_prelude_moves_only_the_salient_object() -> None:
    scenario = load_scenario('leapfrog')
    for demo in generate_demonstrations(scenario, np.random.default_rng(1)):
        assert demo.salient == demo.moving
        assert demo.prelude_times.size > 0 and demo.prelude_times[-1] < 0.0
        assert demo.shake_duration_s == pytest.approx(scenario.shake.duration_s, rel=0.15)
        shaken = demo.prelude_positions[demo.salient]
        assert np.ptp(shaken[:, 1]) > scenario.shake.amplitude_m  # lateral shake
        for name, p in demo.prelude_positions.items():
            if name != demo.salient:
                assert np.ptp(p, axis=0).max() == 0.0
        # The demonstration starts where the shaking ended.
        np.testing.assert_allclose(demo.positions[demo.salient][0], shaken[0], atol=1e-9)


def test_leapfrog_alternates_moving_object_and_keeps_static_other() -> None:
    scenario = load_scenario('leapfrog')
    demos = generate_demonstrations(scenario, np.random.default_rng(0))
    assert len(demos) == 4
    assert {d.moving for d in demos} == {'red', 'green'}
    for d in demos:
        other = scenario.other(d.moving)
        assert np.ptp(d.positions[other], axis=0).max() == 0.0
        rel = d.positions[d.moving] - d.positions[other]
        assert rel[:, 2].max() > 0.15  # goes over the other object
        assert rel[0, 1] < 0.0 < rel[-1, 1]


def test_noise_and_rate_options() -> None:
    scenario = load_scenario('gesture')
    clean = generate_demonstrations(scenario, np.random.default_rng(5), time_warp=False,
                                    rate_hz=30.0)
    noisy = generate_demonstrations(scenario, np.random.default_rng(5), time_warp=False,
                                    rate_hz=30.0, noise_m=0.01)
    d = noisy[0].positions['yellow'] - clean[0].positions['yellow']
    assert 0.007 < d.std() < 0.013
    assert np.allclose(np.diff(clean[0].times), 1.0 / 30.0)
    assert len(generate_demonstrations(scenario, np.random.default_rng(0), 7)) == 7


def _space(demo, kind: str, objects: list[str], scenario) -> np.ndarray:
    others = sorted(n for n in scenario.objects if n != demo.moving)
    names = [demo.salient if o == 'salient' else others[0] if o == 'other' else o
             for o in objects]
    p = demo.positions
    if kind == 'A.1':
        return p[names[0]]
    if kind == 'A.2':
        return demo.orientations[names[0]]
    if kind == 'A.3':
        return p[names[0]] - p[names[0]][0]
    return p[names[0]] - p[names[1]]


def _spread(scenario, demos, kind: str, objects: list[str]) -> float:
    series = [_space(d, kind, objects, scenario).astype(np.double) for d in demos]
    return float(np.mean([dtw_ndim.distance(series[i], series[j])
                          for i in range(len(series)) for j in range(i + 1, len(series))]))


@pytest.mark.parametrize('name', ['basket', 'gesture', 'leapfrog', 'place', 'pour'])
def test_expected_position_space_is_the_most_similar_over_demonstrations(name: str) -> None:
    """The answer is identifiable: DTW distances between demonstrations are smallest there."""
    scenario = load_scenario(name)
    demos = generate_demonstrations(scenario, np.random.default_rng(11), noise_m=0.003)

    def role(obj: str) -> str:
        if obj in ('salient', 'other'):
            return obj
        return 'salient' if all(d.moving == obj for d in demos) else 'other'

    rivals = [('A.1', ['salient']), ('A.3', ['salient'])]
    if len(scenario.objects) > 1:
        rivals.append(('A.4', ['salient', 'other']))
    for e in scenario.expected_task_spaces:
        if e['kind'] == 'A.2':
            continue
        kind = 'A.4' if e['kind'] == 'A.5' else e['kind']
        roles = [role(o) for o in e['objects']]
        best = _spread(scenario, demos, kind, roles)
        for rival in rivals:
            if rival == (kind, roles):
                continue
            assert best < 0.8 * _spread(scenario, demos, *rival), (e, rival)


def test_pour_orientation_is_the_same_in_every_demonstration() -> None:
    scenario = load_scenario('pour')
    demos = generate_demonstrations(scenario, np.random.default_rng(2))
    tilts = []
    for d in demos:
        q = d.orientations['green']
        axis_z = 1.0 - 2.0 * (q[:, 0] ** 2 + q[:, 1] ** 2)
        tilts.append(np.degrees(np.arccos(np.clip(axis_z, -1, 1))).max())
    assert min(tilts) > 80.0 and max(tilts) < 90.0  # the axis stays above the horizon
    assert np.ptp(tilts) < 8.0


def test_bad_scenarios_raise_one_line_errors(tmp_path) -> None:
    with pytest.raises(ScenarioError, match='not found'):
        load_scenario('no_such_scenario')
    bad = tmp_path / 'bad.yaml'
    bad.write_text('name: x\nobjects: [1, 2]\n')
    with pytest.raises(ScenarioError, match='objects must be'):
        load_scenario(bad)
    bad.write_text(': : :\n  - [')
    with pytest.raises(ScenarioError, match='YAML'):
        load_scenario(bad)
    base = load_scenario('place').source
    broken = dict(base, keyframes=[{'t': 0.0, 'frame': 'start'}, {'t': 0.5, 'frame': 'mars'}])
    with pytest.raises(ScenarioError, match='mars'):
        parse_scenario(broken)
    with pytest.raises(ScenarioError, match='rise strictly'):
        parse_scenario(dict(base, keyframes=[{'t': 0.0}, {'t': 0.7}]))
    with pytest.raises(ScenarioError, match='n_demonstrations'):
        generate_demonstrations(load_scenario('place'), np.random.default_rng(0), 0)


def test_orientations_follow_the_tracker_convention() -> None:
    """Local z = principal axis, minimal rotation from world z (ts_tracker.geometry)."""
    from ts_tracker.geometry import axis_to_quaternion, quaternion_to_axis

    demo = generate_demonstrations(load_scenario('pour'), np.random.default_rng(0), 1)[0]
    for q in demo.orientations['green'][::5]:
        np.testing.assert_allclose(axis_to_quaternion(quaternion_to_axis(q)), q, atol=1e-12)
    np.testing.assert_allclose(demo.orientations['blue'], [[0, 0, 0, 1]] * len(demo.times))
