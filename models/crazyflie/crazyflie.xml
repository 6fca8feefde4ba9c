<!--
  Bitcraze Crazyflie 2.x quadrotor, written for sos_mj from the published specs
  (see README.md beside this file). Inputs are collective thrust along body z and
  body moments, the outputs of the Crazyflie's own mixer; the cascaded flight
  controller lives in sos_mj.sim.quadrotor, not here.
-->
<mujoco model="crazyflie">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="crazyflie">
      <geom density="0"/>
      <default class="crazyflie_visual">
        <geom group="2" contype="0" conaffinity="0" mass="0"/>
      </default>
      <default class="crazyflie_collision">
        <!-- contype 2: the quadrotor touches the world and the UGV it perches on,
             but the UGV's geoms (contype 1) are not affine to it -->
        <geom group="5" contype="2" conaffinity="1" condim="3" friction="0.8 0.005 0.0001"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="pcb" rgba="0.15 0.15 0.15 1"/>
    <material name="motor" rgba="0.75 0.75 0.78 1"/>
    <material name="prop" rgba="0.1 0.45 0.9 0.8"/>
  </asset>

  <worldbody>
    <body name="body" childclass="crazyflie" pos="0 0 0.1">
      <freejoint name="root"/>
      <!-- 0.027 kg, inertia from the Crazyflie 2.x system identification (see README) -->
      <inertial pos="0 0 0" mass="0.027" diaginertia="2.3951e-5 2.3951e-5 3.2347e-5"/>
      <geom name="collision" class="crazyflie_collision" type="box" size="0.046 0.046 0.012"
            pos="0 0 0.002"/>
      <geom name="pcb_visual" class="crazyflie_visual" type="box" size="0.016 0.016 0.004"
            material="pcb"/>
      <geom name="arm_a_visual" class="crazyflie_visual" type="capsule" size="0.003"
            fromto="-0.0325 -0.0325 0 0.0325 0.0325 0" material="pcb"/>
      <geom name="arm_b_visual" class="crazyflie_visual" type="capsule" size="0.003"
            fromto="-0.0325 0.0325 0 0.0325 -0.0325 0" material="pcb"/>
      <geom name="motor1_visual" class="crazyflie_visual" type="cylinder" size="0.0045 0.008"
            pos="0.0325 -0.0325 0.002" material="motor"/>
      <geom name="motor2_visual" class="crazyflie_visual" type="cylinder" size="0.0045 0.008"
            pos="-0.0325 -0.0325 0.002" material="motor"/>
      <geom name="motor3_visual" class="crazyflie_visual" type="cylinder" size="0.0045 0.008"
            pos="-0.0325 0.0325 0.002" material="motor"/>
      <geom name="motor4_visual" class="crazyflie_visual" type="cylinder" size="0.0045 0.008"
            pos="0.0325 0.0325 0.002" material="motor"/>
      <geom name="prop1_visual" class="crazyflie_visual" type="cylinder" size="0.023 0.0008"
            pos="0.0325 -0.0325 0.011" material="prop"/>
      <geom name="prop2_visual" class="crazyflie_visual" type="cylinder" size="0.023 0.0008"
            pos="-0.0325 -0.0325 0.011" material="prop"/>
      <geom name="prop3_visual" class="crazyflie_visual" type="cylinder" size="0.023 0.0008"
            pos="-0.0325 0.0325 0.011" material="prop"/>
      <geom name="prop4_visual" class="crazyflie_visual" type="cylinder" size="0.023 0.0008"
            pos="0.0325 0.0325 0.011" material="prop"/>
      <site name="imu" pos="0 0 0" size="0.004" rgba="1 1 1 0"/>
      <!-- thrust acts at the centre of mass; rotor plane offsets are in the mixer -->
      <site name="thrust" pos="0 0 0" size="0.004" rgba="1 1 1 0"/>
      <!-- downward camera, optical axis -z (MuJoCo cameras look along their -z) -->
      <camera name="downcam" pos="0 0 -0.006" xyaxes="0 -1 0 1 0 0" fovy="90"/>
    </body>
  </worldbody>

  <actuator>
    <!-- collective thrust 0..0.58 N: thrust-to-weight about 2.2 -->
    <motor name="thrust" site="thrust" gear="0 0 1 0 0 0" ctrlrange="0 0.58"/>
    <motor name="roll" site="thrust" gear="0 0 0 1 0 0" ctrlrange="-0.006 0.006"/>
    <motor name="pitch" site="thrust" gear="0 0 0 0 1 0" ctrlrange="-0.006 0.006"/>
    <motor name="yaw" site="thrust" gear="0 0 0 0 0 1" ctrlrange="-0.0015 0.0015"/>
  </actuator>

  <sensor>
    <framepos name="pos" objtype="body" objname="body"/>
    <framequat name="quat" objtype="body" objname="body"/>
    <gyro name="gyro" site="imu"/>
    <accelerometer name="acc" site="imu"/>
  </sensor>
</mujoco>
