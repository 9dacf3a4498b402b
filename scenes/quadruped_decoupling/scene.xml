<!-- The paper-000 quadruped on a flat floor. Disturbances (impulses) are applied by the
     experiment; the pendulum ball lives in scene_pendulum.xml. -->
<mujoco model="quadruped_decoupling_scene">
  <include file="robot.xml"/>

  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true" castshadow="false"/>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.8 0.8 0.8 1"/>
  </worldbody>
</mujoco>
