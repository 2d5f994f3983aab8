rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  relative_file_paths:
  - figure8_0.mcap
  duration:
    nanoseconds: 39020000000
  starting_time:
    nanoseconds_since_epoch: 1000000000
  message_count: 3910
  topics_with_message_count:
  - topic_metadata:
      name: /mocap/markers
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
    message_count: 3902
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
    message_count: 4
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
    message_count: 4
  compression_format: ''
  compression_mode: ''
  files:
  - path: figure8_0.mcap
    starting_time:
      nanoseconds_since_epoch: 1000000000
    duration:
      nanoseconds: 39020000000
    message_count: 3910
  custom_data:
    ts_rosbag.state: complete
  ros_distro: jazzy
