<!-- Paper-002 quadruped on flat ground. -->
<mujoco model="quadruped_zmp3d flat">
  <include file="robot.xml"/>
  <statistic center="0.5 0 0.5" extent="2.5"/>
  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.3 0.35 0.4" rgb2="0.2 0.25 0.3"
             width="300" height="300"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="grid" contype="1"
          conaffinity="1" friction="1.2 0.02 0.001"/>
  </worldbody>
</mujoco>
