<!-- The emulated controller and the node together, no hardware needed:
       roslaunch MCtrlNode sim.launch
     The emulator keeps a stable symlink (arg link) to its pty, which the node opens;
     the node loads config/mctrl.yaml as launch/mctrl.launch does, and
     robot_state_publisher publishes the model made from it (view.launch shows it). -->
<launch>
  <arg name="link" default="/tmp/mctrl-sim-tty" doc="symlink the emulator creates for its pty"/>
  <arg name="rate" default="20" doc="feedback frames per second"/>
  <arg name="config" default="$(find MCtrlNode)/config/mctrl.yaml" doc="parameter file"/>
  <arg name="robot_state_publisher" default="true"
       doc="publish the model's TF (wheels) and robot_description from the parameter file"/>

  <node pkg="MCtrlNode" type="mctrl-sim" name="mctrl_sim" output="screen" required="true"
        args="--link $(arg link) --rate $(arg rate)"/>
  <node pkg="MCtrlNode" type="MCtrlNode" name="MCtrlNode" output="screen"
        respawn="true" respawn_delay="2" args="$(arg link) 115200 1 1">
    <rosparam command="load" file="$(arg config)"/>
  </node>
  <group if="$(arg robot_state_publisher)">
    <param name="robot_description"
           command="rosrun MCtrlNode mctrl-tool urdf --config $(arg config)"/>
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  </group>
</launch>
