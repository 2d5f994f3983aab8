"""Selector message conversions against the offline JSON (no DDS: messages are plain objects)."""

from __future__ import annotations

import copy
import json

import pytest

from ts_pool.pool import build_pool
from ts_selector.conversions import (
    difference_from_offline,
    result_to_scores,
    result_to_selection,
)
from ts_selector.selection import select


def test_published_scores_agree_with_the_offline_json_and_disagreements_are_named(
        leapfrog) -> None:
    result = select(build_pool(leapfrog(seed=2)))
    scores, selection = result_to_scores(result), result_to_selection(result)
    offline = json.loads(json.dumps(result.to_json()))  # what ts_select --json prints
    assert difference_from_offline(scores, selection, offline) < 1e-5  # 6 significant digits
    shifted = copy.deepcopy(offline)
    shifted['task_spaces'][0]['score'] *= 1.01
    worst = difference_from_offline(scores, selection, shifted)
    assert worst == pytest.approx(0.01 / 1.01, rel=1e-3)  # relative to the offline value
    other = copy.deepcopy(offline)
    other['selected'] = ['A.1[red]']
    with pytest.raises(ValueError, match='selection'):
        difference_from_offline(scores, selection, other)
    reordered = copy.deepcopy(offline)
    reordered['task_spaces'].reverse()
    with pytest.raises(ValueError, match='task spaces'):
        difference_from_offline(scores, selection, reordered)
    flag = copy.deepcopy(offline)
    flag['task_spaces'][0]['selected'] = not flag['task_spaces'][0]['selected']
    with pytest.raises(ValueError, match='selected'):
        difference_from_offline(scores, selection, flag)
