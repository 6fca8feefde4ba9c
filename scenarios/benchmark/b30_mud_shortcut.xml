<!--
  Benchmark b30_mud_shortcut, hand-made (Fig. 9 at 30 x 20 m): water stands on the straight
  line start -> goal, a pond from just south of the line to 1.2 m short of the north wall,
  and a second pond from the south wall up to 4 m south of the line. The gap between them
  is a band of mud (C_t 0.6), 3 m across: a shortcut still faster than the dry corridor
  along the north wall. The UGV alone, blind to water, drives into the pond.
-->
<mujoco model="b30_mud_shortcut">
  <custom>
    <numeric name="ct_mud_gap" data="0.6"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="15 10 0.1"/>
    <site name="start" pos="-13.5 0 0"/>
    <site name="goal" pos="13.5 0 0"/>
    <geom name="water_north" type="box" pos="0 4.15 0.003" size="2 4.65 0.003"/>
    <geom name="water_south" type="box" pos="0 -7 0.003" size="2 3 0.003"/>
    <geom name="mud_gap" type="box" pos="0 -2.25 0.003" size="1.5 1.45 0.003"/>
    <geom name="obstacle_rock_1" type="cylinder" pos="-7 3 0.3" size="0.5 0.3"/>
    <geom name="obstacle_rock_2" type="box" pos="7 -4 0.3" size="0.8 0.4 0.3" euler="0 0 30"/>
    <geom name="obstacle_rock_3" type="cylinder" pos="-6 -6 0.3" size="0.4 0.3"/>
  </worldbody>
</mujoco>
