# Tracker parameters for bench/scenarios/stick_*.yaml: the stick modelled as a surface of
# revolution of constant radius (the bottle prior with a cylinder's profile), the glass as a
# cylinder, soft and linear edges as in the scene object files:
#   ts_track BAG --evaluate --params bench/scenarios/stick_revolution.yaml
tracker:
  ros__parameters:
    green: {shape: bottle, size_m: [0.04, 0.04, 0.2], profile: [1.0, 0.0, 1.0, 1.0]}
    blue: {shape: cylinder, size_m: [0.07, 0.07, 0.1]}
    segmentation: {edge_ramp: 15.0, hue_ramp: 20.0, linear_edges: true}
    stereo: {end_cap_min_contrast: 10.0}
