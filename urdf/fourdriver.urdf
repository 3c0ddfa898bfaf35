<?xml version="1.0"?>
<!-- fourdriver chassis, made by mctrl-tool urdf from the MCtrlNode parameters -->
<robot name="fourdriver">
  <material name="body">
    <color rgba="0.93 0.55 0.13 1" />
  </material>
  <material name="tyre">
    <color rgba="0.12 0.12 0.12 1" />
  </material>
  <material name="mark">
    <color rgba="0.9 0.9 0.9 1" />
  </material>
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.23" rpy="0 0 0" />
      <geometry>
        <box size="0.7 0.4 0.2" />
      </geometry>
      <material name="body" />
    </visual>
    <collision>
      <origin xyz="0 0 0.23" rpy="0 0 0" />
      <geometry>
        <box size="0.7 0.4 0.2" />
      </geometry>
    </collision>
  </link>
  <link name="base_footprint" />
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_link" />
    <child link="base_footprint" />
    <origin xyz="0 0 0" rpy="0 0 0" />
  </joint>
  <link name="front_left_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.57079633 0 0" />
      <geometry>
        <cylinder radius="0.13" length="0.08" />
      </geometry>
      <material name="tyre" />
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.57079633 0 0" />
      <geometry>
        <cylinder radius="0.13" length="0.08" />
      </geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <box size="0.234 0.0832 0.03" />
      </geometry>
      <material name="mark" />
    </visual>
  </link>
  <joint name="front_left_wheel_joint" type="continuous">
    <parent link="base_link" />
    <child link="front_left_wheel" />
    <origin xyz="0.25 0.25 0.13" rpy="0 0 0" />
    <axis xyz="0 1 0" />
  </joint>
  <link name="front_right_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.57079633 0 0" />
      <geometry>
        <cylinder radius="0.13" length="0.08" />
      </geometry>
      <material name="tyre" />
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.57079633 0 0" />
      <geometry>
        <cylinder radius="0.13" length="0.08" />
      </geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <box size="0.234 0.0832 0.03" />
      </geometry>
      <material name="mark" />
    </visual>
  </link>
  <joint name="front_right_wheel_joint" type="continuous">
    <parent link="base_link" />
    <child link="front_right_wheel" />
    <origin xyz="0.25 -0.25 0.13" rpy="0 0 0" />
    <axis xyz="0 1 0" />
  </joint>
  <link name="rear_left_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.57079633 0 0" />
      <geometry>
        <cylinder radius="0.13" length="0.08" />
      </geometry>
      <material name="tyre" />
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.57079633 0 0" />
      <geometry>
        <cylinder radius="0.13" length="0.08" />
      </geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <box size="0.234 0.0832 0.03" />
      </geometry>
      <material name="mark" />
    </visual>
  </link>
  <joint name="rear_left_wheel_joint" type="continuous">
    <parent link="base_link" />
    <child link="rear_left_wheel" />
    <origin xyz="-0.25 0.25 0.13" rpy="0 0 0" />
    <axis xyz="0 1 0" />
  </joint>
  <link name="rear_right_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.57079633 0 0" />
      <geometry>
        <cylinder radius="0.13" length="0.08" />
      </geometry>
      <material name="tyre" />
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.57079633 0 0" />
      <geometry>
        <cylinder radius="0.13" length="0.08" />
      </geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <box size="0.234 0.0832 0.03" />
      </geometry>
      <material name="mark" />
    </visual>
  </link>
  <joint name="rear_right_wheel_joint" type="continuous">
    <parent link="base_link" />
    <child link="rear_right_wheel" />
    <origin xyz="-0.25 -0.25 0.13" rpy="0 0 0" />
    <axis xyz="0 1 0" />
  </joint>
</robot>
