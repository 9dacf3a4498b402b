<!--
  DYROS-RED-like torque-controlled biped for paper 001 (Lee, Lee, Lee and Park, T-RO 2021).
  The robot alone: no floor, no light. Every number and every deviation: README.md beside
  this file. Frames: world z up, the robot faces +x, left leg at +y. One hinge per body and
  an <inertial> in every body (Pinocchio reads this file and does not derive inertia from
  geoms). 1.43 m tall, 89.6 kg, 12 DoF: per leg hip yaw, hip roll, hip pitch, knee,
  ankle pitch, ankle roll (the paper's yaw-roll-pitch-pitch-(pitch-)roll chain).
-->
<mujoco model="biped_efsm">
  <compiler angle="radian" autolimits="true"/>

  <!-- 1 kHz physics and control (the real robot ran at 2 kHz; README). -->
  <option timestep="0.001" integrator="implicitfast"/>

  <default>
    <default class="biped_efsm">
      <!-- Armature: reflected rotor inertia, ~2e-5 kg m^2 rotor x 100^2 (100:1 harmonic
           gear) = 0.2 kg m^2. Damping: gear losses, integrated implicitly. -->
      <joint type="hinge" armature="0.2" damping="1.0"/>
      <motor ctrllimited="true" forcelimited="true"/>
      <site group="4" rgba="1 0.2 0.2 1" size="0.01"/>
      <default class="visual">
        <geom group="2" contype="0" conaffinity="0" density="0" rgba="0.75 0.15 0.15 1"/>
      </default>
      <default class="collision">
        <!-- contype 1, conaffinity 0: touches the floor and props (1/1), not itself. -->
        <geom group="3" contype="1" conaffinity="0" density="0" rgba="0.2 0.6 0.2 0.3"/>
        <default class="foot">
          <!-- Sole 0.30 m x 0.15 m (paper sec. V-A), 0.03 m thick. -->
          <geom type="box" size="0.15 0.075 0.015" friction="1.0 0.02 0.001" condim="3"
                solref="0.005 1" solimp="0.95 0.99 0.001"/>
        </default>
      </default>

      <!-- Joint roles: ranges are mechanical stops of a human-like leg; torque limits are
           the peak output of a ~200 W motor through a 100:1 harmonic drive (README). -->
      <default class="hip_yaw">
        <joint axis="0 0 1" range="-0.8 0.8"/>
        <motor ctrlrange="-150 150" forcerange="-150 150"/>
      </default>
      <default class="hip_roll">
        <joint axis="1 0 0" range="-0.6 0.6"/>
        <motor ctrlrange="-300 300" forcerange="-300 300"/>
      </default>
      <default class="hip_pitch">
        <joint axis="0 1 0" range="-1.8 0.8"/>
        <motor ctrlrange="-300 300" forcerange="-300 300"/>
      </default>
      <default class="knee">
        <joint axis="0 1 0" range="0 2.4"/>
        <motor ctrlrange="-300 300" forcerange="-300 300"/>
      </default>
      <default class="ankle_pitch">
        <joint axis="0 1 0" range="-1.2 1.2"/>
        <motor ctrlrange="-250 250" forcerange="-250 250"/>
      </default>
      <default class="ankle_roll">
        <joint axis="1 0 0" range="-0.6 0.6"/>
        <motor ctrlrange="-150 150" forcerange="-150 150"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- Upper body origin at the hip-yaw mounting plane; top of the cover 0.42 m above it,
         1.43 m above the soles with straight legs. -->
    <body name="upper_body" pos="0 0 0.9635" childclass="biped_efsm">
      <freejoint name="root"/>
      <!-- Pelvis, torso, computer, batteries: 89.6 kg minus two 15.5 kg legs. -->
      <inertial pos="0 0 0.20" mass="58.6" diaginertia="2.00 1.66 1.22"/>
      <geom class="visual" type="box" size="0.12 0.17 0.06" pos="0 0 0.0"/>
      <geom class="visual" type="box" size="0.14 0.19 0.15" pos="0 0 0.22"/>
      <geom class="visual" type="box" size="0.08 0.08 0.025" pos="0 0 0.395"/>
      <geom name="upper_body_collision" class="collision" type="box" size="0.15 0.19 0.26" pos="0 0 0.16"/>
      <site name="imu" pos="0 0 0.25"/>
      <!-- Head RGB-D camera of the cross-robot comparison: the humanoid's (640x480, fovy 45,
           25 fps), at the chest's top front edge (from the head it sees the red chest, which
           the detector takes for the ball), tilted 6.3 deg down (its optical axis through the
           ball at its release at the protocol's moderate level); looks along -z (MuJoCo). -->
      <camera name="head_rgbd" pos="0.145 0 0.37" xyaxes="0 -1 0 0.1097343 0 0.9939610" fovy="45" resolution="640 480"/>

      <body name="right_hip_yaw_link" pos="0 -0.105 -0.05">
        <joint name="right_hip_yaw" class="hip_yaw"/>
        <inertial pos="0 0 -0.03" mass="2.0" diaginertia="0.006 0.006 0.004"/>
        <geom class="visual" type="cylinder" fromto="0 0 0 0 0 -0.06" size="0.05"/>
        <body name="right_hip_roll_link" pos="0 0 -0.10">
          <joint name="right_hip_roll" class="hip_roll"/>
          <inertial pos="0 0 0" mass="2.5" diaginertia="0.008 0.008 0.006"/>
          <geom class="visual" type="box" size="0.06 0.05 0.05"/>
          <body name="right_thigh">
            <joint name="right_hip_pitch" class="hip_pitch"/>
            <inertial pos="0 0 -0.15" mass="5.0" diaginertia="0.075 0.075 0.012"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.38" size="0.055"/>
            <body name="right_shank" pos="0 0 -0.38">
              <joint name="right_knee" class="knee"/>
              <inertial pos="0 0 -0.15" mass="3.5" diaginertia="0.050 0.050 0.007"/>
              <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.38" size="0.045"/>
              <body name="right_ankle_link" pos="0 0 -0.38">
                <joint name="right_ankle_pitch" class="ankle_pitch"/>
                <inertial pos="0 0 0" mass="0.8" diaginertia="0.0015 0.0015 0.0015"/>
                <body name="right_foot">
                  <joint name="right_ankle_roll" class="ankle_roll"/>
                  <inertial pos="0 0 -0.07" mass="1.7" diaginertia="0.004 0.013 0.015"/>
                  <geom class="visual" type="box" size="0.04 0.04 0.03" pos="0 0 -0.04"/>
                  <geom name="right_foot_collision" class="foot" pos="0 0 -0.085"/>
                  <site name="right_ankle_ft" pos="0 0 0"/>
                  <site name="right_sole" pos="0 0 -0.10"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <body name="left_hip_yaw_link" pos="0 0.105 -0.05">
        <joint name="left_hip_yaw" class="hip_yaw"/>
        <inertial pos="0 0 -0.03" mass="2.0" diaginertia="0.006 0.006 0.004"/>
        <geom class="visual" type="cylinder" fromto="0 0 0 0 0 -0.06" size="0.05"/>
        <body name="left_hip_roll_link" pos="0 0 -0.10">
          <joint name="left_hip_roll" class="hip_roll"/>
          <inertial pos="0 0 0" mass="2.5" diaginertia="0.008 0.008 0.006"/>
          <geom class="visual" type="box" size="0.06 0.05 0.05"/>
          <body name="left_thigh">
            <joint name="left_hip_pitch" class="hip_pitch"/>
            <inertial pos="0 0 -0.15" mass="5.0" diaginertia="0.075 0.075 0.012"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.38" size="0.055"/>
            <body name="left_shank" pos="0 0 -0.38">
              <joint name="left_knee" class="knee"/>
              <inertial pos="0 0 -0.15" mass="3.5" diaginertia="0.050 0.050 0.007"/>
              <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.38" size="0.045"/>
              <body name="left_ankle_link" pos="0 0 -0.38">
                <joint name="left_ankle_pitch" class="ankle_pitch"/>
                <inertial pos="0 0 0" mass="0.8" diaginertia="0.0015 0.0015 0.0015"/>
                <body name="left_foot">
                  <joint name="left_ankle_roll" class="ankle_roll"/>
                  <inertial pos="0 0 -0.07" mass="1.7" diaginertia="0.004 0.013 0.015"/>
                  <geom class="visual" type="box" size="0.04 0.04 0.03" pos="0 0 -0.04"/>
                  <geom name="left_foot_collision" class="foot" pos="0 0 -0.085"/>
                  <site name="left_ankle_ft" pos="0 0 0"/>
                  <site name="left_sole" pos="0 0 -0.10"/>
                </body>
              </body>
            </body>
          </body>
        </body>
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
  </actuator>

  <sensor>
    <!-- IMU in the upper body (LORD 3DM-GX3-25 on the real robot). -->
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accel" site="imu"/>
    <!-- Ankle six-axis F/T sensors (ATI Mini85), used for monitoring the CoP only. -->
    <force name="right_ankle_force" site="right_ankle_ft"/>
    <torque name="right_ankle_torque" site="right_ankle_ft"/>
    <force name="left_ankle_force" site="left_ankle_ft"/>
    <torque name="left_ankle_torque" site="left_ankle_ft"/>
  </sensor>

  <keyframe>
    <!-- Knees bent: hip pitch -0.35, knee 0.7, ankle pitch -0.35 rad; soles flat on z = 0:
         0.15 + 2 x 0.38 cos(0.35) + 0.10 = 0.9639 m (0.4 mm into the floor to settle). -->
    <key name="home"
         qpos="0 0 0.9635 1 0 0 0
               0 0 -0.35 0.7 -0.35 0
               0 0 -0.35 0.7 -0.35 0"/>
  </keyframe>
</mujoco>
