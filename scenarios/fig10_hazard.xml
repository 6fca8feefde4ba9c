<!--
  Paper Fig. 10: a pool of water lies straight ahead of the UGV, across the straight line
  start -> goal and 3.2 m wide across it, so a UGV that drives at the goal (it cannot see
  water) falls in. Safe routes go round either side; the southern one is shorter. The UAV
  must spot the pool and reroute the UGV before it gets there. A few crates and a pillar
  stand off the route for the LiDAR to see.
-->
<mujoco model="fig10_hazard">
  <worldbody>
    <geom name="floor" type="plane" size="8 5 0.1"/>
    <site name="start" pos="-6.5 0 0"/>
    <site name="goal" pos="6.5 0 0"/>
    <!-- the pool, 2.4 m long along the route, from 1.2 m south to 2 m north of the line -->
    <geom name="water_pool" type="box" pos="0.5 0.4 0.003" size="1.2 1.6 0.003"/>
    <geom name="obstacle_crate_north" type="box" pos="-2.5 3.2 0.3" size="0.8 0.4 0.3"/>
    <geom name="obstacle_crate_east" type="box" pos="4.5 2.6 0.3" size="0.5 0.5 0.3" euler="0 0 20"/>
    <geom name="obstacle_pillar_south" type="cylinder" pos="3.5 -3.0 0.3" size="0.35 0.3"/>
  </worldbody>
</mujoco>
