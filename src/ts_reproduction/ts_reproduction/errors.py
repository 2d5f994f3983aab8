"""Exceptions of ts_reproduction; every message names the bad value and the fix."""


class ReproductionError(Exception):
    """Base class of every error raised by ts_reproduction."""


class NoSelectionError(ReproductionError):
    """No task space was selected, so there is nothing to learn or reproduce."""


class InsufficientDataError(ReproductionError):
    """Fewer samples than the model needs (e.g. fewer samples than components)."""


class SingularCovarianceError(ReproductionError):
    """EM produced a covariance that cannot be inverted even with regularisation."""


class RobotModelError(ReproductionError):
    """The robot URDF does not load or lacks the frames and joints asked for."""


class InputError(ReproductionError):
    """Inputs of inconsistent shape, NaN values or unknown names."""
