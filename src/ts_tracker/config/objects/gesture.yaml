# Object parameters of the 'gesture' scenes: shape priors with the measured object sizes (metres) and
# the soft segmentation edges with matted (linear) edge coverage; the rest is default:
#   ts_track BAG --params src/ts_tracker/config/objects/gesture.yaml
#   tracker --ros-args --params-file src/ts_tracker/config/objects/gesture.yaml
tracker:
  ros__parameters:
    yellow: {shape: box, size_m: [0.06, 0.06, 0.06]}
    segmentation: {edge_ramp: 15.0, hue_ramp: 20.0, linear_edges: true}
