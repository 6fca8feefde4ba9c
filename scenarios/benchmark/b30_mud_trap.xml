<!--
  Benchmark b30_mud_trap, hand-made: a 12 m field of deep mud (C_t 0.3) lies across the
  straight line start -> goal. It looks like the short way; the UGV alone, which cannot
  tell mud from floor, drives straight through it at a crawl. The dry way round its north
  end is 3-4 m longer and far quicker. Rocks the LiDAR sees stand round the field.
-->
<mujoco model="b30_mud_trap">
  <custom>
    <numeric name="ct_mud_field" data="0.3"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="15 10 0.1"/>
    <site name="start" pos="-13.5 0 0"/>
    <site name="goal" pos="13.5 0 0"/>
    <geom name="mud_field" type="box" pos="0 -1 0.003" size="6 5.5 0.003"/>
    <geom name="obstacle_rock_1" type="cylinder" pos="-8 -6 0.3" size="0.6 0.3"/>
    <geom name="obstacle_rock_2" type="box" pos="0 7.5 0.3" size="1.0 0.4 0.3" euler="0 0 15"/>
    <geom name="obstacle_rock_3" type="cylinder" pos="9 -5 0.3" size="0.5 0.3"/>
    <geom name="obstacle_rock_4" type="box" pos="-9 6 0.3" size="0.7 0.5 0.3" euler="0 0 -40"/>
  </worldbody>
</mujoco>
