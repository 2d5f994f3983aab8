"""Representation (GMM, BIC, GMR) and reproduction (attractor dynamics, whole-body control,
trajectory optimisation) of task-space movements (paper section II, eq. 6)."""
