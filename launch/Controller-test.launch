<!-- The vendor's launch file, compatible: roslaunch launch/Controller-test.launch
     or roslaunch MCtrlNode Controller-test.launch port:=/dev/ttyUSB1 -->
<launch>
  <arg name="port" default="/dev/ttyUSB0" doc="serial port of the F407 controller"/>
  <arg name="baud" default="115200" doc="baud rate"/>
  <arg name="left_dir" default="1" doc="1 = left side as commanded, -1 (or 0) = inverted"/>
  <arg name="right_dir" default="1" doc="1 = right side as commanded, -1 (or 0) = inverted"/>

  <node pkg="MCtrlNode" type="MCtrlNode" name="MCtrlNode" output="screen"
        respawn="true" respawn_delay="2"
        args="$(arg port) $(arg baud) $(arg left_dir) $(arg right_dir)"/>
</launch>
