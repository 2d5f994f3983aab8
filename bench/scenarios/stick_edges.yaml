# Tracker parameters for bench/scenarios/stick_*.yaml: the scene object files' soft and linear
# edges, no shape model (what a tracker knows of an object of which only the colour is given):
#   ts_track BAG --evaluate --params bench/scenarios/stick_edges.yaml
tracker:
  ros__parameters:
    segmentation: {edge_ramp: 15.0, hue_ramp: 20.0, linear_edges: true}
