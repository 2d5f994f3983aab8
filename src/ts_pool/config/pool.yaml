pool:
  ros__parameters:
    dt: 0.05
    max_gap_s: 1.0
    min_duration_s: 0.2
    objects: ['']
    role_spaces: true
    finalize_after_s: 0.0
    boundary_grace_s: 1.0
    reorder_window_s: 30.0
    state_dir: ''
    history_depth: 12000
    history_wait_s: 10.0
    object_topics: ['/tracker/objects', '/human_model/hands']
