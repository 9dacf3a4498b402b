<!--
  14-axis biped after Fujimoto and Kawamura (AMC 1998, paper 004, Fig. 2 and Table 1).
  The robot alone: no floor, no light. Every number and deviation: README.md beside this file.
  Frames: world z up, robot faces +x, left leg at +y. One hinge per body.
-->
<mujoco model="biped_force_distribution">
  <compiler angle="radian" autolimits="true"/>

  <!-- 1 kHz physics (the paper's controller ran at 2 ms; we control every 1 ms step). -->
  <option timestep="0.001" integrator="implicitfast"/>

  <default>
    <default class="biped">
      <!-- Armature: reflected rotor inertia of a small DC motor through a 50:1 harmonic
           drive, J_rotor ~ 8e-6 kg m^2 x 50^2 = 0.02 kg m^2. Damping: gear and back-EMF
           losses, integrated implicitly by MuJoCo. -->
      <joint type="hinge" armature="0.02" damping="0.5" frictionloss="0.0"/>
      <!-- Motor actuators drive torque directly; limits per joint role below. -->
      <motor ctrllimited="true" forcelimited="true"/>
      <site group="4" rgba="1 0.2 0.2 1" size="0.01"/>
      <default class="visual">
        <geom group="2" contype="0" conaffinity="0" density="0" rgba="0.7 0.7 0.75 1"/>
      </default>
      <default class="collision">
        <!-- contype 1, conaffinity 0: robot geoms touch the floor (1/1) but not each other. -->
        <geom group="3" contype="1" conaffinity="0" density="0" rgba="0.2 0.6 0.2 0.3"/>
        <default class="foot">
          <!-- Flat 0.18 m x 0.10 m sole (paper sec. 4: foot length 0.18 m). -->
          <geom type="box" size="0.09 0.05 0.01" friction="1.0 0.02 0.001" condim="3"
                solref="0.005 1" solimp="0.95 0.99 0.001"/>
        </default>
      </default>

      <!-- Joint roles. Ranges are mechanical stops of a human-like leg; torque limits are the
           repeated peak torques of the Harmonic Drive CSF units named in Fig. 2. -->
      <default class="hip_yaw">
        <joint axis="0 0 1" range="-0.8 0.8"/>
        <motor ctrlrange="-18 18" forcerange="-18 18"/>
      </default>
      <default class="hip_roll">
        <joint axis="1 0 0" range="-0.5 0.5"/>
        <motor ctrlrange="-18 18" forcerange="-18 18"/>
      </default>
      <default class="hip_pitch">
        <joint axis="0 1 0" range="-1.8 0.6"/>
        <motor ctrlrange="-34 34" forcerange="-34 34"/>
      </default>
      <default class="knee">
        <joint axis="0 1 0" range="0 2.2"/>
        <motor ctrlrange="-34 34" forcerange="-34 34"/>
      </default>
      <default class="ankle_pitch">
        <joint axis="0 1 0" range="-1.0 1.0"/>
        <motor ctrlrange="-18 18" forcerange="-18 18"/>
      </default>
      <default class="ankle_roll">
        <joint axis="1 0 0" range="-0.5 0.5"/>
        <motor ctrlrange="-18 18" forcerange="-18 18"/>
      </default>
      <default class="shoulder_pitch">
        <joint axis="0 1 0" range="-3.0 3.0" armature="0.01"/>
        <motor ctrlrange="-9 9" forcerange="-9 9"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- Trunk origin 0.03 m above the hip axes; at z = 0.601 m in the zero pose. -->
    <body name="trunk" pos="0 0 0.601" childclass="biped">
      <freejoint name="root"/>
      <!-- Trunk + head + electronics: 21.446 kg minus legs (2 x 5.1) and arms (2 x 0.8). -->
      <inertial pos="0 0 0.18" mass="9.646" diaginertia="0.335 0.307 0.064"/>
      <geom class="visual" type="box" size="0.06 0.12 0.04" pos="0 0 0"/>
      <geom class="visual" type="box" size="0.075 0.11 0.18" pos="0 0 0.22"/>
      <geom class="visual" type="box" size="0.06 0.07 0.085" pos="0 0 0.525"/>
      <geom class="collision" type="box" size="0.075 0.11 0.24" pos="0 0 0.2"/>
      <site name="trunk" pos="0 0 0"/>
      <site name="imu" pos="0 0 0.30"/>
      <!-- Head RGB-D camera of the cross-robot comparison: the humanoid's (640x480, fovy 45,
           25 fps), at the head's front, tilted 27.5 deg down (its optical axis through the
           ball at its release at the protocol's moderate level); looks along -z (MuJoCo). -->
      <camera name="head_rgbd" pos="0.065 0 0.525" xyaxes="0 -1 0 0.4617486 0 0.8870108" fovy="45" resolution="640 480"/>

      <!-- Right leg: hip at y = -0.105 m so that the sole centres sit at +-0.105 m and the
           outer sole edges at +-0.155 m, the lateral support bounds of paper Fig. 6(b). -->
      <body name="right_hip_yaw_link" pos="0 -0.105 -0.03">
        <joint name="right_hip_yaw" class="hip_yaw"/>
        <inertial pos="0 0 0" mass="0.4" diaginertia="0.0005 0.0005 0.0005"/>
        <body name="right_hip_roll_link">
          <joint name="right_hip_roll" class="hip_roll"/>
          <inertial pos="0 0 0" mass="0.4" diaginertia="0.0005 0.0005 0.0005"/>
          <geom class="visual" type="box" size="0.04 0.03 0.03"/>
          <body name="right_thigh">
            <joint name="right_hip_pitch" class="hip_pitch"/>
            <inertial pos="0 0 -0.10" mass="1.6" diaginertia="0.010 0.010 0.002"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.24" size="0.035"/>
            <geom class="collision" type="capsule" fromto="0 0 -0.03 0 0 -0.21" size="0.035"/>
            <body name="right_shank" pos="0 0 -0.24">
              <joint name="right_knee" class="knee"/>
              <inertial pos="0 0 -0.10" mass="1.2" diaginertia="0.007 0.007 0.0015"/>
              <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.22" size="0.03"/>
              <geom class="collision" type="capsule" fromto="0 0 -0.03 0 0 -0.19" size="0.03"/>
              <body name="right_ankle_link" pos="0 0 -0.22">
                <joint name="right_ankle_pitch" class="ankle_pitch"/>
                <inertial pos="0 0 0" mass="0.3" diaginertia="0.0003 0.0003 0.0003"/>
                <body name="right_foot">
                  <joint name="right_ankle_roll" class="ankle_roll"/>
                  <inertial pos="0 0 -0.07" mass="1.2" diaginertia="0.0015 0.0035 0.004"/>
                  <geom class="visual" type="box" size="0.03 0.03 0.045" pos="0 0 -0.05"/>
                  <geom name="right_sole" class="foot" pos="0 0 -0.101"/>
                  <site name="right_ankle_ft" pos="0 0 0"/>
                  <site name="right_sole" pos="0 0 -0.111"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <body name="left_hip_yaw_link" pos="0 0.105 -0.03">
        <joint name="left_hip_yaw" class="hip_yaw"/>
        <inertial pos="0 0 0" mass="0.4" diaginertia="0.0005 0.0005 0.0005"/>
        <body name="left_hip_roll_link">
          <joint name="left_hip_roll" class="hip_roll"/>
          <inertial pos="0 0 0" mass="0.4" diaginertia="0.0005 0.0005 0.0005"/>
          <geom class="visual" type="box" size="0.04 0.03 0.03"/>
          <body name="left_thigh">
            <joint name="left_hip_pitch" class="hip_pitch"/>
            <inertial pos="0 0 -0.10" mass="1.6" diaginertia="0.010 0.010 0.002"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.24" size="0.035"/>
            <geom class="collision" type="capsule" fromto="0 0 -0.03 0 0 -0.21" size="0.035"/>
            <body name="left_shank" pos="0 0 -0.24">
              <joint name="left_knee" class="knee"/>
              <inertial pos="0 0 -0.10" mass="1.2" diaginertia="0.007 0.007 0.0015"/>
              <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.22" size="0.03"/>
              <geom class="collision" type="capsule" fromto="0 0 -0.03 0 0 -0.19" size="0.03"/>
              <body name="left_ankle_link" pos="0 0 -0.22">
                <joint name="left_ankle_pitch" class="ankle_pitch"/>
                <inertial pos="0 0 0" mass="0.3" diaginertia="0.0003 0.0003 0.0003"/>
                <body name="left_foot">
                  <joint name="left_ankle_roll" class="ankle_roll"/>
                  <inertial pos="0 0 -0.07" mass="1.2" diaginertia="0.0015 0.0035 0.004"/>
                  <geom class="visual" type="box" size="0.03 0.03 0.045" pos="0 0 -0.05"/>
                  <geom name="left_sole" class="foot" pos="0 0 -0.101"/>
                  <site name="left_ankle_ft" pos="0 0 0"/>
                  <site name="left_sole" pos="0 0 -0.111"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- Arms: one shoulder-pitch axis each, shoulders 0.31 m apart (Fig. 2). -->
      <body name="right_arm" pos="0 -0.155 0.40">
        <joint name="right_shoulder_pitch" class="shoulder_pitch"/>
        <inertial pos="0 0 -0.15" mass="0.8" diaginertia="0.009 0.009 0.0005"/>
        <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.33" size="0.025"/>
      </body>
      <body name="left_arm" pos="0 0.155 0.40">
        <joint name="left_shoulder_pitch" class="shoulder_pitch"/>
        <inertial pos="0 0 -0.15" mass="0.8" diaginertia="0.009 0.009 0.0005"/>
        <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.33" size="0.025"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="right_hip_yaw" joint="right_hip_yaw" class="hip_yaw"/>
    <motor name="right_hip_roll" joint="right_hip_roll" class="hip_roll"/>
    <motor name="right_hip_pitch" joint="right_hip_pitch" class="hip_pitch"/>
    <motor name="right_knee" joint="right_knee" class="knee"/>
    <motor name="right_ankle_pitch" joint="right_ankle_pitch" class="ankle_pitch"/>
    <motor name="right_ankle_roll" joint="right_ankle_roll" class="ankle_roll"/>
    <motor name="left_hip_yaw" joint="left_hip_yaw" class="hip_yaw"/>
    <motor name="left_hip_roll" joint="left_hip_roll" class="hip_roll"/>
    <motor name="left_hip_pitch" joint="left_hip_pitch" class="hip_pitch"/>
    <motor name="left_knee" joint="left_knee" class="knee"/>
    <motor name="left_ankle_pitch" joint="left_ankle_pitch" class="ankle_pitch"/>
    <motor name="left_ankle_roll" joint="left_ankle_roll" class="ankle_roll"/>
    <motor name="right_shoulder_pitch" joint="right_shoulder_pitch" class="shoulder_pitch"/>
    <motor name="left_shoulder_pitch" joint="left_shoulder_pitch" class="shoulder_pitch"/>
  </actuator>

  <sensor>
    <!-- 6-axis F/T sensors at the ankles (paper sec. 2), in the ankle site frame. -->
    <force name="right_ankle_force" site="right_ankle_ft"/>
    <torque name="right_ankle_torque" site="right_ankle_ft"/>
    <force name="left_ankle_force" site="left_ankle_ft"/>
    <torque name="left_ankle_torque" site="left_ankle_ft"/>
    <!-- Body IMU: 3-axis gyro (paper sec. 2) plus accelerometer and an attitude estimate. -->
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accel" site="imu"/>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0 0 0.5802 1 0 0 0  0 0 -0.3 0.6 -0.3 0  0 0 -0.3 0.6 -0.3 0  0 0"/>
  </keyframe>
</mujoco>
