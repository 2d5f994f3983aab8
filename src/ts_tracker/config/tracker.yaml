# Defaults of the tracker node (ts_tracker); every key is a declared parameter with a description.
# Pass with: tracker --ros-args --params-file src/ts_tracker/config/tracker.yaml
tracker:
  ros__parameters:
    segmentation: {downscale: 2, morphology_kernel: 3, roi_margin_px: 4, max_candidates: 3,
      edge_ramp: 0.0, hue_ramp: 0.0, border_margin_px: 1, fill_holes: true,
      linear_edges: false, matting_window_px: 3, chroma_weight: 0.1, shade_min: 0.4,
      shade_max: 1.3, shade_residual: 0.03, matting_background_samples: true}
    stereo: {epipolar_tolerance_px: 3.0, epipolar_fraction: 0.25, min_depth_m: 0.25,
      max_depth_m: 4.0, max_area_ratio: 2.0, max_width_ratio: 1.25, axis_line_px: 0.05,
      axis_end_px: 0.15, axis_elevation_std_deg: 8.0, right_search_window: true,
      end_ellipse_max_deg: 30.0, end_ellipse_elevation_std_deg: 4.0, end_cap_face: true,
      end_cap_min_contrast: 0.0, end_tip_px: 0.35, end_tip_scale_std: 0.01,
      end_tip_bias_px: 0.2, centroid_depth_std: 0.01, end_tip_axis_std_deg: 0.09}
    saliency: {window_s: 0.6, time_constant_s: 0.2, detrend: true, position_weight: 10000.0,
      orientation_weight: 10.0, min_saliency: 0.5, hysteresis_margin: 0.7, hold_time_constant_s: 3.0,
      lost_timeout_s: 2.0, min_samples: 4, max_speed_mps: 1.5,
      rest_jump_m: 0.03, rest_speed_mps: 0.05, jump_ratio: 4.0}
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
    pipeline: {max_head_extrapolation_s: 0.1, max_head_error_rad: 0.002, max_pending_pairs: 3,
               max_pair_skew_s: 0.0}
    objects: [red, green, blue, yellow]
    red:
      hsv_ranges: [0, 120, 60, 8, 255, 255, 170, 120, 60, 179, 255, 255]
      min_area_px: 40.0
      max_area_px: 80000.0
      min_elongation: 2.0
      rgba: [0.9, 0.1, 0.1, 1.0]
      shape: none
      size_m: [0.0, 0.0, 0.0]
      profile: [1.0, 0.0, 1.0, 1.0]
    green:
      hsv_ranges: [45, 100, 50, 80, 255, 255]
      min_area_px: 40.0
      max_area_px: 80000.0
      min_elongation: 2.0
      rgba: [0.1, 0.8, 0.2, 1.0]
      shape: none
      size_m: [0.0, 0.0, 0.0]
      profile: [1.0, 0.0, 1.0, 1.0]
    blue:
      hsv_ranges: [100, 120, 50, 128, 255, 255]
      min_area_px: 40.0
      max_area_px: 80000.0
      min_elongation: 2.0
      rgba: [0.1, 0.3, 0.9, 1.0]
      shape: none
      size_m: [0.0, 0.0, 0.0]
      profile: [1.0, 0.0, 1.0, 1.0]
    yellow:
      hsv_ranges: [20, 120, 80, 35, 255, 255]
      min_area_px: 40.0
      max_area_px: 80000.0
      min_elongation: 2.0
      rgba: [0.95, 0.85, 0.1, 1.0]
      shape: none
      size_m: [0.0, 0.0, 0.0]
      profile: [1.0, 0.0, 1.0, 1.0]
    image_transport: auto
    pan_joint: head_pan
    tilt_joint: head_tilt
    warn_throttle_s: 2.0
    history_depth: 600
