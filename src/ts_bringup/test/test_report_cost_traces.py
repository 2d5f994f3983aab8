"""The report's live-vs-core check cuts the recorded costs as the selector node does."""

from __future__ import annotations

import pytest

from ts_bringup.report import RunRecord, cost_traces
from ts_human_model.conversions import costs_to_diagnostics
from ts_human_model.costs import ArmCosts


def _run(boundaries: list[tuple[float, int]]) -> RunRecord:
    run = RunRecord(boundaries=boundaries)
    for k in range(60):
        t = 0.1 * k
        costs = {side: ArmCosts(1.0 + t, 0.5, 0.2 + 0.01 * k, static=k % 2 == 0)
                 for side in ('left', 'right')}
        run.costs.append((t, costs_to_diagnostics(t, costs)))
    return run


def test_costs_are_cut_by_the_recorded_boundaries() -> None:
    traces = cost_traces(_run([(0.5, 0), (2.0, -1), (3.0, 1), (4.55, -1)]), [0, 1])
    assert sorted(traces) == [0, 1]
    # times from each demonstration's first sample: 0.5 .. 1.9 s of demonstration 0
    assert traces[0].times.size == 15 and traces[0].times[-1] == pytest.approx(1.4)
    assert traces[1].times.size == 16


def test_no_traces_unless_every_demonstration_has_one() -> None:
    assert cost_traces(_run([(0.5, 0), (2.0, -1)]), [0, 1]) == {}
    assert cost_traces(_run([]), [0]) == {}
