name: gesture
description: 'An object is lifted and moved along the same figure-eight in the vertical
  plane from varying start points: the shape is the same relative to the start, the
  absolute positions are not.

  '
n_demonstrations: 4
rate_hz: 15
duration_s: 3.2
duration_jitter: 0.15
warp_strength: 0.25
pause_s: 0.5
table_height: 0.75
min_separation_m: 0.12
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
  yellow:
    shape: box
    size:
    - 0.06
    - 0.06
    - 0.06
    color: yellow
    region:
      x:
      - -0.15
      - 0.3
      y:
      - -0.3
      - 0.3
    yaw_deg:
    - -30
    - 30
moving:
- yellow
keyframes:
- t: 0.0
  frame: start
  position:
  - 0.0
  - 0.0
  - 0.0
- t: 0.12
  frame: start
  position:
  - 0.0
  - 0.0
  - 0.1
- t: 0.24
  frame: start
  position:
  - 0.0
  - 0.08
  - 0.16
- t: 0.36
  frame: start
  position:
  - 0.0
  - 0.0
  - 0.22
- t: 0.48
  frame: start
  position:
  - 0.0
  - -0.08
  - 0.16
- t: 0.6
  frame: start
  position:
  - 0.0
  - 0.0
  - 0.12
- t: 0.72
  frame: start
  position:
  - 0.0
  - 0.08
  - 0.08
- t: 0.84
  frame: start
  position:
  - 0.0
  - 0.0
  - 0.04
- t: 0.94
  frame: start
  position:
  - 0.0
  - -0.08
  - 0.08
- t: 1.0
  frame: start
  position:
  - 0.0
  - -0.05
  - 0.12
expected_task_spaces:
- kind: A.3
  objects:
  - yellow
equivalent_task_spaces:
- kind: A.3
  objects:
  - salient
