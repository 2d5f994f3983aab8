# Shape priors of the objects of the 'place' scenes (measured object sizes, metres); the rest of the
# parameters are the defaults. Use: ts_track BAG --params src/ts_tracker/config/objects/place.yaml
# or tracker --ros-args --params-file src/ts_tracker/config/objects/place.yaml
tracker:
  ros__parameters:
    red: {shape: cylinder, size_m: [0.06, 0.06, 0.09]}
    yellow: {shape: box, size_m: [0.07, 0.05, 0.05]}
