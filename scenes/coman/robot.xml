<!-- COMAN-like compliant humanoid written for optobal (no public MJCF of COMAN exists).
     Robot alone: no floor, light or props (those live in scene_*.xml).
     Every number and its source: README.md beside this file.
     Conventions: z up, the robot faces +x, soles at z = 0 in the zero pose.
     Pitch joints rotate about +y: a positive knee angle is flexion, a negative hip
     pitch brings the thigh forward. Each leg joint is a series-elastic actuator: link hinge q,
     rotor hinge "<joint>_motor" (armature = reflected rotor inertia J, damping D) and a
     fixed tendon "<joint>_spring" of length theta - q with stiffness K (paper 003 eq. 1-2). -->
<mujoco model="coman">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="implicitfast"/>

  <default>
    <default class="coman">
      <joint type="hinge" damping="0.0" armature="0.0" limited="true"/>
      <default class="visual">
        <geom group="2" contype="0" conaffinity="0"/>
      </default>
      <default class="collision">
        <geom group="3" density="0" contype="2" conaffinity="1" rgba="0.9 0.2 0.2 0.3"/>
        <default class="foot">
          <geom friction="1.0 0.02 0.002" solref="0.005 1" condim="3"/>
        </default>
      </default>
      <!-- SEA link joints: the spring is the only coupling to the rotor; small link friction. -->
      <default class="sea_link">
        <joint damping="0.1" armature="0.01"/>
        <default class="hip_pitch"><joint axis="0 1 0" range="-1.9 0.8"/></default>
        <default class="hip_roll"><joint axis="1 0 0"/></default>
        <default class="hip_yaw"><joint axis="0 0 1" range="-0.8 0.8"/></default>
        <default class="knee"><joint axis="0 1 0" range="-0.05 2.2"/></default>
        <default class="ankle_pitch"><joint axis="0 1 0" range="-1.2 0.9"/></default>
        <default class="ankle_roll"><joint axis="1 0 0"/></default>
      </default>
      <!-- Rotor hinges: reflected motor inertia J = 0.1387 kg m^2 (COMAN SEA), viscous damping D. -->
      <default class="rotor">
        <joint limited="false" armature="0.1387" damping="1.0"/>
        <default class="rotor_x"><joint axis="1 0 0"/></default>
        <default class="rotor_y"><joint axis="0 1 0"/></default>
        <default class="rotor_z"><joint axis="0 0 1"/></default>
      </default>
      <!-- Stiff position-servo joints (waist, arms). -->
      <default class="servo_joint">
        <joint armature="0.05" damping="0.5"/>
        <default class="waist_pitch"><joint axis="0 1 0" range="-0.5 1.4"/></default>
        <default class="waist_roll"><joint axis="1 0 0" range="-0.5 0.5"/></default>
        <default class="waist_yaw"><joint axis="0 0 1" range="-1.4 1.4"/></default>
        <default class="shoulder_pitch"><joint axis="0 1 0" range="-3.4 1.6"/></default>
        <default class="shoulder_roll"><joint axis="1 0 0"/></default>
        <default class="shoulder_yaw"><joint axis="0 0 1" range="-1.6 1.6"/></default>
        <default class="elbow"><joint axis="0 1 0" range="-2.4 0.0"/></default>
        <default class="wrist_yaw"><joint axis="0 0 1" range="-1.6 1.6"/></default>
      </default>
    </default>
    <!-- Actuators: SEA motor torque limits (sagittal / lateral drives) and servo gains. -->
    <default class="sea_sag"><motor ctrlrange="-55 55" forcerange="-55 55"/></default>
    <default class="sea_lat"><motor ctrlrange="-40 40" forcerange="-40 40"/></default>
    <default class="waist"><position kp="800" dampratio="1.0" forcerange="-40 40" inheritrange="1"/></default>
    <default class="arm"><position kp="200" dampratio="1.0" forcerange="-20 20" inheritrange="1"/></default>
    <default class="spring_sag"><tendon stiffness="395" springlength="0 0"/></default>
    <default class="spring_lat"><tendon stiffness="1000" springlength="0 0"/></default>
  </default>

  <worldbody>
    <body name="pelvis" pos="0 0 0.517" childclass="coman">
      <inertial pos="0 0 0.04" quat="1 0 0 0" mass="2.9752" diaginertia="0.01557 0.0084297 0.016859"/>
      <freejoint name="floating_base"/>
      <geom class="visual" type="box" size="0.07 0.11 0.06" pos="0 0 0.04" rgba="0.85 0.85 0.87 1"/>
      <geom name="pelvis_collision" class="collision" type="box" size="0.07 0.11 0.06" pos="0 0 0.04"/>
      <site name="imu" pos="0 0 0.04" size="0.01"/>

      <!-- r leg: hip pitch, hip roll, hip yaw, knee, ankle pitch, ankle roll (all SEA) -->
      <body pos="0 -0.0726 0" name="r_hip_pitch_rotor" childclass="rotor"><inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/><joint name="r_hip_pitch_motor" class="rotor_y"/></body>
      <body name="r_hip_pitch_link" pos="0 -0.0726 0">
        <inertial pos="0 0 0" quat="0.525322 0.850904 0 0" mass="0.7934" diaginertia="0.000481 0.000481 0.00048596"/>
        <joint name="r_hip_pitch" class="hip_pitch"/>
        <geom class="visual" type="cylinder" size="0.035 0.03" euler="90 0 0" rgba="0.25 0.25 0.28 1"/>
        <body name="r_hip_roll_rotor" childclass="rotor"><inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/><joint name="r_hip_roll_motor" class="rotor_x"/></body>
        <body name="r_hip_roll_link">
          <inertial pos="0 0 -0.03" quat="0.525322 0 0.850904 0" mass="0.7934" diaginertia="0.000481 0.000481 0.00048596"/>
          <joint name="r_hip_roll" class="hip_roll" range="-0.6 0.45"/>
          <geom class="visual" type="cylinder" size="0.035 0.03" pos="0 0 -0.03" euler="0 90 0" rgba="0.25 0.25 0.28 1"/>
          <body name="r_hip_yaw_rotor" childclass="rotor"><inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/><joint name="r_hip_yaw_motor" class="rotor_z"/></body>
          <body name="r_thigh">
            <inertial pos="0 0 -0.115" quat="1 0 0 0" mass="2.1818" diaginertia="0.0093003 0.0093003 0.0020828"/>
            <joint name="r_hip_yaw" class="hip_yaw"/>
            <geom class="visual" type="capsule" fromto="0 0 -0.04 0 0 -0.19" size="0.045" rgba="0.85 0.85 0.87 1"/>
            <geom class="collision" type="capsule" fromto="0 0 -0.04 0 0 -0.19" size="0.045"/>
            <body pos="0 0 -0.226" name="r_knee_rotor" childclass="rotor"><inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/><joint name="r_knee_motor" class="rotor_y"/></body>
            <body name="r_shank" pos="0 0 -0.226">
              <inertial pos="0 0 -0.1" quat="1 0 0 0" mass="1.5868" diaginertia="0.0056807 0.0056807 0.0011994"/>
              <joint name="r_knee" class="knee"/>
              <geom class="visual" type="capsule" fromto="0 0 -0.03 0 0 -0.17" size="0.04" rgba="0.85 0.85 0.87 1"/>
              <geom class="collision" type="capsule" fromto="0 0 -0.03 0 0 -0.17" size="0.04"/>
              <body pos="0 0 -0.201" name="r_ankle_pitch_rotor" childclass="rotor"><inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/><joint name="r_ankle_pitch_motor" class="rotor_y"/></body>
              <body name="r_ankle_link" pos="0 0 -0.201">
                <inertial pos="0 0 0" quat="0.525322 0.850904 0 0" mass="0.2975" diaginertia="0.00010846 0.00010846 9.2969e-05"/>
                <joint name="r_ankle_pitch" class="ankle_pitch"/>
                <geom class="visual" type="cylinder" size="0.025 0.025" euler="90 0 0" rgba="0.25 0.25 0.28 1"/>
                <body name="r_ankle_roll_rotor" childclass="rotor"><inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/><joint name="r_ankle_roll_motor" class="rotor_x"/></body>
                <body name="r_foot">
                  <inertial pos="0.03 0 -0.07" quat="1 0 0 0" mass="0.7140" diaginertia="0.0006902 0.0024752 0.002975"/>
                  <joint name="r_ankle_roll" class="ankle_roll" range="-0.45 0.45"/>
                  <geom class="visual" type="box" size="0.1 0.05 0.02" pos="0.03 0 -0.07" rgba="0.25 0.25 0.28 1"/>
                  <geom name="r_sole" class="foot" type="box" size="0.1 0.05 0.02" pos="0.03 0 -0.07"/>
                  <site name="r_ankle_ft" pos="0 0 0" size="0.01"/>
                  <site name="r_sole_center" pos="0.03 0 -0.09" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- l leg: hip pitch, hip roll, hip yaw, knee, ankle pitch, ankle roll (all SEA) -->
      <body pos="0 0.0726 0" name="l_hip_pitch_rotor" childclass="rotor"><inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/><joint name="l_hip_pitch_motor" class="rotor_y"/></body>
      <body name="l_hip_pitch_link" pos="0 0.0726 0">
        <inertial pos="0 0 0" quat="0.525322 0.850904 0 0" mass="0.7934" diaginertia="0.000481 0.000481 0.00048596"/>
        <joint name="l_hip_pitch" class="hip_pitch"/>
        <geom class="visual" type="cylinder" size="0.035 0.03" euler="90 0 0" rgba="0.25 0.25 0.28 1"/>
        <body name="l_hip_roll_rotor" childclass="rotor"><inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/><joint name="l_hip_roll_motor" class="rotor_x"/></body>
        <body name="l_hip_roll_link">
          <inertial pos="0 0 -0.03" quat="0.525322 0 0.850904 0" mass="0.7934" diaginertia="0.000481 0.000481 0.00048596"/>
          <joint name="l_hip_roll" class="hip_roll" range="-0.45 0.6"/>
          <geom class="visual" type="cylinder" size="0.035 0.03" pos="0 0 -0.03" euler="0 90 0" rgba="0.25 0.25 0.28 1"/>
          <body name="l_hip_yaw_rotor" childclass="rotor"><inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/><joint name="l_hip_yaw_motor" class="rotor_z"/></body>
          <body name="l_thigh">
            <inertial pos="0 0 -0.115" quat="1 0 0 0" mass="2.1818" diaginertia="0.0093003 0.0093003 0.0020828"/>
            <joint name="l_hip_yaw" class="hip_yaw"/>
            <geom class="visual" type="capsule" fromto="0 0 -0.04 0 0 -0.19" size="0.045" rgba="0.85 0.85 0.87 1"/>
            <geom class="collision" type="capsule" fromto="0 0 -0.04 0 0 -0.19" size="0.045"/>
            <body pos="0 0 -0.226" name="l_knee_rotor" childclass="rotor"><inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/><joint name="l_knee_motor" class="rotor_y"/></body>
            <body name="l_shank" pos="0 0 -0.226">
              <inertial pos="0 0 -0.1" quat="1 0 0 0" mass="1.5868" diaginertia="0.0056807 0.0056807 0.0011994"/>
              <joint name="l_knee" class="knee"/>
              <geom class="visual" type="capsule" fromto="0 0 -0.03 0 0 -0.17" size="0.04" rgba="0.85 0.85 0.87 1"/>
              <geom class="collision" type="capsule" fromto="0 0 -0.03 0 0 -0.17" size="0.04"/>
              <body pos="0 0 -0.201" name="l_ankle_pitch_rotor" childclass="rotor"><inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/><joint name="l_ankle_pitch_motor" class="rotor_y"/></body>
              <body name="l_ankle_link" pos="0 0 -0.201">
                <inertial pos="0 0 0" quat="0.525322 0.850904 0 0" mass="0.2975" diaginertia="0.00010846 0.00010846 9.2969e-05"/>
                <joint name="l_ankle_pitch" class="ankle_pitch"/>
                <geom class="visual" type="cylinder" size="0.025 0.025" euler="90 0 0" rgba="0.25 0.25 0.28 1"/>
                <body name="l_ankle_roll_rotor" childclass="rotor"><inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/><joint name="l_ankle_roll_motor" class="rotor_x"/></body>
                <body name="l_foot">
                  <inertial pos="0.03 0 -0.07" quat="1 0 0 0" mass="0.7140" diaginertia="0.0006902 0.0024752 0.002975"/>
                  <joint name="l_ankle_roll" class="ankle_roll" range="-0.45 0.45"/>
                  <geom class="visual" type="box" size="0.1 0.05 0.02" pos="0.03 0 -0.07" rgba="0.25 0.25 0.28 1"/>
                  <geom name="l_sole" class="foot" type="box" size="0.1 0.05 0.02" pos="0.03 0 -0.07"/>
                  <site name="l_ankle_ft" pos="0 0 0" size="0.01"/>
                  <site name="l_sole_center" pos="0.03 0 -0.09" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <!-- waist: pitch, roll, yaw (position servos) -->
      <body name="waist_pitch_link" pos="0 0 0.10">
        <inertial pos="0 0 0" quat="0.525322 0.850904 0 0" mass="0.4959" diaginertia="0.00061161 0.00061161 0.00039672"/>
        <joint name="waist_pitch" class="waist_pitch"/>
        <geom class="visual" type="cylinder" size="0.04 0.05" euler="90 0 0" rgba="0.25 0.25 0.28 1"/>
        <body name="waist_roll_link">
          <inertial pos="0 0 0" quat="0.525322 0 0.850904 0" mass="0.4959" diaginertia="0.00046284 0.00046284 0.00039672"/>
          <joint name="waist_roll" class="waist_roll"/>
          <geom class="visual" type="cylinder" size="0.04 0.04" euler="0 90 0" rgba="0.25 0.25 0.28 1"/>
          <body name="torso">
            <inertial pos="0 0 0.13" quat="1 0 0 0" mass="5.4149" diaginertia="0.047832 0.033618 0.029466"/>
            <joint name="waist_yaw" class="waist_yaw"/>
            <geom class="visual" type="box" size="0.065 0.11 0.12" pos="0 0 0.13" rgba="0.85 0.85 0.87 1"/>
            <geom name="torso_collision" class="collision" type="box" size="0.065 0.11 0.12" pos="0 0 0.13"/>
            <site name="chest" pos="0.065 0 0.13" size="0.01"/>
            <body name="head" pos="0 0 0.283">
              <inertial pos="0 0 0" quat="1 0 0 0" mass="0.6149" diaginertia="0.0011529 0.00092747 0.0012503"/>
              <geom class="visual" type="box" size="0.05 0.06 0.045" rgba="0.2 0.2 0.22 1"/>
              <geom name="head_collision" class="collision" type="box" size="0.05 0.06 0.045"/>
              <site name="head_top" pos="0 0 0.045" size="0.005"/>
              <!-- ASUS Xtion PRO Live: 640x480, 58 x 45 deg, tilted 30 deg down; looks along -z (MuJoCo). -->
              <camera name="head_rgbd" pos="0.055 0 0" xyaxes="0 -1 0 0.5 0 0.8660254" fovy="45" resolution="640 480"/>
            </body>

          <!-- r arm: shoulder pitch, shoulder roll, shoulder yaw, elbow, wrist yaw (position servos) -->
          <body name="r_shoulder_pitch_link" pos="0 -0.17 0.227">
            <inertial pos="0 0 0" quat="1 0 0 0" mass="0.5950" diaginertia="0.0003808 0.0003808 0.0003808"/>
            <joint name="r_shoulder_pitch" class="shoulder_pitch"/>
            <geom class="visual" type="sphere" size="0.04" rgba="0.25 0.25 0.28 1"/>
            <body name="r_shoulder_roll_link">
              <inertial pos="0 0 -0.03" quat="1 0 0 0" mass="0.5950" diaginertia="0.00031237 0.00031237 0.00026775"/>
              <joint name="r_shoulder_roll" class="shoulder_roll" range="-3.1 0.3"/>
              <geom class="visual" type="cylinder" size="0.03 0.03" pos="0 0 -0.03" rgba="0.25 0.25 0.28 1"/>
              <body name="r_upper_arm">
                <inertial pos="0 0 -0.1" quat="1 0 0 0" mass="1.8050" diaginertia="0.0048206 0.0048206 0.0010437"/>
                <joint name="r_shoulder_yaw" class="shoulder_yaw"/>
                <geom class="visual" type="capsule" fromto="0 0 -0.04 0 0 -0.16" size="0.035" rgba="0.85 0.85 0.87 1"/>
                <body name="r_forearm" pos="0 0 -0.18">
                  <inertial pos="0 0 -0.085" quat="1 0 0 0" mass="0.9917" diaginertia="0.0026498 0.0026498 0.00042526"/>
                  <joint name="r_elbow" class="elbow"/>
                  <geom class="visual" type="capsule" fromto="0 0 -0.02 0 0 -0.15" size="0.03" rgba="0.85 0.85 0.87 1"/>
                  <body name="r_hand" pos="0 0 -0.16">
                    <inertial pos="0 0 -0.04" quat="1 0 0 0" mass="0.2479" diaginertia="0.00023344 0.00016527 0.00013428"/>
                    <joint name="r_wrist_yaw" class="wrist_yaw"/>
                    <geom class="visual" type="box" size="0.02 0.035 0.04" pos="0 0 -0.04" rgba="0.25 0.25 0.28 1"/>
                  </body>
                </body>
              </body>
            </body>
          </body>

          <!-- l arm: shoulder pitch, shoulder roll, shoulder yaw, elbow, wrist yaw (position servos) -->
          <body name="l_shoulder_pitch_link" pos="0 0.17 0.227">
            <inertial pos="0 0 0" quat="1 0 0 0" mass="0.5950" diaginertia="0.0003808 0.0003808 0.0003808"/>
            <joint name="l_shoulder_pitch" class="shoulder_pitch"/>
            <geom class="visual" type="sphere" size="0.04" rgba="0.25 0.25 0.28 1"/>
            <body name="l_shoulder_roll_link">
              <inertial pos="0 0 -0.03" quat="1 0 0 0" mass="0.5950" diaginertia="0.00031237 0.00031237 0.00026775"/>
              <joint name="l_shoulder_roll" class="shoulder_roll" range="-0.3 3.1"/>
              <geom class="visual" type="cylinder" size="0.03 0.03" pos="0 0 -0.03" rgba="0.25 0.25 0.28 1"/>
              <body name="l_upper_arm">
                <inertial pos="0 0 -0.1" quat="1 0 0 0" mass="1.8050" diaginertia="0.0048206 0.0048206 0.0010437"/>
                <joint name="l_shoulder_yaw" class="shoulder_yaw"/>
                <geom class="visual" type="capsule" fromto="0 0 -0.04 0 0 -0.16" size="0.035" rgba="0.85 0.85 0.87 1"/>
                <body name="l_forearm" pos="0 0 -0.18">
                  <inertial pos="0 0 -0.085" quat="1 0 0 0" mass="0.9917" diaginertia="0.0026498 0.0026498 0.00042526"/>
                  <joint name="l_elbow" class="elbow"/>
                  <geom class="visual" type="capsule" fromto="0 0 -0.02 0 0 -0.15" size="0.03" rgba="0.85 0.85 0.87 1"/>
                  <body name="l_hand" pos="0 0 -0.16">
                    <inertial pos="0 0 -0.04" quat="1 0 0 0" mass="0.2479" diaginertia="0.00023344 0.00016527 0.00013428"/>
                    <joint name="l_wrist_yaw" class="wrist_yaw"/>
                    <geom class="visual" type="box" size="0.02 0.035 0.04" pos="0 0 -0.04" rgba="0.25 0.25 0.28 1"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <fixed name="r_hip_pitch_spring" class="spring_sag"><joint joint="r_hip_pitch_motor" coef="1"/><joint joint="r_hip_pitch" coef="-1"/></fixed>
    <fixed name="r_hip_roll_spring" class="spring_lat"><joint joint="r_hip_roll_motor" coef="1"/><joint joint="r_hip_roll" coef="-1"/></fixed>
    <fixed name="r_hip_yaw_spring" class="spring_lat"><joint joint="r_hip_yaw_motor" coef="1"/><joint joint="r_hip_yaw" coef="-1"/></fixed>
    <fixed name="r_knee_spring" class="spring_sag"><joint joint="r_knee_motor" coef="1"/><joint joint="r_knee" coef="-1"/></fixed>
    <fixed name="r_ankle_pitch_spring" class="spring_sag"><joint joint="r_ankle_pitch_motor" coef="1"/><joint joint="r_ankle_pitch" coef="-1"/></fixed>
    <fixed name="r_ankle_roll_spring" class="spring_lat"><joint joint="r_ankle_roll_motor" coef="1"/><joint joint="r_ankle_roll" coef="-1"/></fixed>
    <fixed name="l_hip_pitch_spring" class="spring_sag"><joint joint="l_hip_pitch_motor" coef="1"/><joint joint="l_hip_pitch" coef="-1"/></fixed>
    <fixed name="l_hip_roll_spring" class="spring_lat"><joint joint="l_hip_roll_motor" coef="1"/><joint joint="l_hip_roll" coef="-1"/></fixed>
    <fixed name="l_hip_yaw_spring" class="spring_lat"><joint joint="l_hip_yaw_motor" coef="1"/><joint joint="l_hip_yaw" coef="-1"/></fixed>
    <fixed name="l_knee_spring" class="spring_sag"><joint joint="l_knee_motor" coef="1"/><joint joint="l_knee" coef="-1"/></fixed>
    <fixed name="l_ankle_pitch_spring" class="spring_sag"><joint joint="l_ankle_pitch_motor" coef="1"/><joint joint="l_ankle_pitch" coef="-1"/></fixed>
    <fixed name="l_ankle_roll_spring" class="spring_lat"><joint joint="l_ankle_roll_motor" coef="1"/><joint joint="l_ankle_roll" coef="-1"/></fixed>
  </tendon>

  <actuator>
    <motor name="r_hip_pitch" joint="r_hip_pitch_motor" class="sea_sag"/>
    <motor name="r_hip_roll" joint="r_hip_roll_motor" class="sea_lat"/>
    <motor name="r_hip_yaw" joint="r_hip_yaw_motor" class="sea_lat"/>
    <motor name="r_knee" joint="r_knee_motor" class="sea_sag"/>
    <motor name="r_ankle_pitch" joint="r_ankle_pitch_motor" class="sea_sag"/>
    <motor name="r_ankle_roll" joint="r_ankle_roll_motor" class="sea_lat"/>
    <motor name="l_hip_pitch" joint="l_hip_pitch_motor" class="sea_sag"/>
    <motor name="l_hip_roll" joint="l_hip_roll_motor" class="sea_lat"/>
    <motor name="l_hip_yaw" joint="l_hip_yaw_motor" class="sea_lat"/>
    <motor name="l_knee" joint="l_knee_motor" class="sea_sag"/>
    <motor name="l_ankle_pitch" joint="l_ankle_pitch_motor" class="sea_sag"/>
    <motor name="l_ankle_roll" joint="l_ankle_roll_motor" class="sea_lat"/>
    <position name="waist_pitch" joint="waist_pitch" class="waist"/>
    <position name="waist_roll" joint="waist_roll" class="waist"/>
    <position name="waist_yaw" joint="waist_yaw" class="waist"/>
    <position name="r_shoulder_pitch" joint="r_shoulder_pitch" class="arm"/>
    <position name="r_shoulder_roll" joint="r_shoulder_roll" class="arm"/>
    <position name="r_shoulder_yaw" joint="r_shoulder_yaw" class="arm"/>
    <position name="r_elbow" joint="r_elbow" class="arm"/>
    <position name="r_wrist_yaw" joint="r_wrist_yaw" class="arm"/>
    <position name="l_shoulder_pitch" joint="l_shoulder_pitch" class="arm"/>
    <position name="l_shoulder_roll" joint="l_shoulder_roll" class="arm"/>
    <position name="l_shoulder_yaw" joint="l_shoulder_yaw" class="arm"/>
    <position name="l_elbow" joint="l_elbow" class="arm"/>
    <position name="l_wrist_yaw" joint="l_wrist_yaw" class="arm"/>
  </actuator>

  <sensor>
    <force name="r_ankle_force" site="r_ankle_ft"/>
    <torque name="r_ankle_torque" site="r_ankle_ft"/>
    <force name="l_ankle_force" site="l_ankle_ft"/>
    <torque name="l_ankle_torque" site="l_ankle_ft"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accel" site="imu"/>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
  </sensor>

  <!-- Stances (optobal.robots.coman.STANCE_KEYS; docs/balance.md "Stances"). Rotors equal
       their links (springs unloaded); World.reset preloads them. Ankles at x = 0, soles on z = 0.
       centred: double support, knees bent 0.3 rad, torso upright, CoM above the centre of
       the support polygon (3 cm in front of the ankles): the blind strategy of paper 003
       sec. III-B (CoP equidistant from the polygon's edges).
       zero: every joint 0 (paper 003 sec. V-A, "a fixed pose about the zero position"):
       legs straight, CoM 1.4 mm ahead of the ankle axis, 0.07 m ahead of the heel. -->
  <keyframe>
    <key name="centred" qpos="0.026955 0 0.51136 1 0 0 0  -0.077267 -0.077267 0 0 0 0 0.3 0.3 -0.222733 -0.222733 0 0  -0.077267 -0.077267 0 0 0 0 0.3 0.3 -0.222733 -0.222733 0 0  0 0 0  0 0 0 -0.3 0  0 0 0 -0.3 0"/>
    <key name="zero" qpos="0 0 0.517 1 0 0 0  0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
