# Object parameters of the 'leapfrog' scenes: shape priors with the measured object sizes (metres) and
# the soft segmentation edges with matted (linear) edge coverage; the rest is default:
#   ts_track BAG --params src/ts_tracker/config/objects/leapfrog.yaml
#   tracker --ros-args --params-file src/ts_tracker/config/objects/leapfrog.yaml
tracker:
  ros__parameters:
    red: {shape: box, size_m: [0.06, 0.06, 0.07]}
    green: {shape: cylinder, size_m: [0.065, 0.065, 0.07]}
    segmentation: {edge_ramp: 15.0, hue_ramp: 20.0, linear_edges: true}
