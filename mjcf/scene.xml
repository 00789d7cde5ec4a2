<!-- slung-mj scene: ground, sky, lights, visual settings; includes the helicopter.
     The model builder (slung_mj/build.py) loads this file with MjSpec, sizes the helicopter
     from the chosen airframe and adds the sling and the load. -->
<mujoco model="slung_mj">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" gravity="0 0 -9.80665"/>
  <size memory="8M"/>

  <visual>
    <global offwidth="1920" offheight="1080" azimuth="150" elevation="-15"/>
    <headlight ambient="0.45 0.45 0.45" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1"/>
    <quality shadowsize="4096"/>
    <map znear="0.02" zfar="5000" haze="0.2"/>
    <rgba haze="0.75 0.82 0.9 1"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.45 0.65 0.9" rgb2="0.9 0.95 1" width="512" height="512"/>
    <!-- a 10 m checker (texuniform: one texture tile per 20 m, two squares each), so that height and drift
         show in a video -->
    <texture name="ground" type="2d" builtin="checker" rgb1="0.60 0.70 0.50" rgb2="0.45 0.55 0.37" width="512" height="512" mark="edge" markrgb="0.35 0.42 0.3"/>
    <material name="ground" texture="ground" texrepeat="0.05 0.05" texuniform="true" reflectance="0.05"/>
    <material name="body" rgba="0.85 0.25 0.15 1" specular="0.4" shininess="0.5"/>
    <material name="glass" rgba="0.3 0.45 0.6 0.7" specular="0.8" shininess="0.9"/>
    <material name="metal" rgba="0.25 0.25 0.27 1" specular="0.5"/>
    <material name="rotor" rgba="0.15 0.15 0.15 0.35"/>
    <material name="rope" rgba="0.95 0.8 0.2 1"/>
    <material name="load" rgba="0.25 0.4 0.75 1" specular="0.2"/>
  </asset>

  <default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="2" density="0"/>
    </default>
    <default class="collision">
      <!-- contact bits: 1 ground, 2 helicopter, 4 load, 8 sling -->
      <geom group="3" contype="2" conaffinity="1" density="0" friction="0.8 0.01 0.001" solref="0.01 1"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 200" dir="0.3 0.2 -1" directional="true" diffuse="0.8 0.8 0.75" castshadow="true"/>
    <light name="fill" pos="0 0 200" dir="-0.4 -0.3 -0.8" directional="true" diffuse="0.35 0.35 0.35" castshadow="false"/>
    <geom name="ground" type="plane" size="0 0 1" material="ground" contype="1" conaffinity="0" friction="0.9 0.01 0.001"/>
    <camera name="ground_observer" mode="targetbody" target="helicopter" pos="-60 -60 2"/>
  </worldbody>

  <include file="helicopter.xml"/>
</mujoco>
