# Object parameters of the 'basket' scenes: shape priors with the measured object sizes (metres) and
# the soft segmentation edges with matted (linear) edge coverage; the rest is default:
#   ts_track BAG --params src/ts_tracker/config/objects/basket.yaml
#   tracker --ros-args --params-file src/ts_tracker/config/objects/basket.yaml
tracker:
  ros__parameters:
    red: {shape: box, size_m: [0.05, 0.05, 0.05]}
    blue: {shape: box, size_m: [0.16, 0.16, 0.09]}  # the open container's outer walls
    segmentation: {edge_ramp: 15.0, hue_ramp: 20.0, linear_edges: true}
