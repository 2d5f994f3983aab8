"""Exceptions of ts_tracker: one base class, narrow subclasses, messages that name the value."""

from __future__ import annotations


class TrackerError(Exception):
    """Base class of every error raised by ts_tracker."""


class ConfigError(TrackerError, ValueError):
    """A tracker, saliency or gaze configuration value is invalid."""


class ImageError(TrackerError, ValueError):
    """An image is empty, has an unsupported encoding or does not match its camera info."""


class UnpairedImageError(ImageError):
    """A view waited longer than the pair timeout for the other camera's view of its instant."""


class CameraInfoError(TrackerError, ValueError):
    """A camera info is missing or malformed."""


class HeadStateError(TrackerError, ValueError):
    """A head joint state is missing, incomplete or not finite."""


class CalibrationError(TrackerError):
    """Stereo calibration failed (too few chessboards, unreadable images, bad YAML)."""


class BagInputError(TrackerError):
    """A bag cannot be tracked (missing topics, no camera info)."""
