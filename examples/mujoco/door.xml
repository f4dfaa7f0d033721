<!-- motif: a door with a lever handle and a compliant floating hand (seed sec 3.5.2, Fig 3.11a).
     The hand (wrist + sensor body) floats on a free joint; the program drives it with Cartesian
     impedance plus force control through xfrc_applied. The grasp is a weld: the hand holds the
     lever firmly, as the seed's Barrett hand did. The latch is in the program: the door is
     held closed while the handle is above its release angle. -->
<mujoco model="motif_door">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 -9.81"/>
  <default>
    <geom contype="0" conaffinity="0" rgba="0.7 0.7 0.7 1"/>
  </default>
  <worldbody>
    <light pos="0 0 3"/>
    <geom name="floor" type="plane" size="2 2 0.1" rgba="0.9 0.9 0.9 1"/>
    <geom name="frame_left" type="box" pos="0.62 0.47 1.0" size="0.03 0.02 1.0"/>
    <!-- Door: hinge on the +y edge, opens towards the robot (-x) for positive angles. A
         closer spring (stiffness, springref) and hinge damping. -->
    <body name="door" pos="0.6 0.45 0">
      <joint name="door" type="hinge" axis="0 0 -1" range="0 1.5" damping="3" stiffness="3" springref="-0.3"/>
      <geom name="panel" type="box" pos="0 -0.4 1.0" size="0.02 0.4 1.0" mass="8" rgba="0.6 0.45 0.3 1"/>
      <!-- Lever handle on the robot side: turns about the door normal, tip goes down for
           positive angles; return spring with preload. -->
      <body name="handle" pos="-0.07 -0.72 1.0">
        <joint name="handle" type="hinge" axis="-1 0 0" range="0 1.0" damping="0.05" stiffness="2" springref="-0.4"/>
        <geom name="spindle" type="cylinder" fromto="0.05 0 0 0 0 0" size="0.01" mass="0.05"/>
        <geom name="lever" type="capsule" fromto="0 0 0 0 0.12 0" size="0.012" mass="0.15" rgba="0.8 0.8 0.2 1"/>
        <site name="grip" pos="0 0.09 0"/>
      </body>
    </body>
    <!-- The hand starts at the grip site (door and handle at zero), so the weld's default
         relative pose is the grasp. -->
    <body name="wrist" pos="0.53 -0.18 1.0">
      <freejoint name="wrist"/>
      <geom name="wrist" type="box" pos="-0.09 0 0" size="0.04 0.04 0.04" mass="1.0" rgba="0.3 0.3 0.8 1"/>
      <body name="hand" pos="0 0 0">
        <geom name="palm" type="box" pos="-0.03 0 0" size="0.02 0.03 0.03" mass="0.5" rgba="0.3 0.5 0.8 1"/>
        <site name="ft" pos="0 0 0"/>
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="grasp" body1="hand" body2="handle"/>
  </equality>
  <sensor>
    <force name="ft_force" site="ft"/>
    <torque name="ft_torque" site="ft"/>
  </sensor>
</mujoco>
