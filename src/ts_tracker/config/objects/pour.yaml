# Shape priors of the objects of the 'pour' scenes (measured object sizes, metres); the rest of the
# parameters are the defaults. Use: ts_track BAG --params src/ts_tracker/config/objects/pour.yaml
# or tracker --ros-args --params-file src/ts_tracker/config/objects/pour.yaml
tracker:
  ros__parameters:
    blue: {shape: cylinder, size_m: [0.07, 0.07, 0.1]}  # the glass; the bottle has no prior
