# The marker set of pyomeca's markers_analogs.c3d (seated subject, right arm; labels as
# recorded after the "Daphnee:" prefix) mapped onto the 49-DOF model. Same conventions as
# plug_in_gait_upper_body.yaml (segment frame offsets in metres for reference_height_m).
name: pyomeca_right_arm
reference_height_m: 1.8
markers:
  ASISr: {segment: pelvis, offset: [0.07, -0.12, 0.07]}
  ASISl: {segment: pelvis, offset: [0.07, 0.12, 0.07]}
  PSISr: {segment: pelvis, offset: [-0.10, -0.05, 0.10]}
  PSISl: {segment: pelvis, offset: [-0.10, 0.05, 0.10]}
  STER: {segment: thorax_upper, offset: [0.075, 0.0, 0.08]}
  T1: {segment: thorax_upper, offset: [-0.07, 0.0, 0.11]}
  XIPH: {segment: thorax_lower, offset: [0.10, 0.0, 0.0]}
  T10: {segment: thorax_lower, offset: [-0.10, 0.0, 0.02]}
  CLAV_SC: {segment: r_clavicle, offset: [0.01, -0.01, 0.015], weight: 0.5}
  ACRO_tip: {segment: r_clavicle, offset: [-0.072, -0.168, 0.058]}
  DELT: {segment: r_upper_arm, offset: [0.02, -0.045, -0.10], weight: 0.5}
  ARMl: {segment: r_upper_arm, offset: [0.0, -0.05, -0.15], weight: 0.5}
  EPICl: {segment: r_upper_arm, offset: [0.0, -0.035, -0.291]}
  EPICm: {segment: r_upper_arm, offset: [0.0, 0.035, -0.291]}
  STYLr: {segment: r_forearm_distal, offset: [0.025, 0.0, -0.278]}
  STYLu: {segment: r_forearm_distal, offset: [-0.025, 0.0, -0.278]}
  INDEX: {segment: r_hand, offset: [0.03, 0.0, -0.085]}
  LASTC: {segment: r_hand, offset: [-0.03, 0.0, -0.08]}
