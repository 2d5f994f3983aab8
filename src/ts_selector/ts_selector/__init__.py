"""Task space selector (paper sections IV and V-A/B, equations 5-8).

ROS-free core: :mod:`ts_selector.dtw` (multi-dimensional DTW), :mod:`ts_selector.criteria`
(the :class:`~ts_selector.criteria.Criterion` protocol, variance and attention criteria),
:mod:`ts_selector.selection` (selection under conflicts, alignment, fitness and Task Blending
Matrix) and :mod:`ts_selector.offline` (``select_from_bags``). Messages in
:mod:`ts_selector.conversions`; node in :mod:`ts_selector.selector_node`; CLI in
:mod:`ts_selector.cli`.
"""

from .errors import InputError, SelectorError

__all__ = ['InputError', 'SelectorError']
