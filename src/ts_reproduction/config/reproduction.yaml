reproduction:
  ros__parameters:
    urdf: ''
    auto_place: true
    base_position: [0.0, 0.0, 0.0]
    base_yaw: 0.0
    active_joints: ['']
    hands: ['']
    replan_period_s: 1.0
    replan_threshold_m: 0.01
    n_attractors: 12
    max_iterations: 40
    seed: 0
