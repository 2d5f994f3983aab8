# Shape priors of the objects of the 'leapfrog' scenes (measured object sizes, metres); the rest of the
# parameters are the defaults. Use: ts_track BAG --params src/ts_tracker/config/objects/leapfrog.yaml
# or tracker --ros-args --params-file src/ts_tracker/config/objects/leapfrog.yaml
tracker:
  ros__parameters:
    red: {shape: box, size_m: [0.06, 0.06, 0.07]}
    green: {shape: cylinder, size_m: [0.065, 0.065, 0.07]}
