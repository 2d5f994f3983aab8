# Plug-in-Gait upper-body marker set (Vicon Plug-in Gait reference guide names) mapped onto the
# 49-DOF model. Offsets are in the segment frame (x forward, y left, z up in the rest posture;
# origin at the segment's proximal joint) in metres for the reference stature below; they are
# scaled by stature / reference_height_m. A recorded label matches with or without a subject
# prefix ("Derrick:LSHO" matches LSHO).
name: plug_in_gait_upper_body
reference_height_m: 1.8
markers:
  LFHD: {segment: head, offset: [0.09, 0.055, 0.10]}
  RFHD: {segment: head, offset: [0.09, -0.055, 0.10]}
  LBHD: {segment: head, offset: [-0.09, 0.055, 0.08]}
  RBHD: {segment: head, offset: [-0.09, -0.055, 0.08]}
  C7: {segment: thorax_upper, offset: [-0.07, 0.0, 0.125]}
  CLAV: {segment: thorax_upper, offset: [0.075, 0.0, 0.08]}
  RBAK: {segment: thorax_upper, offset: [-0.11, -0.08, 0.0], weight: 0.5}
  STRN: {segment: thorax_lower, offset: [0.10, 0.0, 0.0]}
  T10: {segment: thorax_lower, offset: [-0.10, 0.0, 0.02]}
  LASI: {segment: pelvis, offset: [0.07, 0.12, 0.07]}
  RASI: {segment: pelvis, offset: [0.07, -0.12, 0.07]}
  LPSI: {segment: pelvis, offset: [-0.10, 0.05, 0.10]}
  RPSI: {segment: pelvis, offset: [-0.10, -0.05, 0.10]}
  LSHO: {segment: l_clavicle, offset: [-0.072, 0.168, 0.058]}
  RSHO: {segment: r_clavicle, offset: [-0.072, -0.168, 0.058]}
  LUPA: {segment: l_upper_arm, offset: [-0.01, 0.05, -0.15], weight: 0.5}
  RUPA: {segment: r_upper_arm, offset: [-0.01, -0.05, -0.15], weight: 0.5}
  LELB: {segment: l_upper_arm, offset: [0.0, 0.035, -0.291]}
  RELB: {segment: r_upper_arm, offset: [0.0, -0.035, -0.291]}
  LFRM: {segment: l_forearm_distal, offset: [0.0, 0.035, -0.14], weight: 0.5}
  RFRM: {segment: r_forearm_distal, offset: [0.0, -0.035, -0.14], weight: 0.5}
  LWRA: {segment: l_forearm_distal, offset: [0.025, 0.0, -0.278]}
  RWRA: {segment: r_forearm_distal, offset: [0.025, 0.0, -0.278]}
  LWRB: {segment: l_forearm_distal, offset: [-0.025, 0.0, -0.278]}
  RWRB: {segment: r_forearm_distal, offset: [-0.025, 0.0, -0.278]}
  LFIN: {segment: l_hand, offset: [0.02, 0.015, -0.085]}
  RFIN: {segment: r_hand, offset: [0.02, -0.015, -0.085]}
