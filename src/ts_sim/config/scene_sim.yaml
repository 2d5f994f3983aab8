# Defaults of the scene_sim node (ts_sim.scene_sim_node.PARAMETERS holds the descriptions).
scene_sim:
  ros__parameters:
    scenario: leapfrog
    seed: 7
    n_demonstrations: 0
    rate_hz: 15.0
    joint_state_rate_hz: 30.0
    real_time_factor: 1.0
    loop: true
    publish_raw: true
    publish_compressed: true
    jpeg_quality: 75
    jpeg_chroma: 420
    noise_sigma: 1.5
    publish_clock: true
    internal_gaze: false
    initial_pan: 0.0
    initial_tilt: 0.45
