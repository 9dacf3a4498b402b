<!-- Cross-robot disturbance: a ball pendulum (DESIGN.md "The pendulum"). The ball's mass
     is not here: it is a scenario value, set when the scene is loaded, with the ball's
     radius, the rod's length and the direction the ball comes from
     (optobal/controllers/biped_efsm/world.py, via MjSpec). The geometry below is the
     default (ball from the front, radius 0.15 m, rod 1.0 m): at the bottom of its swing
     the ball centre is at the standing CoM height (0.95 m) and touches the front of the
     upper body cover (x = 0.15 m). The release angle is set in code from the drop
     height. The rod's 0.1 kg is part of the scene. -->
<mujoco model="biped_efsm_pendulum">
  <include file="robot.xml"/>

  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>

  <worldbody>
    <light name="sun" pos="0 0 4" dir="0 0 -1" directional="true" castshadow="false"/>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.8 0.8 0.8 1"
          contype="1" conaffinity="1" friction="1.0 0.02 0.001"/>
    <body name="pendulum_pivot" pos="0.30 0 1.95">
      <body name="pendulum">
        <joint name="pendulum_hinge" type="hinge" axis="0 1 0" damping="0"/>
        <geom name="pendulum_rod" type="capsule" fromto="0 0 0 0 0 -0.85" size="0.008" mass="0.1"
              contype="0" conaffinity="0" rgba="0.3 0.3 0.3 1"/>
        <geom name="ball" type="sphere" pos="0 0 -1.0" size="0.15" rgba="0.9 0.35 0.08 1"
              contype="1" conaffinity="1" condim="3" friction="0.5 0.005 0.0001" solref="0.005 1"/>
        <site name="ball_center" pos="0 0 -1.0" size="0.01"/>
      </body>
    </body>
  </worldbody>
</mujoco>
