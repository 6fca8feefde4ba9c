<!--
  Benchmark b30_dead_end, hand-made (Fig. 1 at 30 x 20 m): a U-shaped pocket, 7 m deep and
  10 m wide, opens towards the start across the straight line start -> goal. With its 2 m
  LiDAR the UGV alone sees the back wall only from inside and must retrace 7 m. Round the
  north end is clear; round the south end runs through deep mud (C_t 0.45). Pillars and
  crates stand on the way.
-->
<mujoco model="b30_dead_end">
  <custom>
    <numeric name="ct_mud_south" data="0.45"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="15 10 0.1"/>
    <site name="start" pos="-13.5 1 0" euler="0 0 -4.2"/>
    <site name="goal" pos="13.5 -1 0"/>
    <!-- the pocket: back wall at x = 3, side walls at y = 5.5 and y = -4.5 from x = -4 -->
    <geom name="obstacle_back" type="box" pos="3 0.5 0.3" size="0.15 5.15 0.3"/>
    <geom name="obstacle_side_north" type="box" pos="-0.5 5.5 0.3" size="3.5 0.15 0.3"/>
    <geom name="obstacle_side_south" type="box" pos="-0.5 -4.5 0.3" size="3.5 0.15 0.3"/>
    <!-- deep mud south of the pocket -->
    <geom name="mud_south" type="box" pos="0 -7.4 0.003" size="4.5 2.4 0.003"/>
    <geom name="obstacle_pillar_1" type="cylinder" pos="-9 -4 0.3" size="0.5 0.3"/>
    <geom name="obstacle_pillar_2" type="cylinder" pos="8 4 0.3" size="0.4 0.3"/>
    <geom name="obstacle_crate_1" type="box" pos="9 -6 0.3" size="0.6 0.6 0.3" euler="0 0 20"/>
    <geom name="obstacle_crate_2" type="box" pos="-8 6 0.3" size="0.8 0.5 0.3" euler="0 0 -30"/>
  </worldbody>
</mujoco>
