# Defaults of the gaze_controller node (ts_tracker); every key is a declared parameter with a description.
# Pass with: gaze_controller --ros-args --params-file src/ts_tracker/config/gaze_controller.yaml
gaze_controller:
  ros__parameters:
    head:
      base_position: [-1.0, 0.0, 1.2]
      base_yaw: 0.0
      neck_height: 0.08
      camera_forward: 0.06
      camera_up: 0.04
      baseline: 0.1
      pan_min: -1.0
      pan_max: 1.0
      tilt_min: -0.35
      tilt_max: 0.9
      pan_velocity: 2.0
      tilt_velocity: 1.5
    gaze: {max_pan_velocity: 1.2, max_tilt_velocity: 0.9, gain: 6.0, deadband_rad: 0.004,
      target_timeout_s: 1.5, resync_rad: 0.3, lead_s: 0.15, velocity_smoothing: 0.5}
    rate_hz: 30.0
    pan_joint: head_pan
    tilt_joint: head_tilt
    warn_throttle_s: 2.0
