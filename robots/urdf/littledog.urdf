<?xml version="1.0"?>
<!-- LittleDog (Boston Dynamics), 12 DOF, written for motif from ../shared/reference/robots.md:
     body 1.8 kg; per leg hip roll (x), hip pitch (y), knee (y); the link masses at the middle
     of each link as in include/motif/robots/littledog.hpp; shin capsule r 0.012 and foot
     sphere r 0.0103. A fixed joint places each foot (the xx_foot link) at the foot centre. -->
<robot name="littledog">
  <link name="body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.001625" iyy="0.009178" izz="0.008794" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.18 0.05"/></geometry>
    </collision>
  </link>
  <joint name="lf_hip_roll" type="revolute">
    <parent link="body"/>
    <child link="lf_hip"/>
    <origin xyz="0.101 0.03625 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" velocity="10" effort="10"/>
  </joint>
  <link name="lf_hip">
    <inertial>
      <origin xyz="0 0.0118 0" rpy="0 0 0"/>
      <mass value="0.0623"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="lf_hip_pitch" type="revolute">
    <parent link="lf_hip"/>
    <child link="lf_upper_leg"/>
    <origin xyz="0 0.0236 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.5" upper="2.4" velocity="10" effort="10"/>
  </joint>
  <link name="lf_upper_leg">
    <inertial>
      <origin xyz="0 0 -0.03755" rpy="0 0 0"/>
      <mass value="0.1279"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="lf_knee" type="revolute">
    <parent link="lf_upper_leg"/>
    <child link="lf_lower_leg"/>
    <origin xyz="0 0 -0.0751" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="1.0" velocity="10" effort="10"/>
  </joint>
  <link name="lf_lower_leg">
    <inertial>
      <origin xyz="-0.01325 0 -0.04925" rpy="0 0 0"/>
      <mass value="0.0464"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.01325 0 -0.04925" rpy="0 -2.8787799717885303 0"/>
      <geometry><cylinder radius="0.012" length="0.10200245095094529"/></geometry>
    </collision>
  </link>
  <joint name="lf_foot_fixed" type="fixed">
    <parent link="lf_lower_leg"/>
    <child link="lf_foot"/>
    <origin xyz="-0.0265 0 -0.0985" rpy="0 0 0"/>
  </joint>
  <link name="lf_foot">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0103"/></geometry>
    </collision>
  </link>
  <joint name="rf_hip_roll" type="revolute">
    <parent link="body"/>
    <child link="rf_hip"/>
    <origin xyz="0.101 -0.03625 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" velocity="10" effort="10"/>
  </joint>
  <link name="rf_hip">
    <inertial>
      <origin xyz="0 -0.0118 0" rpy="0 0 0"/>
      <mass value="0.0623"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="rf_hip_pitch" type="revolute">
    <parent link="rf_hip"/>
    <child link="rf_upper_leg"/>
    <origin xyz="0 -0.0236 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.5" upper="2.4" velocity="10" effort="10"/>
  </joint>
  <link name="rf_upper_leg">
    <inertial>
      <origin xyz="0 0 -0.03755" rpy="0 0 0"/>
      <mass value="0.1279"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="rf_knee" type="revolute">
    <parent link="rf_upper_leg"/>
    <child link="rf_lower_leg"/>
    <origin xyz="0 0 -0.0751" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="1.0" velocity="10" effort="10"/>
  </joint>
  <link name="rf_lower_leg">
    <inertial>
      <origin xyz="-0.01325 0 -0.04925" rpy="0 0 0"/>
      <mass value="0.0464"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.01325 0 -0.04925" rpy="0 -2.8787799717885303 0"/>
      <geometry><cylinder radius="0.012" length="0.10200245095094529"/></geometry>
    </collision>
  </link>
  <joint name="rf_foot_fixed" type="fixed">
    <parent link="rf_lower_leg"/>
    <child link="rf_foot"/>
    <origin xyz="-0.0265 0 -0.0985" rpy="0 0 0"/>
  </joint>
  <link name="rf_foot">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0103"/></geometry>
    </collision>
  </link>
  <joint name="lh_hip_roll" type="revolute">
    <parent link="body"/>
    <child link="lh_hip"/>
    <origin xyz="-0.101 0.03625 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" velocity="10" effort="10"/>
  </joint>
  <link name="lh_hip">
    <inertial>
      <origin xyz="0 0.0118 0" rpy="0 0 0"/>
      <mass value="0.0623"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="lh_hip_pitch" type="revolute">
    <parent link="lh_hip"/>
    <child link="lh_upper_leg"/>
    <origin xyz="0 0.0236 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.4" upper="3.5" velocity="10" effort="10"/>
  </joint>
  <link name="lh_upper_leg">
    <inertial>
      <origin xyz="0 0 -0.03755" rpy="0 0 0"/>
      <mass value="0.1279"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="lh_knee" type="revolute">
    <parent link="lh_upper_leg"/>
    <child link="lh_lower_leg"/>
    <origin xyz="0 0 -0.0751" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="3.1" velocity="10" effort="10"/>
  </joint>
  <link name="lh_lower_leg">
    <inertial>
      <origin xyz="0.01325 0 -0.04925" rpy="0 0 0"/>
      <mass value="0.0464"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.01325 0 -0.04925" rpy="0 2.8787799717885303 0"/>
      <geometry><cylinder radius="0.012" length="0.10200245095094529"/></geometry>
    </collision>
  </link>
  <joint name="lh_foot_fixed" type="fixed">
    <parent link="lh_lower_leg"/>
    <child link="lh_foot"/>
    <origin xyz="0.0265 0 -0.0985" rpy="0 0 0"/>
  </joint>
  <link name="lh_foot">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0103"/></geometry>
    </collision>
  </link>
  <joint name="rh_hip_roll" type="revolute">
    <parent link="body"/>
    <child link="rh_hip"/>
    <origin xyz="-0.101 -0.03625 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" velocity="10" effort="10"/>
  </joint>
  <link name="rh_hip">
    <inertial>
      <origin xyz="0 -0.0118 0" rpy="0 0 0"/>
      <mass value="0.0623"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="rh_hip_pitch" type="revolute">
    <parent link="rh_hip"/>
    <child link="rh_upper_leg"/>
    <origin xyz="0 -0.0236 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.4" upper="3.5" velocity="10" effort="10"/>
  </joint>
  <link name="rh_upper_leg">
    <inertial>
      <origin xyz="0 0 -0.03755" rpy="0 0 0"/>
      <mass value="0.1279"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="rh_knee" type="revolute">
    <parent link="rh_upper_leg"/>
    <child link="rh_lower_leg"/>
    <origin xyz="0 0 -0.0751" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="3.1" velocity="10" effort="10"/>
  </joint>
  <link name="rh_lower_leg">
    <inertial>
      <origin xyz="0.01325 0 -0.04925" rpy="0 0 0"/>
      <mass value="0.0464"/>
      <inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.01325 0 -0.04925" rpy="0 2.8787799717885303 0"/>
      <geometry><cylinder radius="0.012" length="0.10200245095094529"/></geometry>
    </collision>
  </link>
  <joint name="rh_foot_fixed" type="fixed">
    <parent link="rh_lower_leg"/>
    <child link="rh_foot"/>
    <origin xyz="0.0265 0 -0.0985" rpy="0 0 0"/>
  </joint>
  <link name="rh_foot">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0103"/></geometry>
    </collision>
  </link>
</robot>
