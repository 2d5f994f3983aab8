"""Head states in a replay (offline, ``track_bag`` on bags/leapfrog; docs/robustness.md):
- lost at the start, as a live tracker whose head-state subscription dropped some while the head
  turned: the pairs whose head pose is not known are dropped with a named reason, and the shaken
  object is still the salient one;
- a bag played twice (``bag_play --loop``): the second pass is tracked as the first."""

from __future__ import annotations

import pytest

from ts_bringup.node_harness import WORKSPACE
from ts_tracker import offline
from ts_tracker.offline import track_bag
from ts_tracker.pipeline import TrackingPipeline

LEAPFROG = WORKSPACE / 'bags' / 'leapfrog'


def _tracked_losing(monkeypatch: pytest.MonkeyPatch, lost: tuple[float, float],
                    keep_first: bool):
    """bags/leapfrog tracked offline with the head states stamped in ``lost`` (seconds from the
    first one) never arriving, the first one kept if ``keep_first``; with the first head
    state's stamp and the pipeline's reasons for the pairs it dropped."""
    add, take_errors = TrackingPipeline.add_head_state, TrackingPipeline.take_errors
    first: list[float] = []
    reasons: list[str] = []

    def losing(self, stamp: float, pan: float, tilt: float):
        first[:] = first or [stamp]
        t = stamp - first[0]
        if lost[0] - 1e-6 <= t < lost[1] - 1e-6 and not (keep_first and t == 0.0):
            return []
        return add(self, stamp, pan, tilt)

    def taken(self):
        errors = take_errors(self)
        reasons.extend(str(e) for e in errors)
        return errors

    monkeypatch.setattr(TrackingPipeline, 'add_head_state', losing)
    monkeypatch.setattr(TrackingPipeline, 'take_errors', taken)
    return track_bag(LEAPFROG), first[0], reasons


@pytest.mark.parametrize('lost, keep_first', [((0.0, 0.1), True), ((0.0, 0.3), True),
                                              ((0.0, 0.1), False)])
def test_lost_head_states_drop_the_pairs_not_the_salient_object(monkeypatch, lost, keep_first):
    result, t0, dropped = _tracked_losing(monkeypatch, lost, keep_first)
    reasons = ' | '.join(dropped)
    assert dropped, 'no pair was dropped although its head pose is not known'
    assert all('head joint state' in reason for reason in dropped), reasons
    # only pairs inside the loss (15 Hz)
    assert len(dropped) <= round(lost[1] * 15), reasons
    assert len(result.frames) == 267 - len(dropped)
    first = next((t - t0, s) for t, s in result.salient if s)
    starts = {s.index: result.salient_at(s.start_s) for s in result.segments}
    # the bag's red is shaken first (0.87 s with every head state) and demonstration 0 is red's
    assert first[1] == 'red' and starts[0] == 'red', (first, starts, reasons)


def test_with_every_head_state_no_pair_is_dropped() -> None:
    result = track_bag(LEAPFROG)
    assert not result.dropped and len(result.frames) == 267
    assert {s.index: result.salient_at(s.start_s) for s in result.segments}[0] == 'red'


class _PlayedTwice:
    """An open bag whose messages come twice, the second time with the same stamps."""

    def __init__(self, bag) -> None:
        self._bag = bag

    def __getattr__(self, name: str):
        return getattr(self._bag, name)

    def __enter__(self):
        self._bag.__enter__()
        return self

    def __exit__(self, *exc) -> None:
        self._bag.__exit__(*exc)

    def messages(self, topics):
        yield from self._bag.messages(topics)
        yield from self._bag.messages(topics)


def test_a_bag_played_again_is_tracked_again(monkeypatch) -> None:
    open_bag = offline.open_bag
    monkeypatch.setattr(offline, 'open_bag', lambda path: _PlayedTwice(open_bag(path)))
    result = track_bag(LEAPFROG)
    assert not result.dropped, dict(result.dropped)
    first, second = result.frames[:267], result.frames[267:]
    assert len(second) == 267
    for (t1, seen1), (t2, seen2) in zip(first, second, strict=True):
        assert t1 == t2 and seen1.keys() == seen2.keys()
        for name, observation in seen1.items():
            assert observation[0] == pytest.approx(seen2[name][0], abs=1e-9)
    assert [s for _, s in result.salient[:267]] == [s for _, s in result.salient[267:]]
