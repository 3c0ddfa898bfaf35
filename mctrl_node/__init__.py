"""MCtrlNode: ROS 1 driver for the FourDriver four-wheel skid-steer chassis (F407 controller).

Layers: ``protocol`` (bytes <-> frames), ``link`` (the serial port), ``control`` (what to
send and when), ``node`` (ROS). ``emulator`` is the controller side, for tests and demos.
Only ``node`` and the ``ros_*`` modules import rospy.
"""
