"""Targets from learned relations, hand assignment, and reproduction in new scenes."""

import numpy as np
import pytest

from ts_reproduction.errors import InputError, NoSelectionError
from ts_reproduction.generalisation import (
    Scene,
    object_targets,
    random_placements,
    reproduce_in_scene,
)
from ts_reproduction.learning import LearningInput, TaskSpaceSpec, learn_movement
from ts_reproduction.offline import prepare_robot


def _movement(names, J=4, T=50, seed=0):
    rng = np.random.default_rng(seed)
    specs = [TaskSpaceSpec.parse(n) for n in names]
    dims = [d for s in specs for d in s.dimension_names]
    t = np.linspace(0, 2, T)
    base = np.stack([0.1 * np.sin(t), 0.1 * t, 0.05 * np.cos(t)], axis=1)
    Y = np.stack([np.tile(base, (1, len(specs))) + rng.normal(0, 0.002, (T, 3 * len(specs)))
                  for _ in range(J)])
    return learn_movement(LearningInput(t, Y, dims, specs), n_components=3), base


def test_targets_follow_table_one() -> None:
    scene = Scene({'red': np.array([0.3, 0.1, 0.8]), 'blue': np.array([0.4, -0.1, 0.8])},
                  salient='red')
    mv, _ = _movement(['A.5[salient,other]'])
    t = object_targets(mv, scene)
    assert list(t) == ['red']
    assert np.allclose(t['red'].target, scene.positions['blue'] + mv.mean)
    mv4, _ = _movement(['A.4[blue,red]'])
    t4 = object_targets(mv4, scene, moving={'red'})  # red held: pos(blue) - mu
    assert np.allclose(t4['red'].target, scene.positions['blue'] - mv4.mean)
    t4b = object_targets(mv4, scene, moving={'blue'})
    assert np.allclose(t4b['blue'].target, scene.positions['red'] + mv4.mean)
    mv3, _ = _movement(['A.3[red]'])
    assert np.allclose(object_targets(mv3, scene)['red'].target,
                       scene.positions['red'] + mv3.mean)
    mv1, _ = _movement(['A.1[red]'])
    assert np.allclose(object_targets(mv1, scene)['red'].target, mv1.mean)


def test_no_selection_and_orientation_only() -> None:
    with pytest.raises(NoSelectionError, match='no task space was selected'):
        learn_movement(LearningInput(np.zeros(5), np.zeros((2, 5, 0)), [], []))
    spec = TaskSpaceSpec('A.2[red]', 'A.2', ('red',), ('tx', 'ty'))
    Y = np.random.default_rng(0).normal(size=(3, 20, 2))
    mv = learn_movement(LearningInput(np.linspace(0, 1, 20), Y, spec.dimension_names, [spec]))
    with pytest.raises(NoSelectionError, match='no position space'):
        object_targets(mv, Scene({'red': np.zeros(3)}))


def test_scene_lacking_an_object() -> None:
    mv, _ = _movement(['A.5[salient,other]'])
    with pytest.raises(InputError, match='salient'):
        object_targets(mv, Scene({'red': np.zeros(3), 'blue': np.ones(3)}))


def test_random_placements_keep_separation() -> None:
    scene = Scene({'a': np.array([0.0, 0.0, 0.8]), 'b': np.array([0.15, 0.0, 0.8])}, 'a')
    scenes = random_placements(scene, 20, np.random.default_rng(0), radius=0.1,
                               min_separation=0.1)
    for s in scenes:
        assert np.linalg.norm(s.positions['a'][:2] - s.positions['b'][:2]) >= 0.1
        assert np.linalg.norm(s.positions['a'] - scene.positions['a']) <= 0.1 + 1e-12
        assert s.positions['a'][2] == pytest.approx(0.8)


def test_relation_generalises_where_absolute_does_not() -> None:
    scene = Scene({'red': np.array([0.1, 0.15, 0.8]), 'blue': np.array([0.1, -0.1, 0.8])},
                  salient='red')
    mv, _base = _movement(['A.5[salient,other]'])
    robot = prepare_robot(None, scene)
    new = Scene({'red': np.array([0.15, 0.1, 0.8]), 'blue': np.array([0.04, -0.15, 0.8])},
                salient='red')
    rep = reproduce_in_scene(robot, mv, new)
    assert rep.endpoint_error_m < 0.01
    assert rep.joint_limit_violations == 0
    assert rep.grasp_residual_m < 1e-3
    # a model of the absolute path reaches the old place, not the learned relation
    abs_mv, _ = _movement(['A.1[red]'])
    abs_mv.mean[:] = mv.mean + scene.positions['blue']
    rep_abs = reproduce_in_scene(robot, abs_mv, new, reference=mv)
    assert rep_abs.endpoint_error_m > 0.05
