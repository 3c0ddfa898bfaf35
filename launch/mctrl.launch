<!-- MCtrlNode with every parameter from config/mctrl.yaml, and robot_state_publisher
     with the chassis model made from the same file (docs/description.md):
       roslaunch MCtrlNode mctrl.launch port:=/dev/mctrl
       roslaunch MCtrlNode mctrl.launch port:=/dev/ttyUSB1 ns:=robot1 frame_prefix:=robot1/
       roslaunch MCtrlNode mctrl.launch robot_state_publisher:=false   (you bring the model)
     Topics are relative: with ns:=robot1 they are /robot1/CtrlCmd, /robot1/odom, ... -->
<launch>
  <arg name="port" default="/dev/ttyUSB0" doc="serial port of the F407 controller"/>
  <arg name="ns" default="/" doc="namespace of the node and its topics (one per chassis)"/>
  <arg name="frame_prefix" default="" doc="prefix of the odom, base and wheel frames, e.g. robot1/"/>
  <arg name="config" default="$(find MCtrlNode)/config/mctrl.yaml" doc="parameter file"/>
  <arg name="robot_state_publisher" default="true"
       doc="publish the model's TF (wheels) and robot_description from the parameter file"/>

  <group ns="$(arg ns)">
    <node pkg="MCtrlNode" type="MCtrlNode" name="MCtrlNode" output="screen"
          respawn="true" respawn_delay="2">
      <rosparam command="load" file="$(arg config)"/>
      <param name="port" value="$(arg port)"/>
      <param name="odom_frame" value="$(arg frame_prefix)odom"/>
      <param name="base_frame" value="$(arg frame_prefix)base_link"/>
      <param name="frame_id" value="$(arg frame_prefix)base_link"/>
    </node>
    <group if="$(arg robot_state_publisher)">
      <!-- the same file and frames as the node's: the model cannot disagree with odometry -->
      <param name="robot_description" command="rosrun MCtrlNode mctrl-tool urdf
          --config $(arg config) --frame-prefix=$(arg frame_prefix)
          base_frame:=$(arg frame_prefix)base_link"/>
      <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
    </group>
  </group>
</launch>
