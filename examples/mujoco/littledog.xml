<!-- Boston Dynamics' LittleDog for MuJoCo (seed ch. 5; issue 14), written from
     ../shared/reference/robots.md to agree with include/motif/robots/littledog.hpp, which
     tests/test_littledog_mjcf.cpp checks (feet at 1,000 joint vectors to 1e-9 m, total mass,
     centre of mass).

     From the reference (the public URDF): the body's mass and inertia, the hip-roll joint
     origins, the roll-to-pitch, pitch-to-knee and knee-to-foot offsets, the link masses, the
     joint limits, the foot sphere and the shin capsule. As in littledog.hpp, each link's
     centre of mass is the middle of the link.
     Assumptions (not in the reference): the leg links' inertias (thin rods about their
     centres of mass, roughly m L^2 / 12; the hip link a small sphere), joint damping
     0.01 N m s / rad and armature 0.0002 kg m^2, motor torque limits +-3 N m, the body's
     collision box (0.30 x 0.18 x 0.05 m, massless: the body's inertia is the reference's).
     The timestep, 0.5 ms, puts five steps in a 400 Hz PD period. Friction cones elliptic.
     The semi-implicit Euler integrator: the implicit one halved the speed (10.6x real time
     standing instead of 22.7x) and the damping needs no implicit step (armature / damping
     = 20 ms, forty timesteps).
     Contact: robot geoms (contype 1, conaffinity 0) touch the terrain (contype 0,
     conaffinity 1) and not each other. Each foot is a massless child body of its lower leg
     with a site for a 3-axis force sensor: the force the foot takes from the terrain. -->
<mujoco model="littledog">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option timestep="0.0005" gravity="0 0 -9.81" cone="elliptic" integrator="Euler"/>
  <default>
    <joint damping="0.01" armature="0.0002" limited="true"/>
    <geom contype="1" conaffinity="0" condim="3" friction="0.8 0.005 0.0001" solref="0.005 1" mass="0"/>
    <motor ctrlrange="-3 3" gear="1"/>
  </default>
  <worldbody>
    <body name="body" pos="0 0 0.2">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="1.8" diaginertia="0.001625 0.009178 0.008794"/>
      <geom name="body" type="box" size="0.15 0.09 0.025"/>
      <body name="LF_hip" pos="0.101 0.03625 0">
        <joint name="LF_roll" axis="1 0 0" range="-0.6 0.6"/>
        <inertial pos="0 0.0118 0" mass="0.0623" diaginertia="4e-6 4e-6 4e-6"/>
        <body name="LF_upper" pos="0 0.0236 0">
          <joint name="LF_pitch" axis="0 1 0" range="-3.5 2.4"/>
          <inertial pos="0 0 -0.03755" mass="0.1279" diaginertia="6e-5 6e-5 2e-6"/>
          <body name="LF_lower" pos="0 0 -0.0751">
            <joint name="LF_knee" axis="0 1 0" range="-3.1 1.0"/>
            <inertial pos="-0.01325 0 -0.04925" mass="0.0464" diaginertia="4e-5 4e-5 1e-6"/>
            <geom name="LF_shin" type="capsule" fromto="0 0 0 -0.0233817911017353 0 -0.0869096763592801" size="0.012"/>
            <body name="LF_foot" pos="-0.0265 0 -0.0985">
              <geom name="LF_foot" type="sphere" size="0.0103"/>
              <site name="LF_foot" size="0.005"/>
            </body>
          </body>
        </body>
      </body>
      <body name="RF_hip" pos="0.101 -0.03625 0">
        <joint name="RF_roll" axis="1 0 0" range="-0.6 0.6"/>
        <inertial pos="0 -0.0118 0" mass="0.0623" diaginertia="4e-6 4e-6 4e-6"/>
        <body name="RF_upper" pos="0 -0.0236 0">
          <joint name="RF_pitch" axis="0 1 0" range="-3.5 2.4"/>
          <inertial pos="0 0 -0.03755" mass="0.1279" diaginertia="6e-5 6e-5 2e-6"/>
          <body name="RF_lower" pos="0 0 -0.0751">
            <joint name="RF_knee" axis="0 1 0" range="-3.1 1.0"/>
            <inertial pos="-0.01325 0 -0.04925" mass="0.0464" diaginertia="4e-5 4e-5 1e-6"/>
            <geom name="RF_shin" type="capsule" fromto="0 0 0 -0.0233817911017353 0 -0.0869096763592801" size="0.012"/>
            <body name="RF_foot" pos="-0.0265 0 -0.0985">
              <geom name="RF_foot" type="sphere" size="0.0103"/>
              <site name="RF_foot" size="0.005"/>
            </body>
          </body>
        </body>
      </body>
      <body name="LH_hip" pos="-0.101 0.03625 0">
        <joint name="LH_roll" axis="1 0 0" range="-0.6 0.6"/>
        <inertial pos="0 0.0118 0" mass="0.0623" diaginertia="4e-6 4e-6 4e-6"/>
        <body name="LH_upper" pos="0 0.0236 0">
          <joint name="LH_pitch" axis="0 1 0" range="-2.4 3.5"/>
          <inertial pos="0 0 -0.03755" mass="0.1279" diaginertia="6e-5 6e-5 2e-6"/>
          <body name="LH_lower" pos="0 0 -0.0751">
            <joint name="LH_knee" axis="0 1 0" range="-1.0 3.1"/>
            <inertial pos="0.01325 0 -0.04925" mass="0.0464" diaginertia="4e-5 4e-5 1e-6"/>
            <geom name="LH_shin" type="capsule" fromto="0 0 0 0.0233817911017353 0 -0.0869096763592801" size="0.012"/>
            <body name="LH_foot" pos="0.0265 0 -0.0985">
              <geom name="LH_foot" type="sphere" size="0.0103"/>
              <site name="LH_foot" size="0.005"/>
            </body>
          </body>
        </body>
      </body>
      <body name="RH_hip" pos="-0.101 -0.03625 0">
        <joint name="RH_roll" axis="1 0 0" range="-0.6 0.6"/>
        <inertial pos="0 -0.0118 0" mass="0.0623" diaginertia="4e-6 4e-6 4e-6"/>
        <body name="RH_upper" pos="0 -0.0236 0">
          <joint name="RH_pitch" axis="0 1 0" range="-2.4 3.5"/>
          <inertial pos="0 0 -0.03755" mass="0.1279" diaginertia="6e-5 6e-5 2e-6"/>
          <body name="RH_lower" pos="0 0 -0.0751">
            <joint name="RH_knee" axis="0 1 0" range="-1.0 3.1"/>
            <inertial pos="0.01325 0 -0.04925" mass="0.0464" diaginertia="4e-5 4e-5 1e-6"/>
            <geom name="RH_shin" type="capsule" fromto="0 0 0 0.0233817911017353 0 -0.0869096763592801" size="0.012"/>
            <body name="RH_foot" pos="0.0265 0 -0.0985">
              <geom name="RH_foot" type="sphere" size="0.0103"/>
              <site name="RH_foot" size="0.005"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="LF_roll" joint="LF_roll"/>
    <motor name="LF_pitch" joint="LF_pitch"/>
    <motor name="LF_knee" joint="LF_knee"/>
    <motor name="RF_roll" joint="RF_roll"/>
    <motor name="RF_pitch" joint="RF_pitch"/>
    <motor name="RF_knee" joint="RF_knee"/>
    <motor name="LH_roll" joint="LH_roll"/>
    <motor name="LH_pitch" joint="LH_pitch"/>
    <motor name="LH_knee" joint="LH_knee"/>
    <motor name="RH_roll" joint="RH_roll"/>
    <motor name="RH_pitch" joint="RH_pitch"/>
    <motor name="RH_knee" joint="RH_knee"/>
  </actuator>
  <sensor>
    <force name="LF_foot_force" site="LF_foot"/>
    <force name="RF_foot_force" site="RF_foot"/>
    <force name="LH_foot_force" site="LH_foot"/>
    <force name="RH_foot_force" site="RH_foot"/>
  </sensor>
</mujoco>
