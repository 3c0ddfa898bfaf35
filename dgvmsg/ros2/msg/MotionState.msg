# Why the chassis will not move (MCtrlNode's motion_state, transient local): not the
# vendor's. can_move: a command would be obeyed now; reasons: keys, most fundamental first
# (no_link, no_feedback, inactive, motors_disabled, rc_override, driver_fault, stalled,
# bumper_front, bumper_rear); detail: one line for a person, what and what to do.
std_msgs/Header header
bool can_move
string[] reasons
string detail
