rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  relative_file_paths:
  - pour_0.mcap
  duration:
    nanoseconds: 18633333333
  starting_time:
    nanoseconds_since_epoch: 1767225600000000000
  message_count: 1978
  topics_with_message_count:
  - topic_metadata:
      name: /stereo/left/image_raw/compressed
      type: sensor_msgs/msg/CompressedImage
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 5
        reliability: best_effort
        durability: volatile
        deadline:
          sec: 2147483647
          nsec: 4294967295
        lifespan:
          sec: 2147483647
          nsec: 4294967295
        liveliness: automatic
        liveliness_lease_duration:
          sec: 2147483647
          nsec: 4294967295
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_15640771531571185e2efc8a100baf923961a4d15d5569652e6cb6691e8e371a
    message_count: 280
  - topic_metadata:
      name: /stereo/right/image_raw/compressed
      type: sensor_msgs/msg/CompressedImage
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 5
        reliability: best_effort
        durability: volatile
        deadline:
          sec: 2147483647
          nsec: 4294967295
        lifespan:
          sec: 2147483647
          nsec: 4294967295
        liveliness: automatic
        liveliness_lease_duration:
          sec: 2147483647
          nsec: 4294967295
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_15640771531571185e2efc8a100baf923961a4d15d5569652e6cb6691e8e371a
    message_count: 280
  - topic_metadata:
      name: /stereo/left/camera_info
      type: sensor_msgs/msg/CameraInfo
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 1
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 2147483647
          nsec: 4294967295
        lifespan:
          sec: 2147483647
          nsec: 4294967295
        liveliness: automatic
        liveliness_lease_duration:
          sec: 2147483647
          nsec: 4294967295
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_b3dfd68ff46c9d56c80fd3bd4ed22c7a4ddce8c8348f2f59c299e73118e7e275
    message_count: 280
  - topic_metadata:
      name: /stereo/right/camera_info
      type: sensor_msgs/msg/CameraInfo
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 1
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 2147483647
          nsec: 4294967295
        lifespan:
          sec: 2147483647
          nsec: 4294967295
        liveliness: automatic
        liveliness_lease_duration:
          sec: 2147483647
          nsec: 4294967295
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_b3dfd68ff46c9d56c80fd3bd4ed22c7a4ddce8c8348f2f59c299e73118e7e275
    message_count: 280
  - topic_metadata:
      name: /head/joint_states
      type: sensor_msgs/msg/JointState
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 5
        reliability: best_effort
        durability: volatile
        deadline:
          sec: 2147483647
          nsec: 4294967295
        lifespan:
          sec: 2147483647
          nsec: 4294967295
        liveliness: automatic
        liveliness_lease_duration:
          sec: 2147483647
          nsec: 4294967295
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e
    message_count: 560
  - topic_metadata:
      name: /demonstration/boundary
      type: std_msgs/msg/Header
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 2147483647
          nsec: 4294967295
        lifespan:
          sec: 2147483647
          nsec: 4294967295
        liveliness: automatic
        liveliness_lease_duration:
          sec: 2147483647
          nsec: 4294967295
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01
    message_count: 9
  - topic_metadata:
      name: /demonstration/index
      type: std_msgs/msg/Int32
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 1
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 2147483647
          nsec: 4294967295
        lifespan:
          sec: 2147483647
          nsec: 4294967295
        liveliness: automatic
        liveliness_lease_duration:
          sec: 2147483647
          nsec: 4294967295
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_b6578ded3c58c626cfe8d1a6fb6e04f706f97e9f03d2727c9ff4e74b1cef0deb
    message_count: 9
  - topic_metadata:
      name: /sim/ground_truth
      type: visualization_msgs/msg/MarkerArray
      serialization_format: cdr
      offered_qos_profiles:
      - history: keep_last
        depth: 10
        reliability: reliable
        durability: volatile
        deadline:
          sec: 2147483647
          nsec: 4294967295
        lifespan:
          sec: 2147483647
          nsec: 4294967295
        liveliness: automatic
        liveliness_lease_duration:
          sec: 2147483647
          nsec: 4294967295
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_86cb8800b6fb05b5eff1abd7a56f62a5641d3ae9a1c29e78e67e704f1d067dcf
    message_count: 280
  compression_format: ''
  compression_mode: ''
  files:
  - path: pour_0.mcap
    starting_time:
      nanoseconds_since_epoch: 1767225600000000000
    duration:
      nanoseconds: 18633333333
    message_count: 1978
  custom_data:
    ts_rosbag.state: complete
  ros_distro: jazzy
