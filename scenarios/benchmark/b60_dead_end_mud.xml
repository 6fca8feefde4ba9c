<!--
  Benchmark b60_dead_end_mud, hand-made, 60 x 40 m: a mud trap and then a dead end on the
  straight line start -> goal. First a 12 m field of deep mud (C_t 0.3), which the UGV
  alone cannot tell from floor and crawls through; the dry ground north of it is barely
  longer. Then a U-shaped pocket 10 m deep and 12 m wide, open towards the start, which
  the UGV alone, seeing 2 m, drives into and must retrace. Crates stand about.
-->
<mujoco model="b60_dead_end_mud">
  <custom>
    <numeric name="ct_mud_field" data="0.3"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="30 20 0.1"/>
    <site name="start" pos="-28 -3 0" euler="0 0 6.1"/>
    <site name="goal" pos="28 3 0"/>
    <geom name="mud_field" type="box" pos="-12 -3 0.003" size="6 5 0.003"/>
    <!-- the pocket: back wall at x = 10, sides at y = 6.5 and y = -5.5 from x = 0 -->
    <geom name="obstacle_back" type="box" pos="10 0.5 0.3" size="0.15 6.15 0.3"/>
    <geom name="obstacle_side_north" type="box" pos="5 6.5 0.3" size="5 0.15 0.3"/>
    <geom name="obstacle_side_south" type="box" pos="5 -5.5 0.3" size="5 0.15 0.3"/>
    <geom name="obstacle_crate_1" type="box" pos="-20 8 0.3" size="1.0 0.6 0.3" euler="0 0 30"/>
    <geom name="obstacle_crate_2" type="box" pos="-4 12 0.3" size="0.8 0.8 0.3" euler="0 0 10"/>
    <geom name="obstacle_crate_3" type="box" pos="18 -10 0.3" size="1.2 0.5 0.3" euler="0 0 -25"/>
    <geom name="obstacle_pillar_1" type="cylinder" pos="20 10 0.3" size="0.6 0.3"/>
    <geom name="obstacle_pillar_2" type="cylinder" pos="-6 -14 0.3" size="0.5 0.3"/>
  </worldbody>
</mujoco>
