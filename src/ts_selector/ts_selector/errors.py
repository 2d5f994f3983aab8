"""Exceptions of ts_selector: one base class, messages name the bad value and the fix."""

from __future__ import annotations


class SelectorError(Exception):
    """Base class of every error raised by ts_selector."""


class InputError(SelectorError):
    """The input (bag, pool, arguments) cannot be used; the message says why."""
