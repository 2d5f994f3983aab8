"""Unit tests of the pool's restart state (no DDS)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ts_pool.demonstration import RawDemonstration
from ts_pool.pool import build_pool
from ts_pool.restart_state import RestartState, RestartStateError, decode_demonstration


def _demo(index: int, seed: int, salient: str | None = 'red') -> RawDemonstration:
    rng = np.random.default_rng(seed)
    n = 40
    times = 1.7e9 + np.cumsum(rng.uniform(0.05, 0.07, n))
    positions = {name: rng.normal(size=(n, 3)) for name in ('green', 'red')}
    positions['green'][5:7] = np.nan  # not seen
    quats = {name: rng.normal(size=(n, 4)) for name in ('green', 'red')}
    quats = {name: q / np.linalg.norm(q, axis=1, keepdims=True) for name, q in quats.items()}
    quats['green'][5:7] = np.nan
    return RawDemonstration(index, times, positions, quats, salient)


def _same(a: RawDemonstration, b: RawDemonstration) -> bool:
    return (a.index == b.index and a.salient == b.salient and np.array_equal(a.times, b.times)
            and sorted(a.positions) == sorted(b.positions)
            and all(np.array_equal(a.positions[k], b.positions[k], equal_nan=True)
                    and np.array_equal(a.orientations[k], b.orientations[k], equal_nan=True)
                    for k in a.positions))


def test_round_trip_is_exact_and_in_closing_order(tmp_path: Path) -> None:
    state = RestartState(tmp_path / 'state')
    demos = [_demo(2, 1), _demo(0, 2, salient=None), _demo(1, 3, salient='green')]
    for demo in demos:
        state.append(demo)
    loaded = RestartState(tmp_path / 'state').load()
    assert loaded.problems == []
    assert [d.index for d in loaded.demonstrations] == [2, 0, 1]
    assert all(_same(a, b) for a, b in zip(demos, loaded.demonstrations, strict=True))


def test_a_later_demonstration_of_the_same_index_replaces_the_earlier(tmp_path: Path) -> None:
    state = RestartState(tmp_path)
    state.append(_demo(0, 1))
    state.append(_demo(1, 2))
    # a restarted session appends after the stored ones
    RestartState(tmp_path).append(_demo(0, 9))
    loaded = RestartState(tmp_path).load()
    assert [d.index for d in loaded.demonstrations] == [1, 0]
    assert _same(loaded.demonstrations[1], _demo(0, 9))


def test_reloaded_pool_equals_the_pool_built_in_memory(tmp_path: Path) -> None:
    from ts_sim.scenario import load_scenario
    from ts_sim.teacher import generate_demonstrations

    sims = generate_demonstrations(load_scenario('leapfrog'), np.random.default_rng(4), 3,
                                   noise_m=0.002)
    demos = [RawDemonstration(s.index, s.times, s.positions, s.orientations, s.salient)
             for s in sims]
    state = RestartState(tmp_path)
    for demo in demos:
        state.append(demo)
    before = build_pool(demos)
    after = build_pool(RestartState(tmp_path).load().demonstrations)
    assert after.dimension_names == before.dimension_names
    for a, b in zip(before.demonstrations, after.demonstrations, strict=True):
        assert np.array_equal(a.values, b.values, equal_nan=True)


def test_interrupted_write_and_unreadable_bag_are_skipped(tmp_path: Path) -> None:
    state = RestartState(tmp_path)
    state.append(_demo(0, 1))
    broken = state.append(_demo(1, 2))
    (tmp_path / '.writing_000003_demonstration_2').mkdir()  # killed during a write
    mcap = next(broken.glob('*.mcap'))
    mcap.write_bytes(mcap.read_bytes()[:40])
    loaded = RestartState(tmp_path).load()
    assert [d.index for d in loaded.demonstrations] == [0]
    assert len(loaded.problems) == 1 and str(broken) in loaded.problems[0]
    assert not (tmp_path / '.writing_000003_demonstration_2').exists()


def test_bad_state_dir_and_bad_content(tmp_path: Path) -> None:
    (tmp_path / 'file').write_text('x')
    with pytest.raises(RestartStateError, match='file'):
        RestartState(tmp_path / 'file')
    from ts_pool.errors import PoolError
    from ts_pool.restart_state import encode_demonstration

    description, _ = encode_demonstration(_demo(0, 1))
    _, other = encode_demonstration(RawDemonstration(
        0, np.zeros(3), {'red': np.zeros((3, 3))}, {'red': np.zeros((3, 4))}, 'red'))
    with pytest.raises(PoolError, match='expected 40 frames'):
        decode_demonstration(description, other)


def test_restart_state_does_not_import_rclpy() -> None:
    code = "import sys, ts_pool.restart_state; sys.exit('rclpy' in sys.modules)"
    assert subprocess.run([sys.executable, '-c', code], check=False).returncode == 0
