<?xml version="1.0"?>
<!-- An ABB IRB140-like 6-axis arm, written for pvc from published geometry and assumed
     inertias. Units: m, kg, kg*m^2, rad, N*m, rad/s.

     Geometry (exact): the Denavit-Hartenberg model of pvc-core (crates/pvc-core/src/
     kinematics.rs), from ABB's IRB140 product specification dimension drawing: axis 2 is
     70 mm ahead of axis 1 and 352 mm above the floor, the upper arm 360 mm, axis 3 to the
     wrist centre 380 mm, wrist centre to flange 65 mm. Every link frame is parallel to the
     base frame at q = 0 (ABB's calibration pose: upper arm vertical, forearm along +x), so
     the flange centre is at (0.515, 0, 0.712). Axis 1 turns about +z, axes 2, 3, 5 about +y
     (positive tilts forward and down), axes 4, 6 about +x. The tool0 frame is the flange with
     z out of it and x up at q = 0, as DH frame 6.

     Limits: velocity = ABB's maximum joint speeds (3.49, 3.49, 4.53, 6.28, 6.28, 7.85 rad/s);
     ranges close to the product specification's working range (axis 1 +-180 deg, 2 -90..+110,
     3 -230..+50, 4 +-200, 5 +-115, 6 +-400). ABB publishes no joint torques: the efforts
     below are ASSUMED, about twice the largest gravity torque of this model with the arm
     stretched out (axis 2: 133 N*m, axis 3: 32 N*m).

     Inertias: ASSUMED, ~62 kg moving (ABB gives 98 kg for the whole robot), each link a
     uniform solid of the stated size:
       link_1 column   27 kg, cylinder r 0.15 h 0.35, centre (0.03, 0, 0.20)
       link_2 upper arm 12 kg, box 0.12 x 0.15 x 0.36, centre (0, 0, 0.18)
       link_3 forearm  14 kg, box 0.35 x 0.15 x 0.15, centre (0.05, 0, 0.03) (wrist motors)
       link_4 tube      5 kg, cylinder along x r 0.05 h 0.18, centre (0.09, 0, 0)
       link_5 wrist     3 kg, box 0.10 x 0.08 x 0.08, centre (0.03, 0, 0)
       link_6 flange  0.5 kg, disc along x r 0.04 h 0.02, centre (-0.01, 0, 0)
     No friction data are published: damping and friction are 0 here (tests add them). -->
<robot name="irb140">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="36"/>
      <inertia ixx="0.5" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.6"/>
    </inertial>
  </link>
  <link name="link_1">
    <inertial>
      <origin xyz="0.03 0 0.20"/>
      <mass value="27"/>
      <inertia ixx="0.4275" ixy="0" ixz="0" iyy="0.4275" iyz="0" izz="0.30375"/>
    </inertial>
  </link>
  <link name="link_2">
    <inertial>
      <origin xyz="0 0 0.18"/>
      <mass value="12"/>
      <inertia ixx="0.1521" ixy="0" ixz="0" iyy="0.144" iyz="0" izz="0.0369"/>
    </inertial>
  </link>
  <link name="link_3">
    <inertial>
      <origin xyz="0.05 0 0.03"/>
      <mass value="14"/>
      <inertia ixx="0.0525" ixy="0" ixz="0" iyy="0.16916666666666666" iyz="0" izz="0.16916666666666666"/>
    </inertial>
  </link>
  <link name="link_4">
    <inertial>
      <origin xyz="0.09 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.00625" ixy="0" ixz="0" iyy="0.016625" iyz="0" izz="0.016625"/>
    </inertial>
  </link>
  <link name="link_5">
    <inertial>
      <origin xyz="0.03 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.0032" ixy="0" ixz="0" iyy="0.0041" iyz="0" izz="0.0041"/>
    </inertial>
  </link>
  <link name="link_6">
    <inertial>
      <origin xyz="-0.01 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.00021666666666666666" iyz="0" izz="0.00021666666666666666"/>
    </inertial>
  </link>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1416" upper="3.1416" effort="200" velocity="3.49"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.070 0 0.352" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.9199" effort="300" velocity="3.49"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 0 0.360" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-4.0143" upper="0.8727" effort="120" velocity="4.53"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.200 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.4907" upper="3.4907" effort="30" velocity="6.28"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.180 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0071" upper="2.0071" effort="30" velocity="6.28"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.065 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.9813" upper="6.9813" effort="15" velocity="7.85"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="joint_6-tool0" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 -1.5707963267948966 3.141592653589793"/>
  </joint>
</robot>
