<!-- The paper-000 quadruped on a flat floor with the humanoid scene's pendulum ball
     (1.0 m rod, 0.1 m ball). The pivot is a mocap body parked far away. The ball has no
     mass here: it is the scenario's (default: the humanoid's ball scaled to this robot,
     optobal/robots/quadruped_decoupling.py), set at load with the swing plane (and rod
     and radius when the scenario asks for others) by
     optobal/controllers/quadruped_decoupling/trot.py, which at the onset moves the pivot
     beside the trotting robot with the ball at the bottom of its swing moving at
     sqrt(2 g dh). -->
<mujoco model="quadruped_decoupling_pendulum">
  <include file="robot.xml"/>

  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true" castshadow="false"/>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.8 0.8 0.8 1"/>
    <body name="pendulum_pivot" mocap="true" pos="0 50 5">
      <body name="pendulum_ball_body">
        <joint name="pendulum_hinge" type="hinge" axis="1 0 0" damping="0"/>
        <!-- Thin massless-looking rod (visual only) and the ball, which touches the
             robot's collision geoms (contype 1) but nothing else of the robot. -->
        <geom name="pendulum_rod" type="capsule" fromto="0 0 0 0 0 -0.9" size="0.005"
              contype="0" conaffinity="0" mass="0.001" rgba="0.3 0.3 0.3 1"/>
        <geom name="ball" type="sphere" pos="0 0 -1.0" size="0.1"
              contype="0" conaffinity="1" condim="3" friction="0.3 0.005 0.0001"
              rgba="0.9 0.2 0.1 1"/>
        <site name="ball_center" pos="0 0 -1.0" size="0.01"/>
      </body>
    </body>
  </worldbody>
</mujoco>
