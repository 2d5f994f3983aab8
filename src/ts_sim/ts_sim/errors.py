"""Exceptions of ts_sim: one base class, narrow subclasses, messages that name the value."""

from __future__ import annotations


class SimError(Exception):
    """Base class of every error raised by ts_sim."""


class ScenarioError(SimError, ValueError):
    """A scenario file is missing, unreadable or holds an invalid value."""


class RenderError(SimError, ValueError):
    """An object or camera cannot be rendered (unknown shape, bad size)."""
