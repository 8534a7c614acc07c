<?xml version="1.0"?>
<!-- A planar two-link arm in the vertical x-z plane, written for pvc's tests and examples.
     Units: m, kg, kg*m^2, rad, N*m, rad/s.
     Both joints turn about -y, so q grows from +x towards +z (up); gravity is -z.
     Links are uniform slender rods (length l, mass m): centre of mass at l/2, inertia
     m*l^2/12 about the two axes across the rod and a small 1e-4 kg*m^2 along it (a rod of
     finite thickness; it does not enter the planar dynamics).
       link_1: l1 = 1.0, m1 = 2.0  ->  I = 2*1/12 = 0.16666666666666666
       link_2: l2 = 0.8, m2 = 1.0  ->  I = 0.64/12 = 0.05333333333333334
     The tool is the tip of link_2. Effort limits 40 and 15 N*m hold the arm against gravity
     when stretched horizontally (gravity torques 29.43 and 3.92 N*m). -->
<robot name="planar_2r">
  <link name="base_link"/>
  <link name="link_1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.16666666666666666" iyz="0" izz="0.16666666666666666"/>
    </inertial>
  </link>
  <link name="link_2">
    <inertial>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.05333333333333334" iyz="0" izz="0.05333333333333334"/>
    </inertial>
  </link>
  <link name="tool"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="40" velocity="3.0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="15" velocity="4.0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link_2"/>
    <child link="tool"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/>
  </joint>
</robot>
