# Shape priors of the objects of the 'basket' scenes (measured object sizes, metres); the rest of the
# parameters are the defaults. Use: ts_track BAG --params src/ts_tracker/config/objects/basket.yaml
# or tracker --ros-args --params-file src/ts_tracker/config/objects/basket.yaml
tracker:
  ros__parameters:
    red: {shape: box, size_m: [0.05, 0.05, 0.05]}
    blue: {shape: box, size_m: [0.16, 0.16, 0.09]}  # the open container's outer walls
