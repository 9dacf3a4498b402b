<!-- Paper-002 quadruped on a height-field terrain. The hfield "terrain" below is a
     placeholder: optobal.controllers.quadruped_zmp3d.scene.build_terrain_spec writes its
     size, resolution and elevation from a Terrain height function (MjSpec, before
     compiling). Compiled as is, it is a flat 2 x 2 m patch. -->
<mujoco model="quadruped_zmp3d terrain">
  <include file="robot.xml"/>
  <statistic center="1.5 0 1" extent="4"/>
  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
  </visual>
  <asset>
    <hfield name="terrain" nrow="2" ncol="2" size="1 1 0.01 0.1"/>
    <material name="terrain" rgba="0.45 0.4 0.33 1" reflectance="0"/>
  </asset>
  <worldbody>
    <light pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="terrain" type="hfield" hfield="terrain" material="terrain" contype="1"
          conaffinity="1" friction="1.2 0.02 0.001"/>
  </worldbody>
</mujoco>
