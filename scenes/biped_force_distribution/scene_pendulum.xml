<!-- The biped of paper 004 on a flat floor with the humanoid scene's pendulum ball
     (1.0 m rod, 0.1 m ball; DESIGN.md "The pendulum"). The pivot is a mocap body parked
     far away. No mass here: the ball's mass is always the scenario's (ball_mass_kg,
     default the humanoid's 6 kg scaled to this robot, 6 x 21.446 / 31.2 = 4.124 kg);
     the run (optobal/controllers/biped_force_distribution/world.py) writes it, the
     ball's radius, the rod length and the swing plane into the spec, and at the onset
     moves the pivot so that the ball hangs at the bottom of its swing at the robot's CoM
     height, just touching the robot (found by a ray cast against its collision geoms,
     as optobal/sim/scene.py does for the humanoid), moving toward it at sqrt(2 g dh). -->
<mujoco model="biped_force_distribution_pendulum">
  <include file="robot.xml"/>

  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true" castshadow="false"/>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.8 0.8 0.8 1"/>
    <body name="pendulum_pivot" mocap="true" pos="0 50 5">
      <body name="pendulum_ball_body">
        <joint name="pendulum_hinge" type="hinge" axis="0 -1 0" damping="0"/>
        <!-- Thin rod (visual only) and the ball, which touches the robot's collision
             geoms (contype 1) and nothing else. -->
        <geom name="pendulum_rod" type="capsule" fromto="0 0 0 0 0 -0.9" size="0.005"
              contype="0" conaffinity="0" mass="0.001" rgba="0.3 0.3 0.3 1"/>
        <geom name="ball" type="sphere" pos="0 0 -1.0" size="0.1"
              contype="0" conaffinity="1" condim="3" friction="0.5 0.005 0.0001"
              solref="0.005 1" rgba="0.9 0.35 0.08 1"/>
        <site name="ball_center" pos="0 0 -1.0" size="0.01"/>
      </body>
    </body>
  </worldbody>
</mujoco>
