<!--
  Paper Fig. 1 / Fig. 7 at the lab's scale (Sec. VI-B: a ROSbot and a Crazyflie under
  Vicon; LiDAR 1 m, UAV sensing 1.6 m): fig1_blocked.xml scaled by 0.5 to an 8 x 5 m
  floor. The straight route runs into a U-shaped pocket open towards the start; the
  detour round its south end is the short way. Run it under the lab profile.
-->
<mujoco model="fig1_lab">
  <worldbody>
    <geom name="floor" type="plane" size="4 2.5 0.1"/>
    <site name="start" pos="-3.25 0 0"/>
    <site name="goal" pos="3.25 0 0"/>
    <geom name="obstacle_back" type="box" pos="0.75 0.25 0.3" size="0.1 1.5 0.3"/>
    <geom name="obstacle_side_north" type="box" pos="-0.25 1.7 0.3" size="1.05 0.1 0.3"/>
    <geom name="obstacle_side_south" type="box" pos="-0.25 -0.7 0.3" size="1.05 0.1 0.3"/>
    <geom name="obstacle_block_north" type="box" pos="0.75 2.125 0.3" size="0.1 0.375 0.3"/>
    <geom name="obstacle_pillar" type="cylinder" pos="2.25 -1.25 0.3" size="0.175 0.3"/>
  </worldbody>
</mujoco>
