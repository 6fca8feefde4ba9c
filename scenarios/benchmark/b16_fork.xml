<!--
  Benchmark b16_fork, hand-made: a copy of suite env09 (after Fig. 5(a)).
  Suite env09, hand-made (after Fig. 5(a)): a block square across the straight line splits
  the way into two 1.5 m corridors of equal length, so a UGV meeting it head-on may turn
  either way. Past the northern corridor a baffle wall stands across the way to the goal,
  so the northern branch is longer; the southern branch runs straight on to the goal.
-->
<mujoco model="b16_fork">
  <worldbody>
    <geom name="floor" type="plane" size="8 5 0.1"/>
    <site name="start" pos="-6.5 0 0"/>
    <site name="goal" pos="6.5 0 0"/>
    <geom name="obstacle_split" type="box" pos="1 0 0.3" size="1.5 1.0 0.3"/>
    <geom name="obstacle_bank_north" type="box" pos="1 3.75 0.3" size="1.5 1.25 0.3"/>
    <geom name="obstacle_bank_south" type="box" pos="1 -3.75 0.3" size="1.5 1.25 0.3"/>
    <geom name="obstacle_baffle" type="box" pos="3.5 1.2 0.3" size="0.15 2.0 0.3"/>
  </worldbody>
</mujoco>
