# Shape priors of the objects of the 'gesture' scenes (measured object sizes, metres); the rest of the
# parameters are the defaults. Use: ts_track BAG --params src/ts_tracker/config/objects/gesture.yaml
# or tracker --ros-args --params-file src/ts_tracker/config/objects/gesture.yaml
tracker:
  ros__parameters:
    yellow: {shape: box, size_m: [0.06, 0.06, 0.06]}
