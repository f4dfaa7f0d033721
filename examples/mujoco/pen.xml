<!-- motif: grasping a thin pen lying on a table (seed sec 3.5.2, Fig 3.11b). A floating
     compliant hand (wrist + hand with the force/torque sensor site) with two finger pads that
     slide towards each other along y. The demonstrated hand height holds the pads' lower edges
     above the pen's top: replayed by position alone the pads close over the pen. The program
     drives the wrist (impedance + force control through xfrc_applied) and the pads (low-gain
     PD through qfrc_applied). -->
<mujoco model="motif_pen">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 -9.81" cone="elliptic" impratio="5"/>
  <default>
    <geom friction="0.3 0.005 0.0001" solref="0.004 1" rgba="0.7 0.7 0.7 1"/>
  </default>
  <worldbody>
    <light pos="0 0 2"/>
    <geom name="table" type="box" pos="0 0 -0.02" size="0.3 0.3 0.02" rgba="0.85 0.8 0.7 1"/>
    <body name="pen" pos="0 0 0.004">
      <freejoint name="pen"/>
      <!-- Axis along x. The transverse inertias are a 13 cm rod's (2.1e-5 kg m^2); the axial
           one (1.2e-7 for an 8 mm rod) made 2 ms contact steps unstable and is raised to
           5e-6 (rolling is slowed, nothing else changes). -->
      <inertial pos="0 0 0" mass="0.015" diaginertia="5e-6 2.1e-5 2.1e-5"/>
      <geom name="pen" type="capsule" fromto="-0.065 0 0 0.065 0 0" size="0.004" friction="0.6 0.005 0.0001" rgba="0.1 0.2 0.8 1"/>
    </body>
    <body name="wrist" pos="0 0 0.052">
      <freejoint name="wrist"/>
      <geom name="wrist" type="box" pos="0 0 0.08" size="0.03 0.03 0.03" mass="0.8" contype="0" conaffinity="0" rgba="0.3 0.3 0.8 1"/>
      <body name="hand" pos="0 0 0">
        <site name="ft" pos="0 0 0.05"/>
        <geom name="palm" type="box" pos="0 0 0.03" size="0.03 0.06 0.01" mass="0.4" rgba="0.3 0.5 0.8 1"/>
        <!-- Pads: inner faces 4 cm either side of the centre when open; travel q closes them. -->
        <body name="finger_a" pos="0 -0.044 0">
          <joint name="finger_a" type="slide" axis="0 1 0" range="0 0.045" damping="1"/>
          <geom type="box" pos="0 0 0" size="0.015 0.004 0.02" mass="0.05" rgba="0.2 0.2 0.2 1"/>
        </body>
        <body name="finger_b" pos="0 0.044 0">
          <joint name="finger_b" type="slide" axis="0 -1 0" range="0 0.045" damping="1"/>
          <geom type="box" pos="0 0 0" size="0.015 0.004 0.02" mass="0.05" rgba="0.2 0.2 0.2 1"/>
        </body>
      </body>
    </body>
  </worldbody>
  <contact>
    <exclude body1="hand" body2="finger_a"/>
    <exclude body1="hand" body2="finger_b"/>
  </contact>
  <sensor>
    <force name="ft_force" site="ft"/>
    <torque name="ft_torque" site="ft"/>
  </sensor>
</mujoco>
