<!-- ROS 2: MCtrlNode as the hardware of diff_drive_controller (ros2_control), with
     robot_state_publisher, ros2_control_node and the two spawners:
       ros2 launch MCtrlNode control.launch.xml port:=/dev/mctrl
       ros2 launch MCtrlNode control.launch.xml namespace:=robot1 frame_prefix:=robot1/
     Needs ros2_control, ros2_controllers and joint_state_topic_hardware_interface
     (docs/ros2.md, "ros2_control"). Drive it with a geometry_msgs/TwistStamped on
     diff_drive_controller/cmd_vel; its odometry is diff_drive_controller/odom, and it
     owns odom -> base_link (the node's own odometry and TF are off). diff_drive_controller
     prefixes its frames with its namespace: give frame_prefix:=NAMESPACE/ with a namespace.
     controllers_file: make one for your parameters with
       mctrl-tool controllers -c YOUR_PARAMS.yaml -o controllers.yaml -->
<launch>
  <arg name="port" default="/dev/ttyUSB0" description="serial port of the F407 controller"/>
  <arg name="namespace" default="" description="namespace of every node here (one per chassis)"/>
  <arg name="frame_prefix" default="" description="prefix of the model's frames: NAMESPACE/ with a namespace"/>
  <arg name="params_file" default="$(find-pkg-share MCtrlNode)/config/mctrl.ros2.yaml" description="the node's parameter file"/>
  <arg name="controllers_file" default="$(find-pkg-share MCtrlNode)/config/diff_drive.ros2.yaml" description="the controllers' parameter file, made by mctrl-tool controllers"/>
  <arg name="use_sim_time" default="false" description="stamp with /clock (a simulator's or a bag's time)"/>

  <node pkg="MCtrlNode" exec="MCtrlNode" name="MCtrlNode" namespace="$(var namespace)" output="screen"
        respawn="true" respawn_delay="2.0">
    <param from="$(var params_file)"/>
    <param from="$(var controllers_file)"/>
    <param name="port" value="$(var port)"/>
    <param name="use_sim_time" value="$(var use_sim_time)"/>
  </node>
  <!-- the model with its <ros2_control> block: controller_manager reads it from here -->
  <node pkg="robot_state_publisher" exec="robot_state_publisher" name="robot_state_publisher"
        namespace="$(var namespace)">
    <param name="robot_description" type="str" value="$(command '$(find-pkg-prefix MCtrlNode)/lib/MCtrlNode/mctrl-tool urdf --ros2-control --config $(var params_file) --node=$(var namespace)/MCtrlNode')"/>
    <param name="frame_prefix" value="$(var frame_prefix)"/>
    <param name="use_sim_time" value="$(var use_sim_time)"/>
  </node>
  <node pkg="controller_manager" exec="ros2_control_node" name="controller_manager"
        namespace="$(var namespace)" output="screen">
    <param from="$(var controllers_file)"/>
    <param name="use_sim_time" value="$(var use_sim_time)"/>
  </node>
  <node pkg="controller_manager" exec="spawner" name="spawn_joint_state_broadcaster"
        namespace="$(var namespace)" args="joint_state_broadcaster --controller-manager controller_manager"/>
  <node pkg="controller_manager" exec="spawner" name="spawn_diff_drive_controller"
        namespace="$(var namespace)" args="diff_drive_controller --controller-manager controller_manager"/>
</launch>
