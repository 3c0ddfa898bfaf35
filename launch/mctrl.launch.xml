<!-- ROS 2: MCtrlNode with every parameter from config/mctrl.ros2.yaml, and
     robot_state_publisher with the chassis model made from the same file:
       ros2 launch MCtrlNode mctrl.launch.xml port:=/dev/mctrl
       ros2 launch MCtrlNode mctrl.launch.xml port:=/dev/ttyUSB1 namespace:=robot1 frame_prefix:=robot1/
       ros2 launch MCtrlNode mctrl.launch.xml robot_state_publisher:=false   (you bring the model)
       ros2 launch MCtrlNode mctrl.launch.xml use_sim_time:=true   (stamps from /clock)
     Topics are relative: with namespace:=robot1 they are /robot1/CtrlCmd, /robot1/odom, ...
     (launch/mctrl.launch is the ROS 1 form of this file.) -->
<launch>
  <arg name="port" default="/dev/ttyUSB0" description="serial port of the F407 controller"/>
  <arg name="namespace" default="" description="namespace of the node and its topics (one per chassis)"/>
  <arg name="frame_prefix" default="" description="prefix of the odom, base and wheel frames, e.g. robot1/"/>
  <arg name="params_file" default="$(find-pkg-share MCtrlNode)/config/mctrl.ros2.yaml" description="parameter file"/>
  <arg name="robot_state_publisher" default="true" description="publish the model's TF (wheels) and robot_description from the parameter file"/>
  <arg name="use_sim_time" default="false" description="stamp with /clock (a simulator's or a bag's time); the safety clocks stay monotonic"/>

  <node pkg="MCtrlNode" exec="MCtrlNode" name="MCtrlNode" namespace="$(var namespace)" output="screen"
        respawn="true" respawn_delay="2.0">
    <param from="$(var params_file)"/>
    <param name="port" value="$(var port)"/>
    <param name="odom_frame" value="$(var frame_prefix)odom"/>
    <param name="base_frame" value="$(var frame_prefix)base_link"/>
    <param name="frame_id" value="$(var frame_prefix)base_link"/>
    <param name="use_sim_time" value="$(var use_sim_time)"/>
  </node>
  <!-- the same file and frames as the node's: the model cannot disagree with odometry -->
  <node if="$(var robot_state_publisher)" pkg="robot_state_publisher" exec="robot_state_publisher"
        name="robot_state_publisher" namespace="$(var namespace)">
    <param name="robot_description" type="str" value="$(command '$(find-pkg-prefix MCtrlNode)/lib/MCtrlNode/mctrl-tool urdf --config $(var params_file) --node=$(var namespace)/MCtrlNode --frame-prefix=$(var frame_prefix) base_frame:=$(var frame_prefix)base_link')"/>
    <param name="use_sim_time" value="$(var use_sim_time)"/>
  </node>
</launch>
