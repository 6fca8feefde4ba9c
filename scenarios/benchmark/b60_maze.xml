<!--
  Benchmark b60_maze, hand-made, 60 x 40 m: two long walls across the arena with gaps at
  alternate ends (north, then south) and between them a U-shaped pocket, 8 m deep, open
  towards the start on the straight line start -> goal. The UGV alone, seeing 2 m, follows
  each wall to whichever end it turns to, and drives into the pocket; deep mud (C_t 0.4)
  fills the way round the pocket's south end. Pillars stand about.
-->
<mujoco model="b60_maze">
  <custom>
    <numeric name="ct_mud_south" data="0.4"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="30 20 0.1"/>
    <site name="start" pos="-28 0 0"/>
    <site name="goal" pos="28 0 0"/>
    <!-- wall A at x = -14, from the south wall to 3 m short of the north wall -->
    <geom name="obstacle_wall_a" type="box" pos="-14 -1.5 0.3" size="0.15 18.5 0.3"/>
    <!-- the pocket: back wall at x = 6, sides at y = 5 and y = -5 from x = -2 -->
    <geom name="obstacle_back" type="box" pos="6 0 0.3" size="0.15 5.15 0.3"/>
    <geom name="obstacle_side_north" type="box" pos="2 5 0.3" size="4 0.15 0.3"/>
    <geom name="obstacle_side_south" type="box" pos="2 -5 0.3" size="4 0.15 0.3"/>
    <geom name="mud_south" type="box" pos="2 -10 0.003" size="5 4.5 0.003"/>
    <!-- wall B at x = 16, from 3 m north of the south wall to the north wall -->
    <geom name="obstacle_wall_b" type="box" pos="16 1.5 0.3" size="0.15 18.5 0.3"/>
    <geom name="obstacle_pillar_1" type="cylinder" pos="-22 8 0.3" size="0.6 0.3"/>
    <geom name="obstacle_pillar_2" type="cylinder" pos="-6 12 0.3" size="0.5 0.3"/>
    <geom name="obstacle_pillar_3" type="cylinder" pos="10 -14 0.3" size="0.5 0.3"/>
    <geom name="obstacle_pillar_4" type="cylinder" pos="23 -8 0.3" size="0.6 0.3"/>
    <geom name="obstacle_crate_1" type="box" pos="-20 -12 0.3" size="1.0 0.6 0.3" euler="0 0 25"/>
    <geom name="obstacle_crate_2" type="box" pos="10 12 0.3" size="0.8 0.8 0.3" euler="0 0 45"/>
  </worldbody>
</mujoco>
