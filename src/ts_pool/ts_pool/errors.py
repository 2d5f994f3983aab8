"""Exceptions of ts_pool: one base class, messages name the bad value and the fix."""

from __future__ import annotations


class PoolError(Exception):
    """Base class of every error raised by ts_pool."""


class DemonstrationRejected(PoolError):  # noqa: N818 (the paper's word)
    """A demonstration cannot enter the pool (e.g. a tracking gap longer than allowed)."""

    def __init__(self, index: int, reason: str) -> None:
        super().__init__(f'demonstration {index} rejected: {reason}')
        self.index = index
        self.reason = reason


class PoolMessageError(PoolError):
    """A pool message (trajectory or description) is malformed."""
