# ros2_control for the FourDriver chassis: controller_manager, diff_drive_controller,
# joint_state_broadcaster, and MCtrlNode's own odometry and TF off (the controller owns
# them). Made by `mctrl-tool controllers` from the MCtrlNode parameters: make it again
# from your parameter file when you change the wheels (docs/ros2.md, "ros2_control").
# launch/control.launch.xml loads it into ros2_control_node and MCtrlNode.
/**/controller_manager:
  ros__parameters:
    update_rate: 50
    diff_drive_controller: {type: diff_drive_controller/DiffDriveController}
    joint_state_broadcaster: {type: joint_state_broadcaster/JointStateBroadcaster}
/**/diff_drive_controller:
  ros__parameters:
    left_wheel_names: [front_left_wheel_joint, rear_left_wheel_joint]
    right_wheel_names: [front_right_wheel_joint, rear_right_wheel_joint]
    wheel_separation: 0.5
    wheel_separation_multiplier: 1.0
    wheel_radius: 0.13
    left_wheel_radius_multiplier: 1.0
    right_wheel_radius_multiplier: 1.0
    odom_frame_id: odom
    base_frame_id: base_link
    pose_covariance_diagonal: [0.001, 0.001, 1000000.0, 1000000.0, 1000000.0, 0.01]
    twist_covariance_diagonal: [0.001, 0.001, 1000000.0, 1000000.0, 1000000.0, 0.01]
    open_loop: false
    position_feedback: true
    enable_odom_tf: true
    cmd_vel_timeout: 0.5
    publish_rate: 50.0
    linear:
      x: {max_velocity: 1.2, min_velocity: -1.2, max_acceleration: 1.0, max_deceleration: -1.0}
    angular:
      z: {max_velocity: 2.5, min_velocity: -2.5, max_acceleration: 4.0, max_deceleration: -4.0}
/**/joint_state_broadcaster:
  ros__parameters: {use_local_topics: true}
/**/MCtrlNode:
  ros__parameters: {publish_odom: false, publish_tf: false}
