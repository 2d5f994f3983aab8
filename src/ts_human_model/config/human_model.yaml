human_model:
  ros__parameters:
    marker_map: plug_in_gait_upper_body
    height_m: 1.8
    mass_kg: 81.4
    effort_weight: 0.5
    discomfort_weight: 0.5
    important_threshold: 0.25
    static_speed: 0.05
    speed_window_s: 0.2
    ik_iterations: 3
    ik_damping: 0.01
    min_markers: 4
    history_depth: 12000
    marker_queue_depth: 6000
