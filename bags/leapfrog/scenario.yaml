name: leapfrog
description: 'Paper Fig. 2: one object is moved over the other. The demonstrations
  happen at different absolute positions and not always with the same object moving;
  the teacher shakes the object that will move. Only the position relative to the
  salient object is the same every time.

  '
n_demonstrations: 4
rate_hz: 15
duration_s: 3.0
duration_jitter: 0.15
warp_strength: 0.25
pause_s: 0.5
table_height: 0.75
min_separation_m: 0.1
shake:
  duration_s: 0.8
  amplitude_m: 0.03
  frequency_hz: 2.5
  wobble_deg: 12
tilt_axis:
- 1.0
- 0.0
- 0.0
objects:
  red:
    shape: box
    size:
    - 0.06
    - 0.06
    - 0.07
    color: red
    region:
      x:
      - -0.15
      - 0.3
      y:
      - -0.3
      - 0.3
    yaw_deg:
    - -20
    - 20
  green:
    shape: cylinder
    size:
    - 0.065
    - 0.065
    - 0.07
    color: green
    region:
      x:
      - -0.15
      - 0.3
      y:
      - -0.3
      - 0.3
moving:
- red
- green
keyframes:
- t: 0.0
  frame: other
  position:
  - 0.0
  - -0.15
  - 0.0
  jitter_m: 0.03
- t: 0.25
  frame: other
  position:
  - 0.0
  - -0.12
  - 0.1
- t: 0.5
  frame: other
  position:
  - 0.0
  - 0.0
  - 0.17
- t: 0.75
  frame: other
  position:
  - 0.0
  - 0.12
  - 0.1
- t: 1.0
  frame: other
  position:
  - 0.0
  - 0.15
  - 0.0
expected_task_spaces:
- kind: A.5
  objects:
  - salient
  - other
equivalent_task_spaces: []
