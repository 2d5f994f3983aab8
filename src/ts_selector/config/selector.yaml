selector:
  ros__parameters:
    min_score: 0.6
    relative_threshold: 0.6
    conflict_method: jacobian
    blending: eq8
    orientation_length_m: 0.1
    noise_floor_m: 0.005
    static_threshold_m: 0.05
    motion_window: 7
    trim_fraction: 0.25
    w_max: 1.0
    sigma_max_m: 0.05
    variance_weight: 1.0
    attention_weight: 0.5
    boundary_grace_s: 1.0
    history_depth: 12000
    history_wait_s: 10.0
