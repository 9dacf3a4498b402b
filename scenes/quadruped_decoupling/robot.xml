<!--
  Spotmini-like quadruped of paper 000 (Table I): 45 kg, 12 hinges (per leg hip roll,
  hip pitch, knee pitch), torque actuators. The robot alone: no floor, no light.
  Every number and its source: README.md beside this file.
  Frames: world z up, robot faces +x, left legs at +y. One hinge per body. Zero joint
  angles = leg straight down; positive pitch swings a link backward; knees bend backward
  (negative knee angles). Legs in paper order: lf (1), rf (2), rh (3), lh (4).
-->
<mujoco model="quadruped_decoupling">
  <compiler angle="radian" autolimits="true"/>

  <!-- Table III: control period 1 ms; physics at the same 1 ms. -->
  <option timestep="0.001" integrator="implicitfast"/>

  <default>
    <default class="quadruped">
      <!-- Armature: reflected rotor inertia of a geared servo (rotor ~1e-4 kg m^2 through
           ~10:1), which also keeps the light lower leg (0.137 kg) stable under explicit
           foot damping at 1 kHz. Damping: gear losses, integrated implicitly. -->
      <joint type="hinge" armature="0.01" damping="0.05"/>
      <!-- Table I: maximum motor torque 230 N m (speed limit 21 rad/s: see README). -->
      <motor ctrlrange="-230 230" forcerange="-230 230"/>
      <site group="4" rgba="1 0.2 0.2 1" size="0.01"/>
      <default class="visual">
        <geom group="2" contype="0" conaffinity="0" density="0" rgba="0.85 0.75 0.2 1"/>
      </default>
      <default class="collision">
        <!-- contype 1, conaffinity 0: robot geoms touch the floor, never each other. -->
        <geom group="3" contype="1" conaffinity="0" density="0" rgba="0.2 0.6 0.2 0.3"/>
        <default class="foot">
          <!-- Table I: foot radius 0.0351 m. Rubber foot on a hard floor. -->
          <geom type="sphere" size="0.0351" friction="1.0 0.02 0.001" condim="3"
                solref="0.005 1" solimp="0.95 0.99 0.001" rgba="0.15 0.15 0.15 1"/>
        </default>
      </default>
      <default class="foot_site">
        <!-- Touch-sensor volume: the foot sphere plus 1 mm. -->
        <site type="sphere" size="0.0361"/>
      </default>
      <default class="hip_roll">
        <joint axis="1 0 0" range="-0.8 0.8"/>
      </default>
      <default class="hip_pitch">
        <joint axis="0 1 0" range="-1.2 2.2"/>
      </default>
      <default class="knee">
        <joint axis="0 1 0" range="-2.7 -0.1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- Trunk origin = trunk CoM, 0.599 m above the floor in the home pose (Table I). -->
    <body name="trunk" pos="0 0 0.599" childclass="quadruped">
      <freejoint name="root"/>
      <!-- Table I mass 45 kg minus four legs of 0.937 kg; inertia of a 0.8 x 0.2 x 0.15 m box. -->
      <inertial pos="0 0 0" mass="41.252" diaginertia="0.2149 2.2775 2.3376"/>
      <geom class="visual" type="box" size="0.4 0.1 0.075"/>
      <geom name="trunk_collision" class="collision" type="box" size="0.4 0.1 0.075"/>
      <site name="imu" pos="0 0 0"/>
      <!-- Head RGB-D camera of the cross-robot comparison: the humanoid's (640x480, fovy 45,
           25 fps), at the trunk's front, tilted 5.3 deg up (its optical axis through the
           ball at its release at the protocol's moderate level); looks along -z (MuJoCo). -->
      <camera name="head_rgbd" pos="0.405 0 0.05" xyaxes="0 -1 0 -0.0923706 0 0.9957247" fovy="45" resolution="640 480"/>
      <body name="lf_hip" pos="0.3359 0.0528 -0.0085">
        <joint name="lf_hip_roll" class="hip_roll"/>
        <!-- Table I hip 0.5 kg: a 0.06 m cylinder along the L0 offset. -->
        <inertial pos="0 0.0586 0" mass="0.5" diaginertia="0.0008 0.0006 0.0008"/>
        <geom class="visual" type="cylinder" fromto="0 0 0 0 0.1172 0" size="0.035"/>
        <body name="lf_upper_leg" pos="0 0.1172 0">
          <joint name="lf_hip_pitch" class="hip_pitch"/>
          <inertial pos="0 0 -0.18405" mass="0.3" diaginertia="0.003387 0.003387 0.00005"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.3681" size="0.025"/>
          <body name="lf_lower_leg" pos="0 0 -0.3681">
            <joint name="lf_knee" class="knee"/>
            <inertial pos="0 0 -0.17625" mass="0.137" diaginertia="0.001419 0.001419 0.00002"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.3525" size="0.018"/>
            <geom name="lf_foot" class="foot" pos="0 0 -0.3525"/>
            <site name="lf_foot" class="foot_site" pos="0 0 -0.3525"/>
          </body>
        </body>
      </body>
      <body name="rf_hip" pos="0.3359 -0.0528 -0.0085">
        <joint name="rf_hip_roll" class="hip_roll"/>
        <!-- Table I hip 0.5 kg: a 0.06 m cylinder along the L0 offset. -->
        <inertial pos="0 -0.0586 0" mass="0.5" diaginertia="0.0008 0.0006 0.0008"/>
        <geom class="visual" type="cylinder" fromto="0 0 0 0 -0.1172 0" size="0.035"/>
        <body name="rf_upper_leg" pos="0 -0.1172 0">
          <joint name="rf_hip_pitch" class="hip_pitch"/>
          <inertial pos="0 0 -0.18405" mass="0.3" diaginertia="0.003387 0.003387 0.00005"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.3681" size="0.025"/>
          <body name="rf_lower_leg" pos="0 0 -0.3681">
            <joint name="rf_knee" class="knee"/>
            <inertial pos="0 0 -0.17625" mass="0.137" diaginertia="0.001419 0.001419 0.00002"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.3525" size="0.018"/>
            <geom name="rf_foot" class="foot" pos="0 0 -0.3525"/>
            <site name="rf_foot" class="foot_site" pos="0 0 -0.3525"/>
          </body>
        </body>
      </body>
      <body name="rh_hip" pos="-0.3359 -0.0528 -0.0085">
        <joint name="rh_hip_roll" class="hip_roll"/>
        <!-- Table I hip 0.5 kg: a 0.06 m cylinder along the L0 offset. -->
        <inertial pos="0 -0.0586 0" mass="0.5" diaginertia="0.0008 0.0006 0.0008"/>
        <geom class="visual" type="cylinder" fromto="0 0 0 0 -0.1172 0" size="0.035"/>
        <body name="rh_upper_leg" pos="0 -0.1172 0">
          <joint name="rh_hip_pitch" class="hip_pitch"/>
          <inertial pos="0 0 -0.18405" mass="0.3" diaginertia="0.003387 0.003387 0.00005"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.3681" size="0.025"/>
          <body name="rh_lower_leg" pos="0 0 -0.3681">
            <joint name="rh_knee" class="knee"/>
            <inertial pos="0 0 -0.17625" mass="0.137" diaginertia="0.001419 0.001419 0.00002"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.3525" size="0.018"/>
            <geom name="rh_foot" class="foot" pos="0 0 -0.3525"/>
            <site name="rh_foot" class="foot_site" pos="0 0 -0.3525"/>
          </body>
        </body>
      </body>
      <body name="lh_hip" pos="-0.3359 0.0528 -0.0085">
        <joint name="lh_hip_roll" class="hip_roll"/>
        <!-- Table I hip 0.5 kg: a 0.06 m cylinder along the L0 offset. -->
        <inertial pos="0 0.0586 0" mass="0.5" diaginertia="0.0008 0.0006 0.0008"/>
        <geom class="visual" type="cylinder" fromto="0 0 0 0 0.1172 0" size="0.035"/>
        <body name="lh_upper_leg" pos="0 0.1172 0">
          <joint name="lh_hip_pitch" class="hip_pitch"/>
          <inertial pos="0 0 -0.18405" mass="0.3" diaginertia="0.003387 0.003387 0.00005"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.3681" size="0.025"/>
          <body name="lh_lower_leg" pos="0 0 -0.3681">
            <joint name="lh_knee" class="knee"/>
            <inertial pos="0 0 -0.17625" mass="0.137" diaginertia="0.001419 0.001419 0.00002"/>
            <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.3525" size="0.018"/>
            <geom name="lh_foot" class="foot" pos="0 0 -0.3525"/>
            <site name="lh_foot" class="foot_site" pos="0 0 -0.3525"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="lf_hip_roll" joint="lf_hip_roll" class="hip_roll"/>
    <motor name="lf_hip_pitch" joint="lf_hip_pitch" class="hip_pitch"/>
    <motor name="lf_knee" joint="lf_knee" class="knee"/>
    <motor name="rf_hip_roll" joint="rf_hip_roll" class="hip_roll"/>
    <motor name="rf_hip_pitch" joint="rf_hip_pitch" class="hip_pitch"/>
    <motor name="rf_knee" joint="rf_knee" class="knee"/>
    <motor name="rh_hip_roll" joint="rh_hip_roll" class="hip_roll"/>
    <motor name="rh_hip_pitch" joint="rh_hip_pitch" class="hip_pitch"/>
    <motor name="rh_knee" joint="rh_knee" class="knee"/>
    <motor name="lh_hip_roll" joint="lh_hip_roll" class="hip_roll"/>
    <motor name="lh_hip_pitch" joint="lh_hip_pitch" class="hip_pitch"/>
    <motor name="lh_knee" joint="lh_knee" class="knee"/>
  </actuator>

  <sensor>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <touch name="lf_foot_touch" site="lf_foot"/>
    <touch name="rf_foot_touch" site="rf_foot"/>
    <touch name="rh_foot_touch" site="rh_foot"/>
    <touch name="lh_foot_touch" site="lh_foot"/>
  </sensor>

  <keyframe>
    <!-- Balanced posture (paper Fig. 1): every foot below its hip pitch axis, CMPG over MP. -->
    <key name="home" qpos="0 0 0.599 1 0 0 0 0.000000 0.673077 -1.381956 0.000000 0.673077 -1.381956 0.000000 0.673077 -1.381956 0.000000 0.673077 -1.381956"/>
    <!-- Sec. 4.1: "CMPG is 0.03 m ahead of MP initially": every foot 0.03 m further back. -->
    <key name="trot_start" qpos="0 0 0.599 1 0 0 0 0.000000 0.725338 -1.378424 0.000000 0.725338 -1.378424 0.000000 0.725338 -1.378424 0.000000 0.725338 -1.378424"/>
  </keyframe>
</mujoco>
