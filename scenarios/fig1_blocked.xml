<!--
  Paper Fig. 1 / Fig. 7: the straight route to the goal runs into a dead end (a U-shaped
  pocket open towards the start); the UGV alone drives in, finds it blocked and turns
  back. A detour around the pocket's south end exists.
-->
<mujoco model="fig1_blocked">
  <worldbody>
    <geom name="floor" type="plane" size="8 5 0.1"/>
    <site name="start" pos="-6.5 0 0"/>
    <site name="goal" pos="6.5 0 0"/>
    <!-- the pocket: a back wall across the route and two side walls pointing at the start -->
    <geom name="obstacle_back" type="box" pos="1.5 0.5 0.3" size="0.1 3.0 0.3"/>
    <geom name="obstacle_side_north" type="box" pos="-0.5 3.4 0.3" size="2.1 0.1 0.3"/>
    <geom name="obstacle_side_south" type="box" pos="-0.5 -1.4 0.3" size="2.1 0.1 0.3"/>
    <geom name="obstacle_block_north" type="box" pos="1.5 4.25 0.3" size="0.1 0.75 0.3"/>
    <geom name="obstacle_pillar" type="cylinder" pos="4.5 -2.5 0.3" size="0.35 0.3"/>
  </worldbody>
</mujoco>
