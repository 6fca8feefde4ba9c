<!--
  Husarion ROSbot 2R as a differential-drive robot, written for sos_mj from the
  published specs (see README.md beside this file for the numbers and sources).

  The real robot is four-wheel skid steer; its controller (rosbot_ros,
  diff_drive_controller) treats it as a differential drive with an effective
  wheel separation of 0.186 m. We model exactly that: two driven wheels at the
  effective separation, on the axle between the real front and rear axles, and
  two frictionless casters carrying the chassis ends. The geometric 4-wheel
  track (0.192 m) and wheelbase (0.106 m) are reproduced by the visual wheels.

  Wheels collide as spheres: one contact point per wheel, which makes the
  contact force continuous in the state and the trajectory converge as the
  timestep shrinks (cylinder-plane contacts switch between 1 and 4 points).
-->
<mujoco model="rosbot">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="rosbot">
      <geom density="0"/>
      <default class="rosbot_visual">
        <geom group="2" contype="0" conaffinity="0" mass="0"/>
      </default>
      <default class="rosbot_collision">
        <geom group="3" contype="1" conaffinity="1"/>
        <default class="rosbot_wheel_collision">
          <!-- rubber on a hard floor -->
          <geom type="sphere" size="0.0425" condim="3" friction="1.0 0.005 0.0001"
                priority="0"/>
        </default>
        <default class="rosbot_caster_collision">
          <!-- ball casters: frictionless, they only carry load; priority so the floor cannot add friction -->
          <geom type="sphere" size="0.012" condim="1" friction="0 0 0" priority="3"/>
        </default>
      </default>
      <default class="rosbot_wheel_joint">
        <!-- armature: reflected rotor inertia of the geared motor (estimate, see README) -->
        <joint type="hinge" axis="0 1 0" damping="0.001" armature="0.0005" frictionloss="0"/>
      </default>
      <default class="rosbot_wheel_servo">
        <!-- wheel velocity loop: 24 rad/s and 1.5 N m limits from rosbot_ros -->
        <velocity kv="0.6" ctrlrange="-24 24" forcerange="-1.5 1.5"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="body" rgba="0.80 0.10 0.12 1"/>
    <material name="dark" rgba="0.12 0.12 0.12 1"/>
    <material name="tyre" rgba="0.05 0.05 0.05 1"/>
    <material name="hub" rgba="0.6 0.6 0.6 1"/>
  </asset>

  <worldbody>
    <!-- body frame: base_link, at the axle, x forward, z up -->
    <body name="base" childclass="rosbot" pos="0 0 0.0425">
      <freejoint name="root"/>
      <!-- chassis: 1.728 kg box 0.197 x 0.150 x 0.080 m -->
      <inertial pos="0 0 0.02" mass="1.728" diaginertia="0.004161 0.006510 0.008828"/>
      <geom name="chassis_collision" class="rosbot_collision" type="box"
            size="0.0985 0.075 0.040" pos="0 0 0.02"/>
      <geom name="chassis_visual" class="rosbot_visual" type="box"
            size="0.0985 0.075 0.040" pos="0 0 0.02" material="body"/>
      <geom name="top_plate_visual" class="rosbot_visual" type="box"
            size="0.09 0.07 0.004" pos="0 0 0.064" material="dark"/>
      <geom name="caster_front" class="rosbot_caster_collision" pos="0.075 0 -0.0305"/>
      <geom name="caster_rear" class="rosbot_caster_collision" pos="-0.075 0 -0.0305"/>
      <!-- the four real wheels, drawn where they are on the robot -->
      <geom name="wheel_fl_visual" class="rosbot_visual" type="cylinder" size="0.0425 0.017"
            pos="0.053 0.096 0" zaxis="0 1 0" material="tyre"/>
      <geom name="wheel_fr_visual" class="rosbot_visual" type="cylinder" size="0.0425 0.017"
            pos="0.053 -0.096 0" zaxis="0 1 0" material="tyre"/>
      <geom name="wheel_rl_visual" class="rosbot_visual" type="cylinder" size="0.0425 0.017"
            pos="-0.053 0.096 0" zaxis="0 1 0" material="tyre"/>
      <geom name="wheel_rr_visual" class="rosbot_visual" type="cylinder" size="0.0425 0.017"
            pos="-0.053 -0.096 0" zaxis="0 1 0" material="tyre"/>

      <!-- RPLIDAR on the top plate: 0.19 kg -->
      <body name="lidar_mount" pos="0 0 0.068">
        <inertial pos="0 0 0.02" mass="0.19" diaginertia="0.0000940 0.0000940 0.000137"/>
        <geom name="lidar_visual" class="rosbot_visual" type="cylinder" size="0.038 0.02"
              pos="0 0 0.02" material="dark"/>
        <geom name="lidar_collision" class="rosbot_collision" type="cylinder" size="0.038 0.02"
              pos="0 0 0.02"/>
        <site name="lidar" pos="0 0 0.03" size="0.01" rgba="0 1 0 0.5"/>
      </body>

      <!-- driven wheels at the effective separation 0.186 m; each carries the mass of the
           two real wheels on its side (2 x 0.074 kg) -->
      <body name="wheel_left" pos="0 0.093 0">
        <inertial pos="0 0 0" mass="0.148" diaginertia="0.0000811 0.000134 0.0000811"/>
        <joint name="wheel_left_joint" class="rosbot_wheel_joint"/>
        <geom name="wheel_left_collision" class="rosbot_wheel_collision"/>
        <geom name="wheel_left_hub_visual" class="rosbot_visual" type="box"
              size="0.03 0.018 0.006" material="hub"/>
      </body>
      <body name="wheel_right" pos="0 -0.093 0">
        <inertial pos="0 0 0" mass="0.148" diaginertia="0.0000811 0.000134 0.0000811"/>
        <joint name="wheel_right_joint" class="rosbot_wheel_joint"/>
        <geom name="wheel_right_collision" class="rosbot_wheel_collision"/>
        <geom name="wheel_right_hub_visual" class="rosbot_visual" type="box"
              size="0.03 0.018 0.006" material="hub"/>
      </body>
      <site name="center" pos="0 0 0" size="0.005" rgba="1 1 1 0"/>
      <!-- the robot's outline down to the ground, wheels included: never collides, it only
           measures overlap with water (mj_geomDistance) for the hazard event -->
      <geom name="footprint" class="rosbot_visual" type="box" size="0.0985 0.113 0.04"
            pos="0 0 -0.0025" rgba="1 1 1 0"/>
    </body>
  </worldbody>

  <actuator>
    <velocity name="wheel_left" class="rosbot_wheel_servo" joint="wheel_left_joint"/>
    <velocity name="wheel_right" class="rosbot_wheel_servo" joint="wheel_right_joint"/>
  </actuator>

  <sensor>
    <framepos name="pos" objtype="body" objname="base"/>
    <framequat name="quat" objtype="body" objname="base"/>
    <velocimeter name="vel" site="center"/>
    <gyro name="gyro" site="center"/>
  </sensor>
</mujoco>
