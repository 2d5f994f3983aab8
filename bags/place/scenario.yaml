name: place
description: 'An object is put down at one fixed spot on the table from varying starts:
  a quick lift, then a small circle above the spot and the lowering, all fixed in
  world. A yellow box stands by as a distractor at a random place.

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
  red:
    shape: cylinder
    size:
    - 0.06
    - 0.06
    - 0.09
    color: red
    region:
      x:
      - -0.15
      - 0.3
      y:
      - -0.35
      - -0.08
  yellow:
    shape: box
    size:
    - 0.07
    - 0.05
    - 0.05
    color: yellow
    region:
      x:
      - -0.2
      - 0.35
      y:
      - 0.3
      - 0.42
    yaw_deg:
    - -30
    - 30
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
  frame: world
  position:
  - 0.1
  - 0.15
  - 0.95
- t: 0.36
  frame: world
  position:
  - 0.16
  - 0.15
  - 0.91
- t: 0.52
  frame: world
  position:
  - 0.1
  - 0.21
  - 0.88
- t: 0.68
  frame: world
  position:
  - 0.04
  - 0.15
  - 0.86
- t: 0.84
  frame: world
  position:
  - 0.1
  - 0.11
  - 0.84
- t: 1.0
  frame: world
  position:
  - 0.1
  - 0.15
  - 0.795
expected_task_spaces:
- kind: A.1
  objects:
  - red
equivalent_task_spaces:
- kind: A.1
  objects:
  - salient
