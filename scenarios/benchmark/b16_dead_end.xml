<!--
  Benchmark b16_dead_end, hand-made: a copy of suite env02 (after Fig. 1).
  Suite env02, hand-made (after Fig. 1): a U-shaped pocket, 4 m deep and 5 m wide, opens
  towards the start across the straight line start -> goal. The UGV alone drives in, finds
  the back wall and must retrace. Round the north end is clear; round the south end runs
  through a wide patch of mud (C_t 0.5), so north is the better detour.
-->
<mujoco model="b16_dead_end">
  <custom>
    <numeric name="ct_mud_south" data="0.5"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="8 5 0.1"/>
    <site name="start" pos="-6.5 1 0" euler="0 0 -9"/>
    <site name="goal" pos="6.5 -1 0"/>
    <geom name="obstacle_back" type="box" pos="2 0.5 0.3" size="0.1 2.6 0.3"/>
    <geom name="obstacle_side_north" type="box" pos="0.1 3.0 0.3" size="1.9 0.1 0.3"/>
    <geom name="obstacle_side_south" type="box" pos="0.1 -2.0 0.3" size="1.9 0.1 0.3"/>
    <geom name="mud_south" type="box" pos="1.5 -3.6 0.003" size="2.5 1.4 0.003"/>
    <geom name="obstacle_rock" type="cylinder" pos="4.6 2.6 0.3" size="0.4 0.3"/>
  </worldbody>
</mujoco>
