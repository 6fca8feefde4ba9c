<!--
  Suite env03, hand-made: a long wall from the south wall to 2 m short of the north wall
  stands across the route. The UGV alone runs into it and may search south first, where it
  is closed; the only way is the 2 m gap at the north end. The UAV can find the gap early.
-->
<mujoco model="env03_long_wall">
  <worldbody>
    <geom name="floor" type="plane" size="8 5 0.1"/>
    <site name="start" pos="-6.5 -2 0"/>
    <site name="goal" pos="6.5 -2 0"/>
    <geom name="obstacle_wall" type="box" pos="0.5 -1.0 0.3" size="0.15 4.0 0.3"/>
    <geom name="obstacle_rock_1" type="cylinder" pos="-3.0 -3.5 0.3" size="0.5 0.3"/>
    <geom name="obstacle_rock_2" type="box" pos="-2.5 1.5 0.3" size="0.6 0.3 0.3" euler="0 0 30"/>
    <geom name="obstacle_rock_3" type="box" pos="3.5 0.8 0.3" size="0.5 0.5 0.3" euler="0 0 15"/>
    <geom name="obstacle_rock_4" type="cylinder" pos="4.0 -3.8 0.3" size="0.4 0.3"/>
  </worldbody>
</mujoco>
