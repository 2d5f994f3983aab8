# Object parameters of the 'pour' scenes: shape priors with the measured object sizes (metres) and
# the soft segmentation edges (sub-pixel silhouettes, also against other colours); the rest is default:
#   ts_track BAG --params src/ts_tracker/config/objects/pour.yaml
#   tracker --ros-args --params-file src/ts_tracker/config/objects/pour.yaml
tracker:
  ros__parameters:
    blue: {shape: cylinder, size_m: [0.07, 0.07, 0.1]}  # the glass; the bottle has no prior
    segmentation: {edge_ramp: 15.0, hue_ramp: 20.0}
