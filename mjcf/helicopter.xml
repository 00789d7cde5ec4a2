<!-- An include fragment of scene.xml: it uses scene.xml's materials and default classes, so it does not
     load on its own; load scene.xml (or let slung_mj.model.build do it).

     A generic single-main-rotor helicopter as one free body.
     Body frame (MuJoCo): x forward, y left, z up (FLU), origin at the CG.
     Sites main_rotor_hub, tail_rotor_hub and cg are oriented in flight-mechanics axes
     (FRD; the hub site in shaft axes), so that the rotor and airframe force actuators'
     gear vectors are FRD components.  Mass, inertia, site positions and geom sizes here are
     placeholders for a Bo105-sized aircraft: slung_mj/model/helicopter.py overwrites them from the
     airframe data (slung_mj/airframes/*.toml). -->
<mujoco model="helicopter">
  <worldbody>
    <body name="helicopter" pos="0 0 1.5">
      <freejoint name="helicopter"/>
      <inertial pos="0 0 0" mass="2200" fullinertia="1433 4973 4099 0 660 0"/>
      <geom name="cabin" class="visual" type="ellipsoid" size="2.15 0.8 0.85" pos="0.3 0 0" material="body"/>
      <geom name="canopy" class="visual" type="ellipsoid" size="0.9 0.7 0.6" pos="1.7 0 0.1" material="glass"/>
      <geom name="tail_boom" class="visual" type="capsule" size="0.18" fromto="-1.5 0 0.4 -6.0 0 1.6" material="body"/>
      <geom name="fin" class="visual" type="box" size="0.45 0.03 0.55" pos="-5.5 0 1.0" material="body"/>
      <geom name="tailplane" class="visual" type="box" size="0.2 0.97 0.02" pos="-4.6 0 0.3" material="body"/>
      <geom name="mast" class="visual" type="cylinder" size="0.12 0.35" pos="-0.08 0 1.15" material="metal"/>
      <geom name="main_rotor_disc" class="visual" type="cylinder" size="4.91 0.02" pos="-0.08 0 1.48" material="rotor"/>
      <geom name="tail_rotor_disc" class="visual" type="cylinder" size="0.95 0.01" pos="-6.08 0.3 1.72" zaxis="0 1 0" material="rotor"/>
      <geom name="skid_left" class="collision" type="capsule" size="0.05" fromto="1.4 1.15 -1.45 -1.4 1.15 -1.45" material="metal"/>
      <geom name="skid_right" class="collision" type="capsule" size="0.05" fromto="1.4 -1.15 -1.45 -1.4 -1.15 -1.45" material="metal"/>
      <geom name="cabin_collision" class="collision" type="box" size="1.8 0.7 0.6" pos="0.3 0 0.1" rgba="0 0 0 0"/>
      <site name="cg" pos="0 0 0" quat="0 1 0 0" size="0.05"/>
      <site name="imu" pos="0 0 0" quat="0 1 0 0" size="0.05"/>
      <site name="main_rotor_hub" pos="-0.08 0 1.48" quat="0 1 0 0" size="0.08"/>
      <site name="tail_rotor_hub" pos="-6.08 0.3 1.72" quat="0 1 0 0" size="0.05"/>
      <site name="hook" pos="0 0 -1.0" size="0.06" rgba="1 1 0 1"/>
      <camera name="chase" mode="trackcom" pos="-30 -12 6" xyaxes="0.37 -0.93 0 0.2 0.08 1"/>
      <camera name="side" mode="trackcom" pos="0 -35 -4" xyaxes="1 0 0 0 0 1"/>
    </body>
  </worldbody>

  <sensor>
    <!-- an IMU at the CG, FRD axes: specific force [m/s^2] and body rates [rad/s] -->
    <accelerometer name="imu_accelerometer" site="imu"/>
    <gyro name="imu_gyro" site="imu"/>
  </sensor>

  <keyframe>
    <!-- hover: level, heading north, at rest; slung_mj/model/build.py sets the start position and the
         load hanging still under the hook (the sling stretched by its weight) when it adds them -->
    <key name="hover" qpos="0 0 30 1 0 0 0"/>
  </keyframe>

  <actuator>
    <!-- main-rotor hub loads, shaft axes (FRD tilted by the shaft tilt) [N, N m] -->
    <motor name="main_rotor_fx" site="main_rotor_hub" gear="1 0 0 0 0 0"/>
    <motor name="main_rotor_fy" site="main_rotor_hub" gear="0 1 0 0 0 0"/>
    <motor name="main_rotor_fz" site="main_rotor_hub" gear="0 0 1 0 0 0"/>
    <motor name="main_rotor_mx" site="main_rotor_hub" gear="0 0 0 1 0 0"/>
    <motor name="main_rotor_my" site="main_rotor_hub" gear="0 0 0 0 1 0"/>
    <motor name="main_rotor_mz" site="main_rotor_hub" gear="0 0 0 0 0 1"/>
    <!-- tail rotor: thrust along +y body, torque about y [N, N m] -->
    <motor name="tail_rotor_thrust" site="tail_rotor_hub" gear="0 1 0 0 0 0"/>
    <motor name="tail_rotor_torque" site="tail_rotor_hub" gear="0 0 0 0 1 0"/>
    <!-- fuselage + empennage loads about the CG, body FRD [N, N m] -->
    <motor name="airframe_fx" site="cg" gear="1 0 0 0 0 0"/>
    <motor name="airframe_fy" site="cg" gear="0 1 0 0 0 0"/>
    <motor name="airframe_fz" site="cg" gear="0 0 1 0 0 0"/>
    <motor name="airframe_mx" site="cg" gear="0 0 0 1 0 0"/>
    <motor name="airframe_my" site="cg" gear="0 0 0 0 1 0"/>
    <motor name="airframe_mz" site="cg" gear="0 0 0 0 0 1"/>
  </actuator>
</mujoco>
