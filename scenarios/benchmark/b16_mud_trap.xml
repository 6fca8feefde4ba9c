<!--
  Benchmark b16_mud_trap, hand-made: a copy of suite env06; the deep mud on the straight line is the trap.
  Suite env06, hand-made: a field of deep mud (C_t 0.35) spans the arena from the south wall
  to 1.5 m short of the north wall, on the straight line start -> goal, except for a 1 m
  band of firm mud (C_t 0.8) just north of the line. Straight through the deep mud is slow,
  the dry way round the north end is long; the best route crosses on the firm band.
-->
<mujoco model="b16_mud_trap">
  <custom>
    <numeric name="ct_mud_deep_south" data="0.35"/>
    <numeric name="ct_mud_firm" data="0.8"/>
    <numeric name="ct_mud_deep_north" data="0.35"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="8 5 0.1"/>
    <site name="start" pos="-6.5 -1.5 0"/>
    <site name="goal" pos="6.5 -1.5 0"/>
    <geom name="mud_deep_south" type="box" pos="0 -3.0 0.003" size="2.0 2.0 0.003"/>
    <geom name="mud_firm" type="box" pos="0 -0.5 0.003" size="2.0 0.5 0.003"/>
    <geom name="mud_deep_north" type="box" pos="0 1.75 0.003" size="2.0 1.75 0.003"/>
    <geom name="obstacle_rock_1" type="cylinder" pos="-4.0 1.5 0.3" size="0.45 0.3"/>
    <geom name="obstacle_rock_2" type="box" pos="4.2 1.0 0.3" size="0.7 0.3 0.3" euler="0 0 60"/>
    <geom name="obstacle_rock_3" type="cylinder" pos="4.5 -3.8 0.3" size="0.4 0.3"/>
  </worldbody>
</mujoco>
