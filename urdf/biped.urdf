<?xml version="1.0"?>
<!--
  The 5-link, 6-DOF biped of Paul's bilateral-decoupling paper, with the default
  morphology (every morphology gene 0: radius 0.1 ul, mass 0.25 um).

  Units: 1 ul = 1 m, 1 um = 1 kg. Frame: x forward (walking direction), y left, z up.
  bipedga builds each individual's body from this file (bipedga/body.py), rewriting
  the numbers from the spec and the genome; the topology, link and joint names and
  joint axes are taken from here. `bipedga urdf` writes this file again from the spec.

  Joint names (a public contract, the column order of every joint array):
    left_hip_roll, left_hip_pitch, left_knee, right_hip_roll, right_hip_pitch, right_knee
  Sign conventions are anatomical and mirrored, so identical commands give
  mirror-symmetric motion: hip roll + = abduction (foot outward; the right roll
  axis is -x), hip pitch + = flexion (foot forward), knee - = flexion (foot backward).
-->
<robot name="biped">
  <link name="waist">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0539583" ixy="0" ixz="0" iyy="0.00125" iyz="0" izz="0.0539583"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.1" length="1.6"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.1" length="1.6"/></geometry>
    </collision>
  </link>

  <link name="left_hip_socket">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.016" ixy="0" ixz="0" iyy="0.016" iyz="0" izz="0.016"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.2"/></geometry></collision>
  </link>
  <link name="left_upper_leg">
    <inertial>
      <origin xyz="0 0 -0.8" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0539583" ixy="0" ixz="0" iyy="0.0539583" iyz="0" izz="0.00125"/>
    </inertial>
    <visual><origin xyz="0 0 -0.8" rpy="0 0 0"/><geometry><cylinder radius="0.1" length="1.6"/></geometry></visual>
    <collision><origin xyz="0 0 -0.8" rpy="0 0 0"/><geometry><cylinder radius="0.1" length="1.6"/></geometry></collision>
  </link>
  <link name="left_knee_socket">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.016" ixy="0" ixz="0" iyy="0.016" iyz="0" izz="0.016"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.2"/></geometry></collision>
  </link>
  <link name="left_lower_leg">
    <inertial>
      <origin xyz="0 0 -0.8" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0539583" ixy="0" ixz="0" iyy="0.0539583" iyz="0" izz="0.00125"/>
    </inertial>
    <visual><origin xyz="0 0 -0.8" rpy="0 0 0"/><geometry><cylinder radius="0.1" length="1.6"/></geometry></visual>
    <collision><origin xyz="0 0 -0.8" rpy="0 0 0"/><geometry><cylinder radius="0.1" length="1.6"/></geometry></collision>
  </link>
  <link name="left_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.08" ixy="0" ixz="0" iyy="0.0933333" iyz="0" izz="0.0933333"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.4" length="0.8"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.4" length="0.8"/></geometry></collision>
  </link>

  <joint name="left_hip_roll" type="revolute">
    <parent link="waist"/><child link="left_hip_socket"/>
    <origin xyz="0 0.8 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.261799" upper="0.261799" effort="75" velocity="100"/>
  </joint>
  <joint name="left_hip_pitch" type="revolute">
    <parent link="left_hip_socket"/><child link="left_upper_leg"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.448799" upper="0.448799" effort="75" velocity="100"/>
  </joint>
  <joint name="left_knee" type="revolute">
    <parent link="left_upper_leg"/><child link="left_knee_socket"/>
    <origin xyz="0 0 -1.6" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.570796" upper="0" effort="75" velocity="100"/>
  </joint>
  <joint name="left_shank" type="fixed">
    <parent link="left_knee_socket"/><child link="left_lower_leg"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="left_ankle" type="fixed">
    <parent link="left_lower_leg"/><child link="left_foot"/>
    <origin xyz="0 0 -1.4" rpy="0 0 0"/>
  </joint>

  <link name="right_hip_socket">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.016" ixy="0" ixz="0" iyy="0.016" iyz="0" izz="0.016"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.2"/></geometry></collision>
  </link>
  <link name="right_upper_leg">
    <inertial>
      <origin xyz="0 0 -0.8" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0539583" ixy="0" ixz="0" iyy="0.0539583" iyz="0" izz="0.00125"/>
    </inertial>
    <visual><origin xyz="0 0 -0.8" rpy="0 0 0"/><geometry><cylinder radius="0.1" length="1.6"/></geometry></visual>
    <collision><origin xyz="0 0 -0.8" rpy="0 0 0"/><geometry><cylinder radius="0.1" length="1.6"/></geometry></collision>
  </link>
  <link name="right_knee_socket">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.016" ixy="0" ixz="0" iyy="0.016" iyz="0" izz="0.016"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.2"/></geometry></collision>
  </link>
  <link name="right_lower_leg">
    <inertial>
      <origin xyz="0 0 -0.8" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0539583" ixy="0" ixz="0" iyy="0.0539583" iyz="0" izz="0.00125"/>
    </inertial>
    <visual><origin xyz="0 0 -0.8" rpy="0 0 0"/><geometry><cylinder radius="0.1" length="1.6"/></geometry></visual>
    <collision><origin xyz="0 0 -0.8" rpy="0 0 0"/><geometry><cylinder radius="0.1" length="1.6"/></geometry></collision>
  </link>
  <link name="right_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.08" ixy="0" ixz="0" iyy="0.0933333" iyz="0" izz="0.0933333"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.4" length="0.8"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.4" length="0.8"/></geometry></collision>
  </link>

  <joint name="right_hip_roll" type="revolute">
    <parent link="waist"/><child link="right_hip_socket"/>
    <origin xyz="0 -0.8 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.261799" upper="0.261799" effort="75" velocity="100"/>
  </joint>
  <joint name="right_hip_pitch" type="revolute">
    <parent link="right_hip_socket"/><child link="right_upper_leg"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.448799" upper="0.448799" effort="75" velocity="100"/>
  </joint>
  <joint name="right_knee" type="revolute">
    <parent link="right_upper_leg"/><child link="right_knee_socket"/>
    <origin xyz="0 0 -1.6" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.570796" upper="0" effort="75" velocity="100"/>
  </joint>
  <joint name="right_shank" type="fixed">
    <parent link="right_knee_socket"/><child link="right_lower_leg"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_ankle" type="fixed">
    <parent link="right_lower_leg"/><child link="right_foot"/>
    <origin xyz="0 0 -1.4" rpy="0 0 0"/>
  </joint>
</robot>
