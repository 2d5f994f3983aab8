name: stick_box
description: >
  The pour scene with a plain elongated object instead of the bottle: a green box 4 x 4 x 20 cm
  (a stick) lifted, tilted over the glass up to 88 degrees and set upright again. For measuring
  the axis error of elongated objects other than the bottle (docs/tracker.md, "Elongated objects
  other than the bottle"); not a bundled bag.
n_demonstrations: 4
rate_hz: 15
duration_s: 3.2
duration_jitter: 0.15
warp_strength: 0.25
pause_s: 0.5
table_height: 0.75
min_separation_m: 0.14
shake: {duration_s: 0.8, amplitude_m: 0.03, frequency_hz: 2.5, wobble_deg: 12}
tilt_axis: [-1.0, 0.0, 0.0]
objects:
  green: {shape: box, size: [0.04, 0.04, 0.2], color: green,
          region: {x: [-0.15, 0.25], y: [-0.35, -0.1]}}
  blue: {shape: cylinder, size: [0.07, 0.07, 0.1], color: blue,
         region: {x: [-0.1, 0.3], y: [-0.05, 0.3]}}
moving: [green]
keyframes:
  - {t: 0.0, frame: start, position: [0.0, 0.0, 0.0], tilt_deg: 0}
  - {t: 0.06, frame: start, position: [0.0, 0.0, 0.06], tilt_deg: 0}
  - {t: 0.2, frame: blue, position: [0.0, -0.11, 0.17], tilt_deg: 0}
  - {t: 0.4, frame: blue, position: [0.0, -0.09, 0.13], tilt_deg: 80}
  - {t: 0.7, frame: blue, position: [0.0, -0.085, 0.12], tilt_deg: 88}
  - {t: 0.88, frame: blue, position: [0.0, -0.10, 0.15], tilt_deg: 20}
  - {t: 1.0, frame: blue, position: [0.0, -0.11, 0.15], tilt_deg: 0}
expected_task_spaces:
  - {kind: A.2, objects: [green]}
  - {kind: A.4, objects: [green, blue]}
equivalent_task_spaces:
  - {kind: A.2, objects: [salient]}
  - {kind: A.5, objects: [salient, other]}
