<!--
  Suite env04, hand-made: three walls leave 2.4 m gaps at alternate ends (north, south,
  north), so the only way to the goal zigzags through all three. Mild mud (C_t 0.7) lies
  across the middle bay. The UGV alone keeps meeting walls it could not see past.
-->
<mujoco model="env04_zigzag">
  <custom>
    <numeric name="ct_mud_bay" data="0.7"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="8 5 0.1"/>
    <site name="start" pos="-6.5 -3 0"/>
    <site name="goal" pos="6.5 -3 0"/>
    <geom name="obstacle_wall_1" type="box" pos="-3.5 -1.2 0.3" size="0.15 3.8 0.3"/>
    <geom name="obstacle_wall_2" type="box" pos="0.5 1.2 0.3" size="0.15 3.8 0.3"/>
    <geom name="obstacle_wall_3" type="box" pos="4.0 -1.2 0.3" size="0.15 3.8 0.3"/>
    <geom name="mud_bay" type="box" pos="-1.5 0 0.003" size="1.6 0.9 0.003" euler="0 0 -50"/>
  </worldbody>
</mujoco>
