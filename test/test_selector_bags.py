"""On every bundled scenario bag the selected task spaces are those its scenario.yaml names
(``expected_task_spaces``, or their ``equivalent_task_spaces``), matched by kind and objects.

The bundled bags hold stereo images (no tracks): ``select_from_bags`` tracks them first with
ts_tracker's offline core, exactly as ``ts_select`` does.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from ts_selector.matching import matches_expected
from ts_selector.offline import select_from_bags

BAGS = Path(__file__).resolve().parents[1] / 'bags'
SCENARIO_BAGS = sorted(p.parent for p in BAGS.glob('*/scenario.yaml')
                       if (p.parent / 'metadata.yaml').exists())


@pytest.mark.skipif(not SCENARIO_BAGS, reason='no bundled bags under bags/ yet (ts_sim make_bags)')
@pytest.mark.parametrize('bag', SCENARIO_BAGS, ids=[p.name for p in SCENARIO_BAGS])
def test_selection_matches_expected_task_spaces(bag: Path) -> None:
    scenario = yaml.safe_load((bag / 'scenario.yaml').read_text())
    pool, result = select_from_bags([bag])
    expected = scenario['expected_task_spaces']
    equivalents = scenario.get('equivalent_task_spaces') or []
    table = [(s.name, round(s.score, 3), s.reason) for s in result.spaces[:5]]
    assert matches_expected(result.selected, pool, expected, equivalents), (
        f'{bag.name}: selected {result.selected}, expected {expected}; top: {table}')
