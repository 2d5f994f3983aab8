"""Task-space pool (paper section III, Table I, equations 1-4).

ROS-free core: :mod:`ts_pool.demonstration` (raw demonstrations and segmentation),
:mod:`ts_pool.resampling` (uniform grid, gap interpolation and rejection),
:mod:`ts_pool.task_spaces` (maps A.1-A.5, named and role-based), :mod:`ts_pool.conflicts`
(predefined conflict groups and stacked task Jacobian rank) and :mod:`ts_pool.pool`
(:class:`TaskSpacePool`). Message conversion lives in :mod:`ts_pool.conversions` and the node
in :mod:`ts_pool.pool_node`.
"""

from .errors import DemonstrationRejected, PoolError, PoolMessageError

__all__ = ['DemonstrationRejected', 'PoolError', 'PoolMessageError']
