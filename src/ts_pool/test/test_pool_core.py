"""Unit tests of the ts_pool core (no DDS)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from ts_pool.conflicts import jacobian_full_row_rank, predefined_conflict
from ts_pool.demonstration import BoundaryCutter, RawDemonstration, Segmenter
from ts_pool.errors import DemonstrationRejected, PoolError
from ts_pool.pool import PoolConfig, build_pool, task_spaces_from_description
from ts_pool.resampling import ResampleConfig, principal_axis, resample
from ts_pool.task_spaces import build_task_spaces, make_space, tilt_vector

UP = np.array([0.0, 0.0, 0.0, 1.0])


def _demo(index: int, salient: str | None = 'red', n: int = 60, shift: float = 0.0,
          objects: tuple[str, ...] = ('green', 'red')) -> RawDemonstration:
    t = np.linspace(0.0, 3.0, n)
    positions = {}
    for k, name in enumerate(objects):
        p = np.zeros((n, 3))
        p[:, 0] = shift + 0.1 * k
        if name == salient:
            p[:, 0] += 0.2 * t / 3.0
            p[:, 2] = 0.1 * np.sin(np.pi * t / 3.0)
        positions[name] = p
    orientations = {name: np.tile(UP, (n, 1)) for name in objects}
    return RawDemonstration(index, t, positions, orientations, salient)


def test_core_does_not_import_rclpy() -> None:
    code = ('import sys, ts_pool.pool, ts_pool.conflicts, ts_pool.demonstration; '
            "sys.exit('rclpy' in sys.modules)")
    assert subprocess.run([sys.executable, '-c', code], check=False).returncode == 0


def test_segmenter_cuts_by_index_and_votes_salient() -> None:
    seg = Segmenter()
    obs = {'red': (np.zeros(3), UP)}
    seg.observe(0.0, obs)  # before any index: ignored
    assert seg.index(0) == []
    seg.salient('red')
    for k in range(5):
        seg.observe(0.1 * (k + 1), obs)
    seg.salient('green')
    seg.observe(0.6, obs)
    assert seg.current_index == 0 and seg.current_length == 6
    [closed] = seg.index(-1)
    assert closed.index == 0
    assert closed.times.size == 6 and closed.salient == 'red'
    seg.observe(0.7, obs)  # between demonstrations: ignored
    seg.index(1)
    seg.observe(0.8, obs)
    seg.observe(0.8, obs)  # not newer: ignored
    [last] = seg.finish()
    assert last.index == 1 and last.times.size == 1
    assert last.salient == 'green'


def _stamped_events(rng: np.random.Generator | None) -> list[tuple]:
    """Three demonstrations at 10 Hz with stamped boundaries, from two sources; with ``rng``
    every event arrives up to 0.35 s (stamp time) late, so frames overtake boundaries."""
    events: list[tuple] = []
    starts, ends = (0.25, 2.05, 4.0), (1.5, 3.3, 5.05)
    for j, (s, e) in enumerate(zip(starts, ends, strict=True)):
        events.append((s, 'boundary', j))
        events.append((e, 'boundary', -1))
    for k in range(56):
        t = 0.1 * k
        events.append((t, 'frame', 'tracker', {'red': (np.array([t, 0.0, 0.0]), UP)}))
        if k % 2:
            events.append((t + 0.001, 'frame', 'hands', {'left_hand': (np.array([0, t, 0.0]),
                                                                      UP)}))
    if rng is None:
        return sorted(events, key=lambda e: e[0])
    late = rng.uniform(0.0, 0.35, len(events))
    # within one source (topic) the order is kept, as DDS keeps it
    by_source: dict[str, list[float]] = {}
    arrival = []
    for e, d in zip(events, late, strict=True):
        key = e[2] if e[1] == 'frame' else 'boundary'
        t = max(e[0] + d, *by_source.get(key, [-1.0]))
        by_source.setdefault(key, []).append(t)
        arrival.append(t)
    return [e for _, e in sorted(zip(arrival, events, strict=True), key=lambda p: p[0])]


def _feed(events: list[tuple]) -> list[RawDemonstration]:
    seg = Segmenter()
    out: list[RawDemonstration] = []
    for event in events:
        if event[1] == 'boundary':
            out += seg.boundary(event[0], event[2])
        else:
            out += seg.observe(event[0], event[3], source=event[2])
    return out + seg.finish()


def test_segmenter_with_stamped_boundaries_ignores_the_arrival_order() -> None:
    reference = _feed(_stamped_events(None))
    assert [d.index for d in reference] == [0, 1, 2]
    first = reference[0]
    assert first.times[0] == pytest.approx(0.3) and first.times[-1] == pytest.approx(1.4)
    assert first.objects == ['left_hand', 'red']
    for seed in range(20):
        shuffled = _feed(_stamped_events(np.random.default_rng(seed)))
        assert [d.index for d in shuffled] == [0, 1, 2], seed
        for a, b in zip(reference, shuffled, strict=True):
            assert np.array_equal(a.times, b.times), seed
            for name in a.positions:
                assert np.array_equal(a.positions[name], b.positions[name], equal_nan=True)


def test_segmenter_hands_out_a_demonstration_once_every_source_passed_its_end() -> None:
    seg = Segmenter()
    obs = {'red': (np.zeros(3), UP)}
    assert seg.boundary(1.0, 0) == []
    seg.observe(1.1, obs, 'a')
    seg.observe(1.1, obs, 'b')
    assert seg.pending_end is None
    assert seg.boundary(2.0, -1) == []  # ended, but frames before 2.0 may still come
    assert seg.pending_ends == 1
    assert seg.pending_end == 2.0  # a frame before it is one of its late ones (grace restarts)
    seg.observe(1.9, obs, 'a')
    assert seg.observe(2.1, obs, 'a') == []  # source b may still send frames before 2.0
    [demo] = seg.observe(2.2, obs, 'b')
    assert demo.times.tolist() == [1.1, 1.9]
    assert seg.pending_end is None
    seg.observe(1.95, obs, 'c')  # after its demonstration was handed out: late
    assert seg.late_frames == 1
    seg.boundary(3.0, 1)
    seg.observe(3.1, obs, 'a')
    seg.boundary(4.0, -1)
    [forced] = seg.close_ended()  # the grace time ran out
    assert forced.index == 1 and forced.times.tolist() == [3.1]


def test_boundaries_discovered_after_seconds_of_frames_still_claim_them() -> None:
    # a pool that matches the boundary publisher late gets its latched boundaries after frames
    # stamped seconds later than its start boundary
    seg = Segmenter()
    obs = {'red': (np.zeros(3), UP)}
    stamps = np.round(np.arange(0.0, 8.0, 1 / 30), 6)
    for t in stamps:
        assert seg.observe(float(t), obs, 'tracker') == []
    assert seg.boundary(0.0, -1) == []  # the latched boundaries come one by one
    assert seg.boundary(1.3, 0) == []
    [demo] = seg.boundary(4.6, -1)
    expected = stamps[(stamps >= 1.3) & (stamps < 4.6)]
    assert demo.times.tolist() == pytest.approx(expected.tolist())


def test_segmenter_prefers_stamped_boundaries_over_the_unstamped_index() -> None:
    seg = Segmenter()
    obs = {'red': (np.zeros(3), UP)}
    seg.index(0)
    seg.observe(0.5, obs)
    seg.boundary(0.4, 0)
    seg.observe(0.6, obs)
    assert seg.index(-1) == []  # ignored: stamped boundaries came
    [demo] = seg.boundary(0.55, -1)  # the frame at 0.6 shows that 0.5 was the last
    assert demo.times.tolist() == [0.5]


def test_resample_uniform_grid_and_short_gap_interpolated() -> None:
    d = _demo(0)
    d.positions['red'][10:15] = np.nan  # ~0.25 s gap
    r = resample(d, ResampleConfig(dt=0.05, max_gap_s=0.5))
    assert np.allclose(np.diff(r.times), 0.05)
    assert r.times[0] == 0.0 and r.times[-1] == pytest.approx(3.0)
    assert np.all(np.isfinite(r.positions['red']))


def test_resample_rejects_long_gap_with_reason() -> None:
    d = _demo(3)
    d.positions['green'][10:30] = np.nan  # ~1 s gap
    with pytest.raises(DemonstrationRejected, match=r"demonstration 3 rejected: object 'green' "
                                                    r'unseen for 1\.0\d+ s'):
        resample(d, ResampleConfig(max_gap_s=0.5))


def test_pool_rejects_demo_and_keeps_others() -> None:
    demos = [_demo(i, shift=0.1 * i) for i in range(3)]
    demos[1].positions['red'][:25] = np.nan
    pool = build_pool(demos, PoolConfig(resample=ResampleConfig(max_gap_s=0.5)))
    assert [d.index for d in pool.demonstrations] == [0, 2]
    assert pool.rejected and pool.rejected[0][0] == 1
    assert 'first' in pool.rejected[0][1]


def test_table_one_maps() -> None:
    demos = [_demo(i, shift=0.3 * i) for i in range(2)]
    pool = build_pool(demos)
    names = [s.name for s in pool.task_spaces]
    for expected in ('A.1[green]', 'A.1[red]', 'A.2[red]', 'A.3[red]', 'A.4[green,red]',
                     'A.1[salient]', 'A.5[salient,other]'):
        assert expected in names
    d0 = pool.demonstrations[0].values
    a1 = d0[:, pool.columns('A.1[red]')]
    a3 = d0[:, pool.columns('A.3[red]')]
    a4 = d0[:, pool.columns('A.4[green,red]')]
    a5 = d0[:, pool.columns('A.5[salient,other]')]
    green = d0[:, pool.columns('A.1[green]')]
    assert np.allclose(a3, a1 - a1[0])  # A.3
    assert np.allclose(a4, green - a1)  # A.4: first minus second
    assert np.allclose(a5, a1 - green)  # A.5: salient minus other
    assert pool.space('A.5[salient,other]').alias_of == 'A.4[green,red]'
    assert pool.dimension_names[0] == 'A.1[green]/x'


def test_role_spaces_follow_the_salient_object() -> None:
    demos = [_demo(0, salient='red'), _demo(1, salient='green')]
    pool = build_pool(demos)
    a5 = pool.trajectories('A.5[salient,other]')
    assert np.allclose(a5[0][-1] - a5[0][0], a5[1][-1] - a5[1][0])  # the mover agrees
    assert pool.space('A.5[salient,other]').alias_of == ''


def test_tilt_vector() -> None:
    axes = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
    tv = tilt_vector(axes)
    assert np.allclose(tv, [[0, 0], [0, np.pi / 2], [np.pi / 2, 0]])
    # a quaternion rotating by 0.3 rad about world x tilts z towards -y: tilt (0.3, 0)
    q = np.array([np.sin(0.15), 0.0, 0.0, np.cos(0.15)])
    assert np.allclose(tilt_vector(principal_axis(q[None]))[0], [0.3, 0.0])


def test_bad_inputs_named() -> None:
    with pytest.raises(PoolError, match='different object sets'):
        build_pool([_demo(0), _demo(1, objects=('green', 'red', 'blue'))])
    with pytest.raises(PoolError, match="object 'yellow' was never seen"):
        build_pool([_demo(0), _demo(1)], PoolConfig(objects=('red', 'yellow')))
    with pytest.raises(PoolError, match="salient object 'pink' is not among"):
        build_pool([_demo(0), _demo(1, salient='pink')])
    with pytest.raises(PoolError, match='no demonstrations'):
        build_pool([])


def test_paper_conflict_example_both_ways_agree() -> None:
    objs = ['blue', 'red']
    a1r, a1b = make_space('A.1', ('red',)), make_space('A.1', ('blue',))
    a4 = make_space('A.4', ('blue', 'red'))
    cands = [[a1r, a1b], [a1r, a4], [a1b, a4], [a1r, a1b, a4]]
    for c in cands:
        full = jacobian_full_row_rank(c, objs, [None])
        assert full != predefined_conflict(c, objs, [None])
    assert not jacobian_full_row_rank([a1r, a1b, a4], objs, [None])
    assert predefined_conflict([a1r, make_space('A.3', ('red',))], objs, [None])


def test_conflicts_agree_on_random_candidate_sets() -> None:
    rng = np.random.default_rng(4)
    objs = ['blue', 'green', 'red']
    salients = ['red', 'green', 'red']
    spaces = build_task_spaces(objs, salients)
    for _ in range(300):
        k = int(rng.integers(1, 6))
        cand = [spaces[i] for i in rng.choice(len(spaces), size=k, replace=False)]
        assert jacobian_full_row_rank(cand, objs, salients) != predefined_conflict(
            cand, objs, salients)


def test_description_round_trip() -> None:
    pool = build_pool([_demo(0), _demo(1, salient='green')])
    desc = pool.description()
    spaces = task_spaces_from_description(desc)
    assert spaces == pool.task_spaces
    assert desc['salient_objects'] == {0: 'red', 1: 'green'}
    assert 'position:red' in desc['conflict_groups']


def test_messages_round_trip_exactly_and_reject_nan() -> None:
    from ts_pool.conversions import messages_to_pool, pool_to_messages
    from ts_pool.errors import PoolMessageError

    pool = build_pool([_demo(0), _demo(1, salient='green', shift=0.2), _demo(2)])
    trajectories, description = pool_to_messages(pool)
    back = messages_to_pool(trajectories, description)
    assert back.task_spaces == pool.task_spaces
    assert back.dimension_names == pool.dimension_names
    for a, b in zip(pool.demonstrations, back.demonstrations, strict=True):
        assert a.index == b.index and a.salient == b.salient
        assert np.array_equal(a.values, b.values) and np.array_equal(a.times, b.times)
    trajectories[1].points[4].positions[2] = float('nan')
    with pytest.raises(PoolMessageError, match='demonstration 1 holds NaN or inf'):
        messages_to_pool(trajectories, description)
    with pytest.raises(PoolMessageError, match='demonstration 1 is missing'):
        messages_to_pool(trajectories[:1], description)


def test_axis_sign_flips_are_undone() -> None:
    from ts_pool.resampling import continuous_axis

    angle = np.linspace(0.0, 1.9, 30)  # tilting past horizontal (109 degrees)
    axes = np.stack([np.zeros(30), -np.sin(angle), np.cos(angle)], axis=1)
    observed = axes.copy()
    observed[[3, 4, 17, 25]] *= -1.0  # an observer that only sees the line
    observed[0] *= -1.0
    assert np.allclose(continuous_axis(observed), axes)


def test_a_demonstration_recorded_from_its_middle_is_rejected() -> None:
    """A pool (re)started inside a demonstration gets its start boundary (latched) but only
    the later frames: rejected by name instead of entering the pool as a short demonstration."""
    seg = Segmenter()
    obs = {'red': (np.zeros(3), UP)}
    seg.boundary(1.0, 2)
    for k in range(20):
        seg.observe(2.5 + 0.05 * k, obs)
    [late] = seg.boundary(3.6, -1) or seg.observe(3.7, obs)
    assert late.start_s == 1.0
    with pytest.raises(DemonstrationRejected, match=r'demonstration 2 rejected: first frame '
                                                    r'1\.50 s after its start boundary'):
        resample(late, ResampleConfig(max_gap_s=1.0))
    late.start_s = 2.45  # one frame period after the boundary: a complete demonstration
    assert resample(late, ResampleConfig(max_gap_s=1.0)).times.size > 1


def test_history_recovers_the_running_demonstration_only() -> None:
    """A node started late gets latched boundaries and a publisher's frame history: the
    demonstration still running is recovered, one that had ended is not (its salient object is
    not known any more), and reloaded ones are skipped."""
    seg = Segmenter()
    seg.skip({0})
    obs = {'red': (np.zeros(3), UP)}
    for stamp, index in ((1.0, 0), (2.0, -1), (3.0, 1), (4.0, -1), (5.0, 2)):
        seg.historical_boundary(stamp, index)
    got = []
    for k in range(60):  # the history, then live frames
        got += seg.observe(1.05 + 0.1 * k, obs)
    got += seg.boundary(6.5, -1)
    got += seg.observe(6.6, obs)
    assert [d.index for d in got] == [2]
    assert got[0].times[0] == pytest.approx(5.05) and got[0].start_s == 5.0


def test_a_recovered_demonstration_takes_the_salient_object_it_is_given() -> None:
    """History frames may arrive after the next salient object was announced: a demonstration
    that ran when the node joined takes the salient object set for it (the pool node finds it
    from the send times of the latched salient and boundary histories)."""
    seg = Segmenter()
    obs = {'red': (np.zeros(3), UP), 'green': (np.ones(3), UP)}
    seg.historical_boundary(1.0, 2)
    seg.set_salient(2, 'red')
    seg.boundary(3.0, -1)
    seg.salient('green')  # announced for the next demonstration, before the history came
    got = []
    for k in range(15):
        got += seg.observe(1.05 + 0.1 * k, obs, 'history')
    got += seg.observe(3.1, obs, 'history')
    [demo] = got
    assert demo.salient == 'red'


@pytest.mark.parametrize('expected', [True, False])
def test_an_expected_history_source_holds_a_demonstration_back_until_it_delivers(
        expected: bool) -> None:
    # a restarted selector: the live reader delivers demonstration 1's samples at once, its
    # transient-local history reader delivers demonstration 0 only later
    cutter: BoundaryCutter[int] = BoundaryCutter()
    if expected:
        cutter.expect('history')
    cutter.boundary(0.0, 0)
    cutter.boundary(10.0, -1)
    cutter.boundary(11.0, 1)
    early = cutter.ready() if cutter.add(12.0, 120, 'live') else []
    early += cutter.ready()
    history = [s for k in range(105) if cutter.add(0.1 * k, k, 'history')
               for s in cutter.ready()]
    segments = early + history
    if expected:
        assert early == []
        assert [s.index for s in segments] == [0]
        assert len(segments[0].items) == 100  # all of 0.0 .. 9.9
    else:
        # without it, demonstration 0 is closed empty before the history comes, whose samples
        # are then late
        assert segments == []
        assert cutter.late >= 100


def test_a_history_reader_is_behind_until_it_has_delivered_what_the_live_one_has() -> None:
    cutter: BoundaryCutter[int] = BoundaryCutter()
    assert cutter.behind('history', 'live')  # nothing delivered yet
    cutter.add(5.0, 50, 'live')
    assert cutter.behind('history', 'live')
    cutter.add(0.0, 0, 'history')
    assert cutter.behind('history', 'live')  # served from the oldest on
    cutter.add(5.0, 50, 'history')
    assert not cutter.behind('history', 'live')
    cutter.add(5.1, 51, 'history')
    assert not cutter.behind('history', 'live')
    seg = Segmenter()
    seg.expect('history')
    assert seg.behind('history', '/tracker/objects')
