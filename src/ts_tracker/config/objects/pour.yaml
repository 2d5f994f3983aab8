# Object parameters of the 'pour' scenes: shape priors with the measured object sizes (metres), the
# bottle's profile (radius / half diameter, height / height pairs from the bottom up, as measured
# on the bundled bottle) and the soft segmentation edges with matted (linear) edge coverage; the
# rest is default:
#   ts_track BAG --params src/ts_tracker/config/objects/pour.yaml
#   tracker --ros-args --params-file src/ts_tracker/config/objects/pour.yaml
tracker:
  ros__parameters:
    blue: {shape: cylinder, size_m: [0.07, 0.07, 0.1]}  # the glass
    green: {shape: bottle, size_m: [0.065, 0.065, 0.2],
            profile: [1.0, 0.0, 1.0, 0.62, 0.75, 0.72, 0.36, 0.8, 0.36, 1.0]}
    segmentation: {edge_ramp: 15.0, hue_ramp: 20.0, linear_edges: true}
    # lit from above: the bottle's bottom face is darker than its body wherever a view sees it
    # (41-55 luma levels on seed 11's pour, 15 on seed 53's), so before one has been seen a face
    # is assumed at least 10 darker
    stereo: {end_cap_min_contrast: 10.0}
