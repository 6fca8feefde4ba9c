<!--
  Paper Fig. 10 at the lab's scale (Sec. VI-B; LiDAR 1 m, UAV sensing 1.6 m):
  fig10_hazard.xml scaled by 0.5 to an 8 x 5 m floor. A pool lies across the straight
  line start -> goal; a UGV that drives at the goal (it cannot see water) falls in.
  Safe routes go round either side; the southern one is shorter. Run it under
  the lab profile.
-->
<mujoco model="fig10_lab">
  <worldbody>
    <geom name="floor" type="plane" size="4 2.5 0.1"/>
    <site name="start" pos="-3.25 0 0"/>
    <site name="goal" pos="3.25 0 0"/>
    <geom name="water_pool" type="box" pos="0.25 0.2 0.003" size="0.6 0.8 0.003"/>
    <geom name="obstacle_crate_north" type="box" pos="-1.25 1.6 0.3" size="0.4 0.2 0.3"/>
    <geom name="obstacle_crate_east" type="box" pos="2.25 1.3 0.3" size="0.25 0.25 0.3" euler="0 0 20"/>
    <geom name="obstacle_pillar_south" type="cylinder" pos="1.75 -1.5 0.3" size="0.175 0.3"/>
  </worldbody>
</mujoco>
