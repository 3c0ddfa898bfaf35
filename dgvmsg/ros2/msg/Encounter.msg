# One wheel encoder ("Encounter" is the vendor's spelling; ROS 2 field names).
# devadd: 100 LF, 101 RF, 102 LB, 103 RB; encounter: raw uint32 count (wraps);
# driv_status: 1 = that motor driver lost communication, 0 = normal.
std_msgs/Header header
int32 devadd
builtin_interfaces/Time now
uint32 encounter
uint16 driv_status
