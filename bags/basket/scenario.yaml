name: basket
description: 'An object is put into a basket-like container that stands somewhere
  else in every demonstration: a quick lift, then a long approach, a circle over the
  rim and the lowering, all relative to the container (paper section I).

  '
n_demonstrations: 4
rate_hz: 15
duration_s: 3.2
duration_jitter: 0.15
warp_strength: 0.25
pause_s: 0.5
table_height: 0.75
min_separation_m: 0.2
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
    - 0.05
    - 0.05
    - 0.05
    color: red
    region:
      x:
      - -0.15
      - 0.3
      y:
      - -0.35
      - 0.35
    yaw_deg:
    - -30
    - 30
  blue:
    shape: basket
    size:
    - 0.16
    - 0.16
    - 0.09
    color: blue
    region:
      x:
      - -0.1
      - 0.3
      y:
      - -0.3
      - 0.3
    yaw_deg:
    - -15
    - 15
moving:
- red
keyframes:
- t: 0.0
  frame: start
  position:
  - 0.0
  - 0.0
  - 0.0
- t: 0.06
  frame: start
  position:
  - 0.0
  - 0.0
  - 0.06
- t: 0.2
  frame: blue
  position:
  - 0.0
  - 0.0
  - 0.22
- t: 0.36
  frame: blue
  position:
  - 0.06
  - 0.06
  - 0.17
- t: 0.52
  frame: blue
  position:
  - 0.06
  - -0.06
  - 0.15
- t: 0.68
  frame: blue
  position:
  - -0.06
  - -0.06
  - 0.13
- t: 0.84
  frame: blue
  position:
  - -0.04
  - 0.04
  - 0.11
- t: 1.0
  frame: blue
  position:
  - 0.0
  - 0.0
  - -0.005
expected_task_spaces:
- kind: A.4
  objects:
  - red
  - blue
equivalent_task_spaces:
- kind: A.5
  objects:
  - salient
  - other
