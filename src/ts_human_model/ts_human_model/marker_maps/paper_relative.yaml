# The paper's mapping (section V-C): hand markers relative to the shoulder markers and the
# absolute head position, plus the trunk markers that hold the pelvis and spine. Same landmarks
# as the Plug-in-Gait upper-body map; "relative_to" makes the task the difference vector.
name: paper_relative
reference_height_m: 1.8
markers:
  LFHD: {segment: head, offset: [0.09, 0.055, 0.10]}
  RFHD: {segment: head, offset: [0.09, -0.055, 0.10]}
  LBHD: {segment: head, offset: [-0.09, 0.055, 0.08]}
  RBHD: {segment: head, offset: [-0.09, -0.055, 0.08]}
  C7: {segment: thorax_upper, offset: [-0.07, 0.0, 0.125]}
  CLAV: {segment: thorax_upper, offset: [0.075, 0.0, 0.08]}
  STRN: {segment: thorax_lower, offset: [0.10, 0.0, 0.0]}
  T10: {segment: thorax_lower, offset: [-0.10, 0.0, 0.02]}
  LSHO: {segment: l_clavicle, offset: [-0.072, 0.168, 0.058]}
  RSHO: {segment: r_clavicle, offset: [-0.072, -0.168, 0.058]}
  LELB: {segment: l_upper_arm, offset: [0.0, 0.035, -0.291], relative_to: LSHO}
  RELB: {segment: r_upper_arm, offset: [0.0, -0.035, -0.291], relative_to: RSHO}
  LWRA: {segment: l_forearm_distal, offset: [0.025, 0.0, -0.278], relative_to: LSHO}
  RWRA: {segment: r_forearm_distal, offset: [0.025, 0.0, -0.278], relative_to: RSHO}
  LWRB: {segment: l_forearm_distal, offset: [-0.025, 0.0, -0.278], relative_to: LSHO}
  RWRB: {segment: r_forearm_distal, offset: [-0.025, 0.0, -0.278], relative_to: RSHO}
  LFIN: {segment: l_hand, offset: [0.02, 0.015, -0.085], relative_to: LSHO}
  RFIN: {segment: r_hand, offset: [0.02, -0.015, -0.085], relative_to: RSHO}
