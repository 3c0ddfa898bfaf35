# One motor driver (or one side of the chassis) in a command (ROS 2 spelling: rosidl
# takes lower-case field names only; msg/DriverNode.msg is the ROS 1 original).
# add: device address; in CtrlCmd 100 = left side, 101 = right side.
# vrpm: motor speed in RPM (before the gearbox). name and vspeed are not used.
string name
int32 add
int32 vrpm
float64 vspeed
