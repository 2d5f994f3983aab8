"""Stereo colour tracking, saliency with hysteresis, gaze control and stereo calibration."""
