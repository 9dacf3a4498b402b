<!-- The paper 001 biped on a flat floor (forward walking, push). Props live in other files. -->
<mujoco model="biped_efsm_scene">
  <include file="robot.xml"/>

  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>

  <worldbody>
    <light name="sun" pos="0 0 4" dir="0 0 -1" directional="true" castshadow="false"/>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.8 0.8 0.8 1"
          contype="1" conaffinity="1" friction="1.0 0.02 0.001"/>
  </worldbody>
</mujoco>
