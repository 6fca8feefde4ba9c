<!--
  Benchmark b16_wet_pocket, hand-made: a copy of suite env08.
  Suite env08, hand-made: a pocket open towards the start, like env02, but with a pool of
  water across its far end in front of the back wall. The LiDAR sees the walls, not the
  water, so the UGV alone drives in and falls in before it reaches the back wall. The way
  round the south end is floored with mud (C_t 0.6); north is clear and better.
-->
<mujoco model="b16_wet_pocket">
  <custom>
    <numeric name="ct_mud_south" data="0.6"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="8 5 0.1"/>
    <site name="start" pos="-6.5 0 0"/>
    <site name="goal" pos="6.5 0 0"/>
    <geom name="obstacle_side_north" type="box" pos="0.5 1.6 0.3" size="2.0 0.15 0.3"/>
    <geom name="obstacle_side_south" type="box" pos="0.5 -1.6 0.3" size="2.0 0.15 0.3"/>
    <geom name="obstacle_back" type="box" pos="2.65 0 0.3" size="0.15 1.75 0.3"/>
    <geom name="water_pocket" type="box" pos="1.7 0 0.003" size="0.8 1.45 0.003"/>
    <geom name="mud_south" type="box" pos="0.5 -3.375 0.003" size="1.8 1.625 0.003"/>
  </worldbody>
</mujoco>
