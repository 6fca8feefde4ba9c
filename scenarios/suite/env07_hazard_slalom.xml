<!--
  Suite env07, hand-made: a slalom. A pool closed off to the north by a block, then a wall
  open only at its north end, then a round pool closed off to the south by a block: the
  safe route goes south of the first pool, north round the wall and north of the second
  pool. The UGV alone drives straight into the first pool.
-->
<mujoco model="env07_hazard_slalom">
  <worldbody>
    <geom name="floor" type="plane" size="8 5 0.1"/>
    <site name="start" pos="-6.5 0 0"/>
    <site name="goal" pos="6.5 0 0"/>
    <geom name="water_first" type="box" pos="-3.0 1.0 0.003" size="0.7 2.2 0.003"/>
    <geom name="obstacle_first_north" type="box" pos="-3.0 4.1 0.3" size="0.4 0.9 0.3"/>
    <geom name="obstacle_wall" type="box" pos="0.5 -1.5 0.3" size="0.2 3.5 0.3"/>
    <geom name="water_second" type="cylinder" pos="3.5 -0.5 0.003" size="1.3 0.003"/>
    <geom name="obstacle_second_south" type="box" pos="3.5 -3.5 0.3" size="0.4 1.5 0.3"/>
  </worldbody>
</mujoco>
