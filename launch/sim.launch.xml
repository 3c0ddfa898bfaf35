<!-- ROS 2: the emulated controller and the node together, no hardware needed:
       ros2 launch MCtrlNode sim.launch.xml
     The emulator keeps a stable symlink (arg link) to its pty, which the node opens; the
     node loads config/mctrl.ros2.yaml as mctrl.launch.xml does, and robot_state_publisher
     publishes the model made from it (view.launch.xml shows it). (ROS 1: sim.launch.) -->
<launch>
  <arg name="link" default="/tmp/mctrl-sim-tty" description="symlink the emulator creates for its pty"/>
  <arg name="rate" default="20" description="feedback frames per second"/>
  <arg name="params_file" default="$(find-pkg-share MCtrlNode)/config/mctrl.ros2.yaml" description="parameter file"/>
  <arg name="robot_state_publisher" default="true" description="publish the model's TF (wheels) and robot_description from the parameter file"/>
  <arg name="use_sim_time" default="false" description="stamp with /clock (a simulator's or a bag's time); the safety clocks stay monotonic"/>

  <executable cmd="$(find-pkg-prefix MCtrlNode)/lib/MCtrlNode/mctrl-sim --link $(var link) --rate $(var rate)"
              name="mctrl_sim" output="screen"/>
  <node pkg="MCtrlNode" exec="MCtrlNode" name="MCtrlNode" output="screen"
        respawn="true" respawn_delay="2.0" args="$(var link) 115200 1 1">
    <param from="$(var params_file)"/>
    <param name="use_sim_time" value="$(var use_sim_time)"/>
  </node>
  <node if="$(var robot_state_publisher)" pkg="robot_state_publisher" exec="robot_state_publisher"
        name="robot_state_publisher">
    <param name="robot_description" type="str" value="$(command '$(find-pkg-prefix MCtrlNode)/lib/MCtrlNode/mctrl-tool urdf --config $(var params_file)')"/>
    <param name="use_sim_time" value="$(var use_sim_time)"/>
  </node>
</launch>
