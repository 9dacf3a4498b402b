<!-- The 18-DoF quadruped of Khorram & Moosavian 2015 (paper 002), Table 1.
     Sources of every number: README.md beside this file. Generated once by hand-run
     script and then kept as the source; legs in paper order LF, LH, RH, RF.
     Joint chain per leg: hip roll (x) -> hip pitch (y) -> knee pitch (y), one hinge
     per body (roll first: see kinematics.py); zero angles = leg straight down; knee bends with negative angles. -->
<mujoco model="quadruped_zmp3d">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="implicitfast"/>

  <default>
    <default class="quadruped">
      <joint armature="0.01" damping="0.1"/>
      <position kp="3000" dampratio="1" forcerange="-80 80"/>
      <default class="visual">
        <geom group="2" contype="0" conaffinity="0" density="0" rgba="0.6 0.6 0.65 1"/>
      </default>
      <default class="collision">
        <!-- touches the terrain only (terrain: conaffinity 1), never the robot itself -->
        <geom group="3" contype="1" conaffinity="0" density="0"/>
        <default class="foot">
          <geom type="sphere" size="0.02" friction="1.2 0.02 0.001" condim="3"
                priority="1" solref="0.01 1" rgba="0.2 0.2 0.2 1"/>
        </default>
      </default>
      <default class="hip_pitch">
        <joint axis="0 1 0" range="-1.5 2.6"/>
        <position ctrlrange="-1.5 2.6"/>
      </default>
      <default class="hip_roll">
        <joint axis="1 0 0" range="-0.8 0.8"/>
        <position ctrlrange="-0.8 0.8"/>
      </default>
      <default class="knee">
        <joint axis="0 1 0" range="-2.3 0"/>
        <position ctrlrange="-2.3 0"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" pos="0 0 0.7" childclass="quadruped">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="10" diaginertia="0.09375 0.55208 0.60833"/>
      <geom class="visual" type="box" size="0.4 0.15 0.075" rgba="0.2 0.4 0.8 1"/>
      <geom class="collision" type="box" size="0.4 0.15 0.075"/>
      <site name="base_imu" pos="0 0 0" size="0.01"/>
      <!-- Head RGB-D camera of the cross-robot comparison: the humanoid's (640x480, fovy 45,
           25 fps), at the trunk's front, tilted 5.3 deg up (its optical axis through the
           ball at its release at the protocol's moderate level); looks along -z (MuJoCo). -->
      <camera name="head_rgbd" pos="0.405 0 0.05" xyaxes="0 -1 0 -0.0923706 0 0.9957247" fovy="45" resolution="640 480"/>
      <body name="lf_hip" pos="0.4 0.15 0">
        <inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/>
        <joint name="lf_hip_roll" class="hip_roll"/>
        <body name="lf_thigh">
          <inertial pos="0 0 -0.2" mass="0.1" diaginertia="1.3383e-3 1.3383e-3 2e-5"/>
          <joint name="lf_hip_pitch" class="hip_pitch"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.4" size="0.02"/>
          <geom class="collision" type="capsule" fromto="0 0 0 0 0 -0.4" size="0.02"/>
          <body name="lf_shank" pos="0 0 -0.4">
            <inertial pos="0 0 -0.3" mass="0.1" diaginertia="3.0e-3 3.0e-3 2e-5"/>
            <joint name="lf_knee" class="knee"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.6" size="0.015"/>
            <geom class="collision" type="capsule" fromto="0 0 -0.05 0 0 -0.55" size="0.015"/>
            <geom name="lf_foot" class="foot" pos="0 0 -0.6"/>
            <site name="lf_foot" pos="0 0 -0.6" size="0.01"/>
          </body>
        </body>
      </body>
      <body name="lh_hip" pos="-0.4 0.15 0">
        <inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/>
        <joint name="lh_hip_roll" class="hip_roll"/>
        <body name="lh_thigh">
          <inertial pos="0 0 -0.2" mass="0.1" diaginertia="1.3383e-3 1.3383e-3 2e-5"/>
          <joint name="lh_hip_pitch" class="hip_pitch"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.4" size="0.02"/>
          <geom class="collision" type="capsule" fromto="0 0 0 0 0 -0.4" size="0.02"/>
          <body name="lh_shank" pos="0 0 -0.4">
            <inertial pos="0 0 -0.3" mass="0.1" diaginertia="3.0e-3 3.0e-3 2e-5"/>
            <joint name="lh_knee" class="knee"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.6" size="0.015"/>
            <geom class="collision" type="capsule" fromto="0 0 -0.05 0 0 -0.55" size="0.015"/>
            <geom name="lh_foot" class="foot" pos="0 0 -0.6"/>
            <site name="lh_foot" pos="0 0 -0.6" size="0.01"/>
          </body>
        </body>
      </body>
      <body name="rh_hip" pos="-0.4 -0.15 0">
        <inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/>
        <joint name="rh_hip_roll" class="hip_roll"/>
        <body name="rh_thigh">
          <inertial pos="0 0 -0.2" mass="0.1" diaginertia="1.3383e-3 1.3383e-3 2e-5"/>
          <joint name="rh_hip_pitch" class="hip_pitch"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.4" size="0.02"/>
          <geom class="collision" type="capsule" fromto="0 0 0 0 0 -0.4" size="0.02"/>
          <body name="rh_shank" pos="0 0 -0.4">
            <inertial pos="0 0 -0.3" mass="0.1" diaginertia="3.0e-3 3.0e-3 2e-5"/>
            <joint name="rh_knee" class="knee"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.6" size="0.015"/>
            <geom class="collision" type="capsule" fromto="0 0 -0.05 0 0 -0.55" size="0.015"/>
            <geom name="rh_foot" class="foot" pos="0 0 -0.6"/>
            <site name="rh_foot" pos="0 0 -0.6" size="0.01"/>
          </body>
        </body>
      </body>
      <body name="rf_hip" pos="0.4 -0.15 0">
        <inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/>
        <joint name="rf_hip_roll" class="hip_roll"/>
        <body name="rf_thigh">
          <inertial pos="0 0 -0.2" mass="0.1" diaginertia="1.3383e-3 1.3383e-3 2e-5"/>
          <joint name="rf_hip_pitch" class="hip_pitch"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.4" size="0.02"/>
          <geom class="collision" type="capsule" fromto="0 0 0 0 0 -0.4" size="0.02"/>
          <body name="rf_shank" pos="0 0 -0.4">
            <inertial pos="0 0 -0.3" mass="0.1" diaginertia="3.0e-3 3.0e-3 2e-5"/>
            <joint name="rf_knee" class="knee"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.6" size="0.015"/>
            <geom class="collision" type="capsule" fromto="0 0 -0.05 0 0 -0.55" size="0.015"/>
            <geom name="rf_foot" class="foot" pos="0 0 -0.6"/>
            <site name="rf_foot" pos="0 0 -0.6" size="0.01"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="lf_hip_pitch" joint="lf_hip_pitch" class="hip_pitch"/>
    <position name="lf_hip_roll" joint="lf_hip_roll" class="hip_roll"/>
    <position name="lf_knee" joint="lf_knee" class="knee"/>
    <position name="lh_hip_pitch" joint="lh_hip_pitch" class="hip_pitch"/>
    <position name="lh_hip_roll" joint="lh_hip_roll" class="hip_roll"/>
    <position name="lh_knee" joint="lh_knee" class="knee"/>
    <position name="rh_hip_pitch" joint="rh_hip_pitch" class="hip_pitch"/>
    <position name="rh_hip_roll" joint="rh_hip_roll" class="hip_roll"/>
    <position name="rh_knee" joint="rh_knee" class="knee"/>
    <position name="rf_hip_pitch" joint="rf_hip_pitch" class="hip_pitch"/>
    <position name="rf_hip_roll" joint="rf_hip_roll" class="hip_roll"/>
    <position name="rf_knee" joint="rf_knee" class="knee"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 0 0.7 1 0 0 0 0 1.06745752 -1.69108621 0 1.06745752 -1.69108621 0 1.06745752 -1.69108621 0 1.06745752 -1.69108621"
         ctrl="1.06745752 0 -1.69108621 1.06745752 0 -1.69108621 1.06745752 0 -1.69108621 1.06745752 0 -1.69108621"/>
  </keyframe>
</mujoco>
