<!-- ROS 2: MCtrlNode with every parameter from config/mctrl.ros2.yaml:
       ros2 launch MCtrlNode mctrl.launch.xml port:=/dev/mctrl
       ros2 launch MCtrlNode mctrl.launch.xml port:=/dev/ttyUSB1 namespace:=robot1 frame_prefix:=robot1/
     Topics are relative: with namespace:=robot1 they are /robot1/CtrlCmd, /robot1/odom, ...
     (launch/mctrl.launch is the ROS 1 form of this file.) -->
<launch>
  <arg name="port" default="/dev/ttyUSB0" description="serial port of the F407 controller"/>
  <arg name="namespace" default="" description="namespace of the node and its topics (one per chassis)"/>
  <arg name="frame_prefix" default="" description="prefix of the odom and base frames, e.g. robot1/"/>
  <arg name="params_file" default="$(find-pkg-share MCtrlNode)/config/mctrl.ros2.yaml" description="parameter file"/>

  <node pkg="MCtrlNode" exec="MCtrlNode" name="MCtrlNode" namespace="$(var namespace)" output="screen">
    <param from="$(var params_file)"/>
    <param name="port" value="$(var port)"/>
    <param name="odom_frame" value="$(var frame_prefix)odom"/>
    <param name="base_frame" value="$(var frame_prefix)base_link"/>
    <param name="frame_id" value="$(var frame_prefix)base_link"/>
  </node>
</launch>
