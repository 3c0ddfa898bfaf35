# ros1_bridge: the ROS 1 dgvmsg (the vendor's upper-case field names) <-> the ROS 2 dgvmsg
# (rosidl takes lower-case names only). The bridge pairs packages by name only when they
# end in _msgs or _interfaces, so every message has its own rule, with every field.
- ros1_package_name: 'dgvmsg'
  ros1_message_name: 'DriverNode'
  ros2_package_name: 'dgvmsg'
  ros2_message_name: 'DriverNode'
  fields_1_to_2:
    name: 'name'
    add: 'add'
    VRPM: 'vrpm'
    Vspeed: 'vspeed'
- ros1_package_name: 'dgvmsg'
  ros1_message_name: 'DriverVelocity'
  ros2_package_name: 'dgvmsg'
  ros2_message_name: 'DriverVelocity'
  fields_1_to_2:
    driver: 'driver'
- ros1_package_name: 'dgvmsg'
  ros1_message_name: 'Encounter'
  ros2_package_name: 'dgvmsg'
  ros2_message_name: 'Encounter'
  fields_1_to_2:
    header: 'header'
    devadd: 'devadd'
    now: 'now'
    encounter: 'encounter'
    DrivStatus: 'driv_status'
- ros1_package_name: 'dgvmsg'
  ros1_message_name: 'EncounterV'
  ros2_package_name: 'dgvmsg'
  ros2_message_name: 'EncounterV'
  fields_1_to_2:
    cnt: 'cnt'
- ros1_package_name: 'dgvmsg'
  ros1_message_name: 'MotionState'
  ros2_package_name: 'dgvmsg'
  ros2_message_name: 'MotionState'
  fields_1_to_2:
    header: 'header'
    can_move: 'can_move'
    reasons: 'reasons'
    detail: 'detail'
