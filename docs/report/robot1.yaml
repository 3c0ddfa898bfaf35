# MCtrlNode parameters for ROS 2: every one, with its unit and default (the same
# table as config/mctrl.yaml, which ROS 1 loads). Load it with
#   ros2 run MCtrlNode MCtrlNode --ros-args --params-file config/mctrl.ros2.yaml
# (launch/mctrl.launch.xml and make demo-ros2 do). Positional arguments PORT BAUD
# LEFT_DIR RIGHT_DIR win. Read-only ones need a restart; max_rpm, cmd_timeout and the
# cmd_vel limits can be changed while the node runs (ros2 param set). A double needs
# its decimal point (10.0, not 10).
/**:
  ros__parameters:
    # --- serial link and the vendor's arguments
    # serial port of the controller
    port: /dev/ttyUSB0
    # baud rate, 8N1 [baud]
    baud: 115200
    # 1 = left side as commanded, -1 (or 0) = inverted
    left_dir: 1  # measured by mctrl-tool commission 2026-12-24 (was 1)
    # 1 = right side as commanded, -1 (or 0) = inverted
    right_dir: -1  # measured by mctrl-tool commission 2026-12-24 (was 1)
    # true: address 100 drives the right side (mctrl-tool commission finds it; CtrlCmd stays raw)
    swap_sides: true  # measured by mctrl-tool commission 2026-12-24 (was false)
    # feedback length bytes accepted (the manual says 0x2D = 45, its table implies 49)
    feedback_length_bytes: [49]  # measured by mctrl-tool commission 2026-12-24 (was [45, 49])

    # --- commands
    # keepalive: control frames per second, always [Hz]
    rate: 10.0
    # no command for this long: both sides to 0 RPM; 0 = off [s]
    cmd_timeout: 0.5
    # motor RPM limit of both sources (protocol limit 3500) [RPM]
    max_rpm: 3500
    # enable the controller's front bumper sensor
    front_bumper: true
    # enable the controller's rear bumper sensor
    rear_bumper: true
    # a side at 0 RPM: brake (motor state Stop) or free (coast)
    idle_mode: brake
    # stall rule: a side commanded at least this fast (motor RPM) is watched [RPM]
    stall_rpm: 300
    # a wheel below a quarter of its side's command this long: stop until zero or clear_fault; 0 = off [s]
    stall_timeout: 1.0

    # --- chassis geometry (docs/protocol.md section 6)
    # wheel diameter [m]
    wheel_diameter: 0.26
    # gearbox ratio, motor turns per wheel turn
    gear_ratio: 19.961  # measured by mctrl-tool calibrate 2026-12-24 (was 10.001)
    # distance between left and right wheels: MEASURE IT [m]
    wheel_separation: 0.5
    # skid-steer slip correction of the separation
    wheel_separation_multiplier: 1.6002  # measured by mctrl-tool calibrate 2026-12-24 (was 1.0)
    # left wheels' radius correction (UMBmark: mctrl-tool calibrate)
    left_wheel_radius_multiplier: 1.00651  # measured by mctrl-tool calibrate 2026-12-24 (was 1.0)
    # right wheels' radius correction (UMBmark: mctrl-tool calibrate)
    right_wheel_radius_multiplier: 0.99349  # measured by mctrl-tool calibrate 2026-12-24 (was 1.0)
    # wheel travel per encoder count [mm]
    mm_per_count: 0.50085  # measured by mctrl-tool calibrate 2026-12-24 (was 1.0)

    # --- the model's shape (robot_description; docs/description.md)
    # front axle to rear axle: MEASURE IT [m]
    wheelbase: 0.5
    # tyre width: MEASURE IT [m]
    wheel_width: 0.08
    # body length: MEASURE IT [m]
    body_length: 0.7
    # body width: MEASURE IT [m]
    body_width: 0.4
    # body height from the axles up: MEASURE IT [m]
    body_height: 0.2

    # --- cmd_vel limits, 0 = none; scaling keeps the commanded arc
    # cmd_vel linear limit [m/s]
    max_linear_velocity: 1.2
    # cmd_vel angular limit [rad/s]
    max_angular_velocity: 2.5
    # cmd_vel linear ramp [m/s^2]
    max_linear_acceleration: 1.0
    # cmd_vel angular ramp [rad/s^2]
    max_angular_acceleration: 4.0

    # --- state out
    # header.frame_id of DriverEncounterS
    frame_id: base_link
    # frame of odom and parent of the TF
    odom_frame: odom
    # child frame of odom and the TF
    base_frame: base_link
    # publish odom (false: diff_drive_controller or an EKF owns odometry)
    publish_odom: true
    # broadcast odom -> base_link (false: an EKF owns TF)
    publish_tf: true
    # pose covariance diagonal x y z roll pitch yaw; odom uses its z roll pitch only
    pose_covariance_diagonal: [0.001, 0.001, 1000000.0, 1000000.0, 1000000.0, 0.01]
    # twist covariance diagonal x y z roll pitch yaw; odom uses its z roll pitch only
    twist_covariance_diagonal: [0.001, 0.001, 1000000.0, 1000000.0, 1000000.0, 0.01]
    # odom's random error: each side's travel variance per metre it travels (uncalibrated: mctrl-tool calibrate --noise) [m^2/m]
    odom_travel_variance: 2.83e-05  # measured by mctrl-tool calibrate 2026-12-24 (was 0.004)
    # odom's random error: the heading's variance per radian turned (uncalibrated: mctrl-tool calibrate --noise) [rad^2/rad]
    odom_turn_variance: 0.000258  # measured by mctrl-tool calibrate 2026-12-24 (was 0.03)
    # joint_states names: LF RF LB RB
    joint_names: [front_left_wheel_joint, front_right_wheel_joint, rear_left_wheel_joint, rear_right_wheel_joint]
    # period of battery, temperature and humidity messages [s]
    status_period: 1.0
    # battery design capacity [Ah]
    battery_design_capacity: 20.0
    # battery technology for BatteryState
    battery_chemistry: Li-ion
    # diagnostics WARN below this [%]
    battery_warn_percentage: 30.0
    # diagnostics ERROR below this [%]
    battery_error_percentage: 15.0
    # no valid feedback for this long with the port open: ERROR [s]
    feedback_timeout: 0.5
    # period of /diagnostics [s]
    diagnostic_period: 1.0

    # --- field records
    # record every byte both ways to this file (docs/capture.md); empty = off
    capture: ""
    # size cap of the capture file [MiB]
    capture_max_mb: 64.0
