<!-- Paper 001 Experiment #2: a heavy obstacle on the floor in front of the right foot.
     Its near face is 0.13 m in front of the right toe (x = 0.15 + 0.13 = 0.28 m), it is
     0.10 m tall (twice the 0.05 m swing height) and spans only the right foot's line.
     "Heavy" is modelled as fixed to the world (it never moves). -->
<mujoco model="biped_efsm_obstacle">
  <include file="robot.xml"/>

  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>

  <worldbody>
    <light name="sun" pos="0 0 4" dir="0 0 -1" directional="true" castshadow="false"/>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.8 0.8 0.8 1"
          contype="1" conaffinity="1" friction="1.0 0.02 0.001"/>
    <geom name="obstacle" type="box" size="0.10 0.085 0.05" pos="0.38 -0.115 0.05"
          rgba="0.3 0.3 0.35 1" contype="1" conaffinity="1" friction="0.05 0.02 0.001" priority="1"/>
  </worldbody>
</mujoco>
