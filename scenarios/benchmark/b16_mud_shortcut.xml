<!--
  Benchmark b16_mud_shortcut, hand-made: a copy of scenarios/fig9_hazard_mud.xml.
  Paper Fig. 9: two pools of water stand across the route, and the gap between them, on the
  straight line start -> goal, is blocked by an obstacle. The UGV alone drives at the goal,
  finds the gap blocked and, blind to water, may steer into a pool while looking for a way
  round. The best route is a shortcut over a short band of mud (C_t 0.6) that fills the
  corridor between the narrow southern pool and the south wall; the only mud-free route goes
  north round the long northern pool, through a 1 m corridor along the north wall, and costs
  more. Routes that hug the pools need the UAV's MPPI refinement to stay safe.
-->
<mujoco model="b16_mud_shortcut">
  <custom>
    <numeric name="ct_mud_south" data="0.6"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="8 5 0.1"/>
    <site name="start" pos="-6.5 0 0"/>
    <site name="goal" pos="6.5 0 0"/>
    <!-- the northern pool: long and wide, leaving a 1 m corridor along the north wall -->
    <geom name="water_north" type="box" pos="0 2.2 0.003" size="3.0 1.8 0.003"/>
    <!-- the southern pool: narrow, with the mud band between it and the south wall -->
    <geom name="water_south" type="box" pos="0 -1.4 0.003" size="0.6 1.0 0.003"/>
    <!-- the obstacle that blocks the gap between the pools, right on the straight line -->
    <geom name="obstacle_gap" type="box" pos="0 0 0.3" size="0.6 0.45 0.3"/>
    <!-- the mud shortcut: 1.5 m across, from the southern pool down to the south wall -->
    <geom name="mud_south" type="box" pos="0 -3.7 0.003" size="0.75 1.3 0.003"/>
    <!-- rocks the LiDAR sees on the way, off the best route -->
    <geom name="obstacle_rock_west" type="cylinder" pos="-4.0 -3.8 0.3" size="0.4 0.3"/>
    <geom name="obstacle_rock_east" type="box" pos="4.5 -3.6 0.3" size="0.7 0.25 0.3" euler="0 0 35"/>
  </worldbody>
</mujoco>
