<!-- Pendulum-impact scene: the COMAN-like robot, a floor, lights without shadows, a plain
     lab backdrop and a ball pendulum. The pendulum placement (pivot, rod length, azimuth),
     the ball's mass and radius are set per scenario in code (optobal.sim.scene, via MjSpec):
     no mass here, the ball's is always the scenario's (ball_mass_kg). The geometry here is
     a placeholder: rod 1.0 m, radius 0.1 m, frontal approach along +x. -->
<mujoco model="coman_pendulum">
  <include file="robot.xml"/>

  <statistic extent="4" center="0.5 0 0.5"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <!-- znear, zfar are fractions of the extent (4 m): 0.02 m .. 8 m. -->
    <map znear="0.005" zfar="2"/>
    <quality shadowsize="0"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0 0 0"/>
  </visual>

  <asset>
    <texture name="floor_tex" type="2d" builtin="checker" rgb1="0.55 0.57 0.6" rgb2="0.45 0.47 0.5" width="256" height="256"/>
    <material name="floor_mat" texture="floor_tex" texrepeat="8 8" reflectance="0"/>
    <material name="wall_mat" rgba="0.62 0.66 0.72 1" reflectance="0"/>
    <material name="ball_mat" rgba="0.9 0.35 0.08 1" reflectance="0"/>
    <material name="rod_mat" rgba="0.3 0.3 0.3 1" reflectance="0"/>
  </asset>

  <worldbody>
    <light name="ceiling_light" pos="0.5 0 3.0" dir="0 0 -1" directional="false" castshadow="false" diffuse="0.6 0.6 0.6"/>
    <geom name="floor" type="plane" size="5 5 0.1" material="floor_mat" contype="1" conaffinity="1" friction="1.0 0.02 0.002"/>
    <!-- Lab backdrop: a plain wall 3 m in front of the robot (inside the sensor's 3.5 m range)
         and side walls, visual only. -->
    <geom name="wall_front" type="box" size="0.05 3 1.5" pos="3.0 0 1.5" material="wall_mat" contype="0" conaffinity="0"/>
    <geom name="wall_left" type="box" size="3 0.05 1.5" pos="0.5 2.5 1.5" material="wall_mat" contype="0" conaffinity="0"/>
    <geom name="wall_right" type="box" size="3 0.05 1.5" pos="0.5 -2.5 1.5" material="wall_mat" contype="0" conaffinity="0"/>

    <!-- Ball pendulum: pivot on the ceiling, a light rod, the ball. At rest the ball centre is
         at the robot's CoM height and just touches the robot (placed in code). -->
    <body name="pendulum_pivot" pos="0.172 0 1.543">
      <body name="pendulum">
        <joint name="pendulum_hinge" type="hinge" axis="0 1 0" damping="0" limited="false"/>
        <geom name="pendulum_rod" type="capsule" fromto="0 0 0 0 0 -0.9" size="0.006" mass="0.05" material="rod_mat" contype="0" conaffinity="0" group="1"/>
        <geom name="ball" type="sphere" pos="0 0 -1.0" size="0.1" material="ball_mat" contype="1" conaffinity="3" condim="3" friction="0.5 0.005 0.0001" solref="0.005 1"/>
        <site name="ball_center" pos="0 0 -1.0" size="0.01"/>
      </body>
    </body>
  </worldbody>
</mujoco>
