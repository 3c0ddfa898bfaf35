# One motor driver (or one side of the chassis) in a command.
# add: device address; in /CtrlCmd 100 = left side, 101 = right side.
# VRPM: motor speed in RPM (before the gearbox). name and Vspeed are not used.
string name
int32 add
int32 VRPM
float64 Vspeed
