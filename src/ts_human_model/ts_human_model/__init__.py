"""49-DOF human model, marker IK, effort and discomfort (paper section V-C, eqs. 9-13).

The core modules import numpy and Pinocchio only (never rclpy or message types).
"""

from .errors import HumanModelError, MarkerMapError, MocapFileError, ModelError

__all__ = ['HumanModelError', 'MarkerMapError', 'MocapFileError', 'ModelError']
