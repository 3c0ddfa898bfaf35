<!-- See the emulated chassis drive in RViz, no hardware needed (make view does this
     with a private roscore):
       roslaunch MCtrlNode view.launch
       roslaunch MCtrlNode view.launch tour:=false   (drive it yourself on cmd_vel)
     sim.launch (emulator, node, robot_state_publisher), mctrl-tour driving a 2 m square
     over cmd_vel, and RViz with rviz/mctrl.rviz: the model, TF and the odometry trail. -->
<launch>
  <arg name="link" default="/tmp/mctrl-sim-tty" doc="symlink the emulator creates for its pty"/>
  <arg name="config" default="$(find MCtrlNode)/config/mctrl.yaml" doc="parameter file"/>
  <arg name="tour" default="true" doc="drive round a 2 m square until stopped"/>
  <arg name="rviz_config" default="$(find MCtrlNode)/rviz/mctrl.rviz" doc="RViz configuration"/>

  <include file="$(find MCtrlNode)/launch/sim.launch">
    <arg name="link" value="$(arg link)"/>
    <arg name="config" value="$(arg config)"/>
  </include>
  <node if="$(arg tour)" pkg="MCtrlNode" type="mctrl-tour" name="mctrl_tour" output="screen"/>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)" required="true"/>
</launch>
