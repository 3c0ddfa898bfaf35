# One wheel encoder ("Encounter" is the vendor's spelling).
# devadd: 100 LF, 101 RF, 102 LB, 103 RB; encounter: raw uint32 count (wraps);
# DrivStatus: 1 = that motor driver lost communication, 0 = normal.
Header header
int32 devadd
time now
uint32 encounter
uint16 DrivStatus
