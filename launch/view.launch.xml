<!-- ROS 2: see the emulated chassis drive in RViz 2, no hardware needed:
       ros2 launch MCtrlNode view.launch.xml
       ros2 launch MCtrlNode view.launch.xml tour:=false   (drive it yourself on cmd_vel)
     sim.launch.xml (emulator, node, robot_state_publisher), mctrl-tour driving a 2 m
     square over cmd_vel, and rviz2 with rviz/mctrl.ros2.rviz. (ROS 1: view.launch.) -->
<launch>
  <arg name="link" default="/tmp/mctrl-sim-tty" description="symlink the emulator creates for its pty"/>
  <arg name="params_file" default="$(find-pkg-share MCtrlNode)/config/mctrl.ros2.yaml" description="parameter file"/>
  <arg name="tour" default="true" description="drive round a 2 m square until stopped"/>
  <arg name="rviz_config" default="$(find-pkg-share MCtrlNode)/rviz/mctrl.ros2.rviz" description="RViz 2 configuration"/>

  <include file="$(find-pkg-share MCtrlNode)/launch/sim.launch.xml">
    <arg name="link" value="$(var link)"/>
    <arg name="params_file" value="$(var params_file)"/>
  </include>
  <node if="$(var tour)" pkg="MCtrlNode" exec="mctrl-tour" name="mctrl_tour" output="screen"/>
  <node pkg="rviz2" exec="rviz2" name="rviz2" args="-d $(var rviz_config)"/>
</launch>
