"""Exceptions of ts_human_model: one base class, messages that name the bad value and the fix."""


class HumanModelError(Exception):
    """Base class of every error raised by ts_human_model."""


class MarkerMapError(HumanModelError):
    """A marker map is malformed, or recorded labels do not match it."""


class MocapFileError(HumanModelError):
    """A C3D or Qualisys TSV file cannot be read or holds no usable marker data."""


class ModelError(HumanModelError):
    """Bad model parameters (height, mass, joint names)."""
