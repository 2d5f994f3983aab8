<?xml version="1.0"?>
<robot name="human49">
  <material name="skin"><color rgba="0.85 0.7 0.6 1"/></material>
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0.0585227" rpy="0 0 0"/>
      <mass value="9.09238"/>
      <inertia ixx="0.0780359" ixy="0" ixz="0" iyy="0.0626394" iyz="0" izz="0.0710919"/>
    </inertial>
    <visual><origin xyz="0 0 0.036" rpy="0 1.5708 -1.5708"/><geometry><cylinder radius="0.099" length="0.144"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 0.036" rpy="0 1.5708 -1.5708"/><geometry><cylinder radius="0.099" length="0.144"/></geometry></collision>
    <visual><origin xyz="0 0.072 0.036" rpy="0 0 0"/><geometry><sphere radius="0.099"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0.072 0.036" rpy="0 0 0"/><geometry><sphere radius="0.099"/></geometry></collision>
    <visual><origin xyz="0 -0.072 0.036" rpy="0 0 0"/><geometry><sphere radius="0.099"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 -0.072 0.036" rpy="0 0 0"/><geometry><sphere radius="0.099"/></geometry></collision>
  </link>
  <link name="abdomen_lumbar_flexion_link"/>
  <joint name="lumbar_flexion" type="revolute">
    <parent link="pelvis"/>
    <child link="abdomen_lumbar_flexion_link"/>
    <origin xyz="0 0 0.150638" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.523599" upper="1.0472" effort="300" velocity="10"/>
  </joint>
  <link name="abdomen_lumbar_lateral_link"/>
  <joint name="lumbar_lateral" type="revolute">
    <parent link="abdomen_lumbar_flexion_link"/>
    <child link="abdomen_lumbar_lateral_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.436332" upper="0.436332" effort="300" velocity="10"/>
  </joint>
  <link name="abdomen">
    <inertial>
      <origin xyz="0 0 0.122497" rpy="0 0 0"/>
      <mass value="13.2926"/>
      <inertia ixx="0.153302" ixy="0" ixz="0" iyy="0.0967944" iyz="0" izz="0.144525"/>
    </inertial>
    <visual><origin xyz="0 0 0.122542" rpy="0 0 0"/><geometry><cylinder radius="0.108" length="0.155962"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 0.122542" rpy="0 0 0"/><geometry><cylinder radius="0.108" length="0.155962"/></geometry></collision>
    <visual><origin xyz="0 0 0.0445606" rpy="0 0 0"/><geometry><sphere radius="0.108"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 0.0445606" rpy="0 0 0"/><geometry><sphere radius="0.108"/></geometry></collision>
    <visual><origin xyz="0 0 0.200523" rpy="0 0 0"/><geometry><sphere radius="0.108"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 0.200523" rpy="0 0 0"/><geometry><sphere radius="0.108"/></geometry></collision>
  </link>
  <joint name="lumbar_rotation" type="revolute">
    <parent link="abdomen_lumbar_lateral_link"/>
    <child link="abdomen"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.261799" upper="0.261799" effort="300" velocity="10"/>
  </joint>
  <link name="thorax_lower_thoracic_lower_flexion_link"/>
  <joint name="thoracic_lower_flexion" type="revolute">
    <parent link="abdomen"/>
    <child link="thorax_lower_thoracic_lower_flexion_link"/>
    <origin xyz="0 0 0.222803" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.261799" upper="0.523599" effort="300" velocity="10"/>
  </joint>
  <link name="thorax_lower_thoracic_lower_lateral_link"/>
  <joint name="thoracic_lower_lateral" type="revolute">
    <parent link="thorax_lower_thoracic_lower_flexion_link"/>
    <child link="thorax_lower_thoracic_lower_lateral_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.261799" upper="0.261799" effort="300" velocity="10"/>
  </joint>
  <link name="thorax_lower">
    <inertial>
      <origin xyz="0 0 0.0625761" rpy="0 0 0"/>
      <mass value="1.29655"/>
      <inertia ixx="0.0416439" ixy="0" ixz="0" iyy="0.0167431" iyz="0" izz="0.0352773"/>
    </inertial>
    <visual><origin xyz="0 0 0.0625761" rpy="0 1.5708 -1.5708"/><geometry><cylinder radius="0.108" length="0.108"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 0.0625761" rpy="0 1.5708 -1.5708"/><geometry><cylinder radius="0.108" length="0.108"/></geometry></collision>
    <visual><origin xyz="0 0.054 0.0625761" rpy="0 0 0"/><geometry><sphere radius="0.108"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0.054 0.0625761" rpy="0 0 0"/><geometry><sphere radius="0.108"/></geometry></collision>
    <visual><origin xyz="0 -0.054 0.0625761" rpy="0 0 0"/><geometry><sphere radius="0.108"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 -0.054 0.0625761" rpy="0 0 0"/><geometry><sphere radius="0.108"/></geometry></collision>
  </link>
  <joint name="thoracic_lower_rotation" type="revolute">
    <parent link="thorax_lower_thoracic_lower_lateral_link"/>
    <child link="thorax_lower"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.349066" upper="0.349066" effort="300" velocity="10"/>
  </joint>
  <link name="thorax_upper_thoracic_upper_flexion_link"/>
  <joint name="thoracic_upper_flexion" type="revolute">
    <parent link="thorax_lower"/>
    <child link="thorax_upper_thoracic_upper_flexion_link"/>
    <origin xyz="0 0 0.125152" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.261799" upper="0.523599" effort="300" velocity="10"/>
  </joint>
  <link name="thorax_upper_thoracic_upper_lateral_link"/>
  <joint name="thoracic_upper_lateral" type="revolute">
    <parent link="thorax_upper_thoracic_upper_flexion_link"/>
    <child link="thorax_upper_thoracic_upper_lateral_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.261799" upper="0.261799" effort="300" velocity="10"/>
  </joint>
  <link name="thorax_upper">
    <inertial>
      <origin xyz="0 0 0.0625761" rpy="0 0 0"/>
      <mass value="11.6949"/>
      <inertia ixx="0.375629" ixy="0" ixz="0" iyy="0.151024" iyz="0" izz="0.318203"/>
    </inertial>
    <visual><origin xyz="0 0 0.0375457" rpy="0 1.5708 -1.5708"/><geometry><cylinder radius="0.1044" length="0.126"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 0.0375457" rpy="0 1.5708 -1.5708"/><geometry><cylinder radius="0.1044" length="0.126"/></geometry></collision>
    <visual><origin xyz="0 0.063 0.0375457" rpy="0 0 0"/><geometry><sphere radius="0.1044"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0.063 0.0375457" rpy="0 0 0"/><geometry><sphere radius="0.1044"/></geometry></collision>
    <visual><origin xyz="0 -0.063 0.0375457" rpy="0 0 0"/><geometry><sphere radius="0.1044"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 -0.063 0.0375457" rpy="0 0 0"/><geometry><sphere radius="0.1044"/></geometry></collision>
  </link>
  <joint name="thoracic_upper_rotation" type="revolute">
    <parent link="thorax_upper_thoracic_upper_lateral_link"/>
    <child link="thorax_upper"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.349066" upper="0.349066" effort="300" velocity="10"/>
  </joint>
  <link name="neck_cervical_lower_flexion_link"/>
  <joint name="cervical_lower_flexion" type="revolute">
    <parent link="thorax_upper"/>
    <child link="neck_cervical_lower_flexion_link"/>
    <origin xyz="0 0 0.125152" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.698132" upper="0.698132" effort="300" velocity="10"/>
  </joint>
  <link name="neck_cervical_lower_lateral_link"/>
  <joint name="cervical_lower_lateral" type="revolute">
    <parent link="neck_cervical_lower_flexion_link"/>
    <child link="neck_cervical_lower_lateral_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523599" upper="0.523599" effort="300" velocity="10"/>
  </joint>
  <link name="neck">
  </link>
  <joint name="cervical_lower_rotation" type="revolute">
    <parent link="neck_cervical_lower_lateral_link"/>
    <child link="neck"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.698132" upper="0.698132" effort="300" velocity="10"/>
  </joint>
  <link name="head_cervical_upper_flexion_link"/>
  <joint name="cervical_upper_flexion" type="revolute">
    <parent link="neck"/>
    <child link="head_cervical_upper_flexion_link"/>
    <origin xyz="0 0 0.0753395" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.436332" upper="0.436332" effort="300" velocity="10"/>
  </joint>
  <link name="head_cervical_upper_lateral_link"/>
  <joint name="cervical_upper_lateral" type="revolute">
    <parent link="head_cervical_upper_flexion_link"/>
    <child link="head_cervical_upper_lateral_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.174533" upper="0.174533" effort="300" velocity="10"/>
  </joint>
  <link name="head">
    <inertial>
      <origin xyz="0 0 0.0257159" rpy="0 0 0"/>
      <mass value="5.64916"/>
      <inertia ixx="0.0466878" ixy="0" ixz="0" iyy="0.0503689" iyz="0" izz="0.0346813"/>
    </inertial>
    <visual><origin xyz="0.018 0 0.09" rpy="0 0 0"/><geometry><cylinder radius="0.099" length="0.072"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0.018 0 0.09" rpy="0 0 0"/><geometry><cylinder radius="0.099" length="0.072"/></geometry></collision>
    <visual><origin xyz="0.018 0 0.054" rpy="0 0 0"/><geometry><sphere radius="0.099"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0.018 0 0.054" rpy="0 0 0"/><geometry><sphere radius="0.099"/></geometry></collision>
    <visual><origin xyz="0.018 0 0.126" rpy="0 0 0"/><geometry><sphere radius="0.099"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0.018 0 0.126" rpy="0 0 0"/><geometry><sphere radius="0.099"/></geometry></collision>
  </link>
  <joint name="cervical_upper_rotation" type="revolute">
    <parent link="head_cervical_upper_lateral_link"/>
    <child link="head"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.698132" upper="0.698132" effort="300" velocity="10"/>
  </joint>
  <link name="l_clavicle_l_sc_elevation_link"/>
  <joint name="l_sc_elevation" type="revolute">
    <parent link="thorax_upper"/>
    <child link="l_clavicle_l_sc_elevation_link"/>
    <origin xyz="0.063 0.0216 0.0531522" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.174533" upper="0.785398" effort="300" velocity="10"/>
  </joint>
  <link name="l_clavicle_l_sc_protraction_link"/>
  <joint name="l_sc_protraction" type="revolute">
    <parent link="l_clavicle_l_sc_elevation_link"/>
    <child link="l_clavicle_l_sc_protraction_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.436332" upper="0.436332" effort="300" velocity="10"/>
  </joint>
  <link name="l_clavicle">
  </link>
  <joint name="l_sc_rotation" type="revolute">
    <parent link="l_clavicle_l_sc_protraction_link"/>
    <child link="l_clavicle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174533" upper="0.698132" effort="300" velocity="10"/>
  </joint>
  <link name="l_upper_arm_l_shoulder_flexion_link"/>
  <joint name="l_shoulder_flexion" type="revolute">
    <parent link="l_clavicle"/>
    <child link="l_upper_arm_l_shoulder_flexion_link"/>
    <origin xyz="-0.072 0.1584 0.018" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.0472" upper="2.96706" effort="300" velocity="10"/>
  </joint>
  <link name="l_upper_arm_l_shoulder_abduction_link"/>
  <joint name="l_shoulder_abduction" type="revolute">
    <parent link="l_upper_arm_l_shoulder_flexion_link"/>
    <child link="l_upper_arm_l_shoulder_abduction_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523599" upper="2.79253" effort="300" velocity="10"/>
  </joint>
  <link name="l_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.168107" rpy="0 0 0"/>
      <mass value="2.20594"/>
      <inertia ixx="0.0151986" ixy="0" ixz="0" iyy="0.01354" iyz="0" izz="0.00467121"/>
    </inertial>
    <visual><origin xyz="0 0 -0.152904" rpy="0 3.14159 0"/><geometry><cylinder radius="0.0432" length="0.218435"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.152904" rpy="0 3.14159 0"/><geometry><cylinder radius="0.0432" length="0.218435"/></geometry></collision>
    <visual><origin xyz="0 0 -0.043687" rpy="0 0 0"/><geometry><sphere radius="0.0432"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.043687" rpy="0 0 0"/><geometry><sphere radius="0.0432"/></geometry></collision>
    <visual><origin xyz="0 0 -0.262122" rpy="0 0 0"/><geometry><sphere radius="0.0432"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.262122" rpy="0 0 0"/><geometry><sphere radius="0.0432"/></geometry></collision>
  </link>
  <joint name="l_shoulder_rotation" type="revolute">
    <parent link="l_upper_arm_l_shoulder_abduction_link"/>
    <child link="l_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.5708" upper="1.22173" effort="300" velocity="10"/>
  </joint>
  <link name="l_forearm">
  </link>
  <joint name="l_elbow_flexion" type="revolute">
    <parent link="l_upper_arm"/>
    <child link="l_forearm"/>
    <origin xyz="0 0 -0.291246" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.174533" upper="2.53073" effort="300" velocity="10"/>
  </joint>
  <link name="l_forearm_distal">
    <inertial>
      <origin xyz="0 0 -0.127163" rpy="0 0 0"/>
      <mass value="1.31868"/>
      <inertia ixx="0.00776402" ixy="0" ixz="0" iyy="0.00715748" iyz="0" izz="0.00149224"/>
    </inertial>
    <visual><origin xyz="0 0 -0.139006" rpy="0 3.14159 0"/><geometry><cylinder radius="0.036" length="0.22241"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.139006" rpy="0 3.14159 0"/><geometry><cylinder radius="0.036" length="0.22241"/></geometry></collision>
    <visual><origin xyz="0 0 -0.0278013" rpy="0 0 0"/><geometry><sphere radius="0.036"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.0278013" rpy="0 0 0"/><geometry><sphere radius="0.036"/></geometry></collision>
    <visual><origin xyz="0 0 -0.250211" rpy="0 0 0"/><geometry><sphere radius="0.036"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.250211" rpy="0 0 0"/><geometry><sphere radius="0.036"/></geometry></collision>
  </link>
  <joint name="l_forearm_pronation" type="revolute">
    <parent link="l_forearm"/>
    <child link="l_forearm_distal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.48353" upper="1.309" effort="300" velocity="10"/>
  </joint>
  <link name="l_hand_l_wrist_flexion_link"/>
  <joint name="l_wrist_flexion" type="revolute">
    <parent link="l_forearm_distal"/>
    <child link="l_hand_l_wrist_flexion_link"/>
    <origin xyz="0 0 -0.278013" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1.22173" upper="1.39626" effort="300" velocity="10"/>
  </joint>
  <link name="l_hand">
    <inertial>
      <origin xyz="0 0 -0.0704057" rpy="0 0 0"/>
      <mass value="0.49654"/>
      <inertia ixx="0.00155538" ixy="0" ixz="0" iyy="0.00103789" iyz="0" izz="0.000634169"/>
    </inertial>
    <visual><origin xyz="0 0 -0.0575121" rpy="0 3.14159 0"/><geometry><cylinder radius="0.0324" length="0.0793758"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.0575121" rpy="0 3.14159 0"/><geometry><cylinder radius="0.0324" length="0.0793758"/></geometry></collision>
    <visual><origin xyz="0 0 -0.0178242" rpy="0 0 0"/><geometry><sphere radius="0.0324"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.0178242" rpy="0 0 0"/><geometry><sphere radius="0.0324"/></geometry></collision>
    <visual><origin xyz="0 0 -0.0972" rpy="0 0 0"/><geometry><sphere radius="0.0324"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.0972" rpy="0 0 0"/><geometry><sphere radius="0.0324"/></geometry></collision>
  </link>
  <joint name="l_wrist_deviation" type="revolute">
    <parent link="l_hand_l_wrist_flexion_link"/>
    <child link="l_hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.349066" upper="0.523599" effort="300" velocity="10"/>
  </joint>
  <link name="l_thigh_l_hip_flexion_link"/>
  <joint name="l_hip_flexion" type="revolute">
    <parent link="pelvis"/>
    <child link="l_thigh_l_hip_flexion_link"/>
    <origin xyz="0 0.09 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.349066" upper="2.0944" effort="300" velocity="10"/>
  </joint>
  <link name="l_thigh_l_hip_abduction_link"/>
  <joint name="l_hip_abduction" type="revolute">
    <parent link="l_thigh_l_hip_flexion_link"/>
    <child link="l_thigh_l_hip_abduction_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523599" upper="0.785398" effort="300" velocity="10"/>
  </joint>
  <link name="l_thigh">
    <inertial>
      <origin xyz="0 0 -0.17875" rpy="0 0 0"/>
      <mass value="11.5262"/>
      <inertia ixx="0.237719" ixy="0" ixz="0" iyy="0.237719" iyz="0" izz="0.0487578"/>
    </inertial>
    <visual><origin xyz="0 0 -0.229167" rpy="0 3.14159 0"/><geometry><cylinder radius="0.063" length="0.327381"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.229167" rpy="0 3.14159 0"/><geometry><cylinder radius="0.063" length="0.327381"/></geometry></collision>
    <visual><origin xyz="0 0 -0.0654762" rpy="0 0 0"/><geometry><sphere radius="0.063"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.0654762" rpy="0 0 0"/><geometry><sphere radius="0.063"/></geometry></collision>
    <visual><origin xyz="0 0 -0.392857" rpy="0 0 0"/><geometry><sphere radius="0.063"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.392857" rpy="0 0 0"/><geometry><sphere radius="0.063"/></geometry></collision>
  </link>
  <joint name="l_hip_rotation" type="revolute">
    <parent link="l_thigh_l_hip_abduction_link"/>
    <child link="l_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.785398" upper="0.698132" effort="300" velocity="10"/>
  </joint>
  <link name="l_shank">
    <inertial>
      <origin xyz="0 0 -0.200079" rpy="0 0 0"/>
      <mass value="3.52462"/>
      <inertia ixx="0.0461445" ixy="0" ixz="0" iyy="0.0439985" iyz="0" izz="0.00752859"/>
    </inertial>
    <visual><origin xyz="0 0 -0.224354" rpy="0 3.14159 0"/><geometry><cylinder radius="0.0468" length="0.358966"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.224354" rpy="0 3.14159 0"/><geometry><cylinder radius="0.0468" length="0.358966"/></geometry></collision>
    <visual><origin xyz="0 0 -0.0448708" rpy="0 0 0"/><geometry><sphere radius="0.0468"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.0448708" rpy="0 0 0"/><geometry><sphere radius="0.0468"/></geometry></collision>
    <visual><origin xyz="0 0 -0.403837" rpy="0 0 0"/><geometry><sphere radius="0.0468"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.403837" rpy="0 0 0"/><geometry><sphere radius="0.0468"/></geometry></collision>
  </link>
  <joint name="l_knee_flexion" type="revolute">
    <parent link="l_thigh"/>
    <child link="l_shank"/>
    <origin xyz="0 0 -0.436508" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.44346" effort="300" velocity="10"/>
  </joint>
  <link name="l_foot_l_ankle_dorsiflexion_link"/>
  <joint name="l_ankle_dorsiflexion" type="revolute">
    <parent link="l_shank"/>
    <child link="l_foot_l_ankle_dorsiflexion_link"/>
    <origin xyz="0 0 -0.448708" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.872665" upper="0.349066" effort="300" velocity="10"/>
  </joint>
  <link name="l_foot">
    <inertial>
      <origin xyz="0.0644435 0 -0.019954" rpy="0 0 0"/>
      <mass value="1.11518"/>
      <inertia ixx="0.00524487" ixy="0" ixz="0" iyy="0.00476651" iyz="0" izz="0.00122099"/>
    </inertial>
  </link>
  <joint name="l_ankle_inversion" type="revolute">
    <parent link="l_foot_l_ankle_dorsiflexion_link"/>
    <child link="l_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.349066" upper="0.610865" effort="300" velocity="10"/>
  </joint>
  <link name="l_toes">
  </link>
  <joint name="l_toe_flexion" type="revolute">
    <parent link="l_foot"/>
    <child link="l_toes"/>
    <origin xyz="0.141429 0 -0.0319265" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.698132" upper="1.0472" effort="300" velocity="10"/>
  </joint>
  <link name="r_clavicle_r_sc_elevation_link"/>
  <joint name="r_sc_elevation" type="revolute">
    <parent link="thorax_upper"/>
    <child link="r_clavicle_r_sc_elevation_link"/>
    <origin xyz="0.063 -0.0216 0.0531522" rpy="0 0 0"/>
    <axis xyz="-1 0 -0"/>
    <limit lower="-0.174533" upper="0.785398" effort="300" velocity="10"/>
  </joint>
  <link name="r_clavicle_r_sc_protraction_link"/>
  <joint name="r_sc_protraction" type="revolute">
    <parent link="r_clavicle_r_sc_elevation_link"/>
    <child link="r_clavicle_r_sc_protraction_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0 0 1"/>
    <limit lower="-0.436332" upper="0.436332" effort="300" velocity="10"/>
  </joint>
  <link name="r_clavicle">
  </link>
  <joint name="r_sc_rotation" type="revolute">
    <parent link="r_clavicle_r_sc_protraction_link"/>
    <child link="r_clavicle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0 1 -0"/>
    <limit lower="-0.174533" upper="0.698132" effort="300" velocity="10"/>
  </joint>
  <link name="r_upper_arm_r_shoulder_flexion_link"/>
  <joint name="r_shoulder_flexion" type="revolute">
    <parent link="r_clavicle"/>
    <child link="r_upper_arm_r_shoulder_flexion_link"/>
    <origin xyz="-0.072 -0.1584 0.018" rpy="0 0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-1.0472" upper="2.96706" effort="300" velocity="10"/>
  </joint>
  <link name="r_upper_arm_r_shoulder_abduction_link"/>
  <joint name="r_shoulder_abduction" type="revolute">
    <parent link="r_upper_arm_r_shoulder_flexion_link"/>
    <child link="r_upper_arm_r_shoulder_abduction_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 -0"/>
    <limit lower="-0.523599" upper="2.79253" effort="300" velocity="10"/>
  </joint>
  <link name="r_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.168107" rpy="0 0 0"/>
      <mass value="2.20594"/>
      <inertia ixx="0.0151986" ixy="0" ixz="0" iyy="0.01354" iyz="0" izz="0.00467121"/>
    </inertial>
    <visual><origin xyz="0 0 -0.152904" rpy="0 3.14159 0"/><geometry><cylinder radius="0.0432" length="0.218435"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.152904" rpy="0 3.14159 0"/><geometry><cylinder radius="0.0432" length="0.218435"/></geometry></collision>
    <visual><origin xyz="0 0 -0.043687" rpy="0 0 0"/><geometry><sphere radius="0.0432"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.043687" rpy="0 0 0"/><geometry><sphere radius="0.0432"/></geometry></collision>
    <visual><origin xyz="0 0 -0.262122" rpy="0 0 0"/><geometry><sphere radius="0.0432"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.262122" rpy="0 0 0"/><geometry><sphere radius="0.0432"/></geometry></collision>
  </link>
  <joint name="r_shoulder_rotation" type="revolute">
    <parent link="r_upper_arm_r_shoulder_abduction_link"/>
    <child link="r_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0 0 1"/>
    <limit lower="-1.5708" upper="1.22173" effort="300" velocity="10"/>
  </joint>
  <link name="r_forearm">
  </link>
  <joint name="r_elbow_flexion" type="revolute">
    <parent link="r_upper_arm"/>
    <child link="r_forearm"/>
    <origin xyz="0 -0 -0.291246" rpy="0 0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-0.174533" upper="2.53073" effort="300" velocity="10"/>
  </joint>
  <link name="r_forearm_distal">
    <inertial>
      <origin xyz="0 0 -0.127163" rpy="0 0 0"/>
      <mass value="1.31868"/>
      <inertia ixx="0.00776402" ixy="0" ixz="0" iyy="0.00715748" iyz="0" izz="0.00149224"/>
    </inertial>
    <visual><origin xyz="0 0 -0.139006" rpy="0 3.14159 0"/><geometry><cylinder radius="0.036" length="0.22241"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.139006" rpy="0 3.14159 0"/><geometry><cylinder radius="0.036" length="0.22241"/></geometry></collision>
    <visual><origin xyz="0 0 -0.0278013" rpy="0 0 0"/><geometry><sphere radius="0.036"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.0278013" rpy="0 0 0"/><geometry><sphere radius="0.036"/></geometry></collision>
    <visual><origin xyz="0 0 -0.250211" rpy="0 0 0"/><geometry><sphere radius="0.036"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.250211" rpy="0 0 0"/><geometry><sphere radius="0.036"/></geometry></collision>
  </link>
  <joint name="r_forearm_pronation" type="revolute">
    <parent link="r_forearm"/>
    <child link="r_forearm_distal"/>
    <origin xyz="0 -0 0" rpy="0 0 0"/>
    <axis xyz="-0 0 1"/>
    <limit lower="-1.48353" upper="1.309" effort="300" velocity="10"/>
  </joint>
  <link name="r_hand_r_wrist_flexion_link"/>
  <joint name="r_wrist_flexion" type="revolute">
    <parent link="r_forearm_distal"/>
    <child link="r_hand_r_wrist_flexion_link"/>
    <origin xyz="0 -0 -0.278013" rpy="0 0 0"/>
    <axis xyz="1 0 -0"/>
    <limit lower="-1.22173" upper="1.39626" effort="300" velocity="10"/>
  </joint>
  <link name="r_hand">
    <inertial>
      <origin xyz="0 0 -0.0704057" rpy="0 0 0"/>
      <mass value="0.49654"/>
      <inertia ixx="0.00155538" ixy="0" ixz="0" iyy="0.00103789" iyz="0" izz="0.000634169"/>
    </inertial>
    <visual><origin xyz="0 0 -0.0575121" rpy="0 3.14159 0"/><geometry><cylinder radius="0.0324" length="0.0793758"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.0575121" rpy="0 3.14159 0"/><geometry><cylinder radius="0.0324" length="0.0793758"/></geometry></collision>
    <visual><origin xyz="0 0 -0.0178242" rpy="0 0 0"/><geometry><sphere radius="0.0324"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.0178242" rpy="0 0 0"/><geometry><sphere radius="0.0324"/></geometry></collision>
    <visual><origin xyz="0 0 -0.0972" rpy="0 0 0"/><geometry><sphere radius="0.0324"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.0972" rpy="0 0 0"/><geometry><sphere radius="0.0324"/></geometry></collision>
  </link>
  <joint name="r_wrist_deviation" type="revolute">
    <parent link="r_hand_r_wrist_flexion_link"/>
    <child link="r_hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-0.349066" upper="0.523599" effort="300" velocity="10"/>
  </joint>
  <link name="r_thigh_r_hip_flexion_link"/>
  <joint name="r_hip_flexion" type="revolute">
    <parent link="pelvis"/>
    <child link="r_thigh_r_hip_flexion_link"/>
    <origin xyz="0 -0.09 0" rpy="0 0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-0.349066" upper="2.0944" effort="300" velocity="10"/>
  </joint>
  <link name="r_thigh_r_hip_abduction_link"/>
  <joint name="r_hip_abduction" type="revolute">
    <parent link="r_thigh_r_hip_flexion_link"/>
    <child link="r_thigh_r_hip_abduction_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 -0"/>
    <limit lower="-0.523599" upper="0.785398" effort="300" velocity="10"/>
  </joint>
  <link name="r_thigh">
    <inertial>
      <origin xyz="0 0 -0.17875" rpy="0 0 0"/>
      <mass value="11.5262"/>
      <inertia ixx="0.237719" ixy="0" ixz="0" iyy="0.237719" iyz="0" izz="0.0487578"/>
    </inertial>
    <visual><origin xyz="0 0 -0.229167" rpy="0 3.14159 0"/><geometry><cylinder radius="0.063" length="0.327381"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.229167" rpy="0 3.14159 0"/><geometry><cylinder radius="0.063" length="0.327381"/></geometry></collision>
    <visual><origin xyz="0 0 -0.0654762" rpy="0 0 0"/><geometry><sphere radius="0.063"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.0654762" rpy="0 0 0"/><geometry><sphere radius="0.063"/></geometry></collision>
    <visual><origin xyz="0 0 -0.392857" rpy="0 0 0"/><geometry><sphere radius="0.063"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.392857" rpy="0 0 0"/><geometry><sphere radius="0.063"/></geometry></collision>
  </link>
  <joint name="r_hip_rotation" type="revolute">
    <parent link="r_thigh_r_hip_abduction_link"/>
    <child link="r_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0 0 1"/>
    <limit lower="-0.785398" upper="0.698132" effort="300" velocity="10"/>
  </joint>
  <link name="r_shank">
    <inertial>
      <origin xyz="0 0 -0.200079" rpy="0 0 0"/>
      <mass value="3.52462"/>
      <inertia ixx="0.0461445" ixy="0" ixz="0" iyy="0.0439985" iyz="0" izz="0.00752859"/>
    </inertial>
    <visual><origin xyz="0 0 -0.224354" rpy="0 3.14159 0"/><geometry><cylinder radius="0.0468" length="0.358966"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.224354" rpy="0 3.14159 0"/><geometry><cylinder radius="0.0468" length="0.358966"/></geometry></collision>
    <visual><origin xyz="0 0 -0.0448708" rpy="0 0 0"/><geometry><sphere radius="0.0468"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.0448708" rpy="0 0 0"/><geometry><sphere radius="0.0468"/></geometry></collision>
    <visual><origin xyz="0 0 -0.403837" rpy="0 0 0"/><geometry><sphere radius="0.0468"/></geometry><material name="skin"/></visual>
    <collision><origin xyz="0 0 -0.403837" rpy="0 0 0"/><geometry><sphere radius="0.0468"/></geometry></collision>
  </link>
  <joint name="r_knee_flexion" type="revolute">
    <parent link="r_thigh"/>
    <child link="r_shank"/>
    <origin xyz="0 -0 -0.436508" rpy="0 0 0"/>
    <axis xyz="-0 1 -0"/>
    <limit lower="0" upper="2.44346" effort="300" velocity="10"/>
  </joint>
  <link name="r_foot_r_ankle_dorsiflexion_link"/>
  <joint name="r_ankle_dorsiflexion" type="revolute">
    <parent link="r_shank"/>
    <child link="r_foot_r_ankle_dorsiflexion_link"/>
    <origin xyz="0 -0 -0.448708" rpy="0 0 0"/>
    <axis xyz="-0 -1 -0"/>
    <limit lower="-0.872665" upper="0.349066" effort="300" velocity="10"/>
  </joint>
  <link name="r_foot">
    <inertial>
      <origin xyz="0.0644435 0 -0.019954" rpy="0 0 0"/>
      <mass value="1.11518"/>
      <inertia ixx="0.00524487" ixy="0" ixz="0" iyy="0.00476651" iyz="0" izz="0.00122099"/>
    </inertial>
  </link>
  <joint name="r_ankle_inversion" type="revolute">
    <parent link="r_foot_r_ankle_dorsiflexion_link"/>
    <child link="r_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 -0"/>
    <limit lower="-0.349066" upper="0.610865" effort="300" velocity="10"/>
  </joint>
  <link name="r_toes">
  </link>
  <joint name="r_toe_flexion" type="revolute">
    <parent link="r_foot"/>
    <child link="r_toes"/>
    <origin xyz="0.141429 -0 -0.0319265" rpy="0 0 0"/>
    <axis xyz="-0 1 -0"/>
    <limit lower="-0.698132" upper="1.0472" effort="300" velocity="10"/>
  </joint>
</robot>
