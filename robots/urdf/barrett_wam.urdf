<?xml version="1.0"?>
<!-- The Barrett WAM, 7 DOF, written for motif from ../shared/reference/robots.md (Barrett's
     DH table and inertial data of Sept 2008, OpenRAVE joint limits, Barrett's velocity and
     torque limits, CHOMP's HERB collision spheres rewritten for the DH frames). Each DH link
     is a revolute joint about z (wam_jN) followed by a fixed joint (wam_dhN) carrying
     Tz(d) Tx(a) Rx(alpha), so that wam_linkN is DH frame N: motif::urdf::load folds the fixed
     joints and returns exactly the chain of include/motif/robots/barrett_wam.hpp. -->
<robot name="barrett_wam">
  <link name="wam_base">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.15"/></geometry>
    </collision>
  </link>
  <joint name="wam_j1" type="revolute">
    <parent link="wam_base"/>
    <child link="wam_j1_rotor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.618" upper="2.618" velocity="1.5708" effort="25"/>
  </joint>
  <link name="wam_j1_rotor"/>
  <joint name="wam_dh1" type="fixed">
    <parent link="wam_j1_rotor"/>
    <child link="wam_link1"/>
    <origin xyz="0.0 0 0.0" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="wam_link1">
    <inertial>
      <origin xyz="-0.00443 0.12189 -0.00066" rpy="0 0 0"/>
      <mass value="10.7677"/>
      <inertia ixx="0.13488033" iyy="0.11328369" izz="0.0904633" ixy="-0.00213041" ixz="-0.00012485" iyz="0.00068555"/>
    </inertial>
  </link>
  <joint name="wam_j2" type="revolute">
    <parent link="wam_link1"/>
    <child link="wam_j2_rotor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.972" upper="1.972" velocity="1.0472" effort="20"/>
  </joint>
  <link name="wam_j2_rotor"/>
  <joint name="wam_dh2" type="fixed">
    <parent link="wam_j2_rotor"/>
    <child link="wam_link2"/>
    <origin xyz="0.0 0 0.0" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="wam_link2">
    <inertial>
      <origin xyz="-0.00237 0.03106 0.01542" rpy="0 0 0"/>
      <mass value="3.8749"/>
      <inertia ixx="0.02140958" iyy="0.01377875" izz="0.01558906" ixy="0.00027172" ixz="2.461e-05" iyz="-0.0018192"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.4" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.5" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="wam_j3" type="revolute">
    <parent link="wam_link2"/>
    <child link="wam_j3_rotor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.74" upper="2.74" velocity="2.0944" effort="15"/>
  </joint>
  <link name="wam_j3_rotor"/>
  <joint name="wam_dh3" type="fixed">
    <parent link="wam_j3_rotor"/>
    <child link="wam_link3"/>
    <origin xyz="0.045 0 0.55" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="wam_link3">
    <inertial>
      <origin xyz="-0.03826 0.20751 3e-05" rpy="0 0 0"/>
      <mass value="1.8023"/>
      <inertia ixx="0.05911077" iyy="0.0032455" izz="0.05927043" ixy="-0.00249612" ixz="7.38e-06" iyz="-1.767e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="wam_j4" type="revolute">
    <parent link="wam_link3"/>
    <child link="wam_j4_rotor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.873" upper="3.142" velocity="2.0944" effort="15"/>
  </joint>
  <link name="wam_j4_rotor"/>
  <joint name="wam_dh4" type="fixed">
    <parent link="wam_j4_rotor"/>
    <child link="wam_link4"/>
    <origin xyz="-0.045 0 0.0" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="wam_link4">
    <inertial>
      <origin xyz="0.00553408 6.822e-05 0.11927695" rpy="0 0 0"/>
      <mass value="2.17266212"/>
      <inertia ixx="0.01067491" iyy="0.01058659" izz="0.00282036" ixy="4.503e-05" ixz="-0.00135557" iyz="-0.00011002"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="wam_j5" type="revolute">
    <parent link="wam_link4"/>
    <child link="wam_j5_rotor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.8" upper="1.309" velocity="4.1888" effort="5"/>
  </joint>
  <link name="wam_j5_rotor"/>
  <joint name="wam_dh5" type="fixed">
    <parent link="wam_j5_rotor"/>
    <child link="wam_link5"/>
    <origin xyz="0.0 0 0.3" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="wam_link5">
    <inertial>
      <origin xyz="5.483e-05 0.02886286 0.00148493" rpy="0 0 0"/>
      <mass value="0.35655692"/>
      <inertia ixx="0.00037112" iyy="0.00019434" izz="0.00038209" ixy="-8e-08" ixz="-3e-08" iyz="-1.613e-05"/>
    </inertial>
  </link>
  <joint name="wam_j6" type="revolute">
    <parent link="wam_link5"/>
    <child link="wam_j6_rotor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.571" upper="1.571" velocity="4.1888" effort="5"/>
  </joint>
  <link name="wam_j6_rotor"/>
  <joint name="wam_dh6" type="fixed">
    <parent link="wam_j6_rotor"/>
    <child link="wam_link6"/>
    <origin xyz="0.0 0 0.0" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="wam_link6">
    <inertial>
      <origin xyz="-5.923e-05 -0.01686123 0.02419052" rpy="0 0 0"/>
      <mass value="0.40915886"/>
      <inertia ixx="0.00054889" iyy="0.00023846" izz="0.00045133" ixy="1.9e-07" ixz="-1e-07" iyz="-4.43e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="wam_j7" type="revolute">
    <parent link="wam_link6"/>
    <child link="wam_j7_rotor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.002" upper="3.002" velocity="1.0472" effort="5"/>
  </joint>
  <link name="wam_j7_rotor"/>
  <joint name="wam_dh7" type="fixed">
    <parent link="wam_j7_rotor"/>
    <child link="wam_link7"/>
    <origin xyz="0.0 0 0.0609" rpy="0.0 0 0"/>
  </joint>
  <link name="wam_link7">
    <inertial>
      <origin xyz="0.00014836 7.252e-05 -0.00335185" rpy="0 0 0"/>
      <mass value="0.0754827"/>
      <inertia ixx="3.911e-05" iyy="3.877e-05" izz="7.614e-05" ixy="1.9e-07" ixz="0.0" iyz="0.0"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.04 0.12" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.04 0.12" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>
</robot>
