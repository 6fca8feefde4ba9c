<!--
  Benchmark b16_river_bridge, hand-made: a copy of suite env05.
  Suite env05, hand-made: a river of water runs north-south across the whole arena; the
  only dry crossing is a 1.4 m bridge of land near the north wall. The UGV alone, blind to
  water, drives straight into the river; the UAV must find the bridge and reroute it.
-->
<mujoco model="b16_river_bridge">
  <worldbody>
    <geom name="floor" type="plane" size="8 5 0.1"/>
    <site name="start" pos="-6.5 -1 0"/>
    <site name="goal" pos="6.5 -1 0"/>
    <geom name="water_river_south" type="box" pos="0.5 -1.35 0.003" size="0.6 3.65 0.003"/>
    <geom name="water_river_north" type="box" pos="0.5 4.35 0.003" size="0.6 0.65 0.003"/>
    <geom name="obstacle_rock_1" type="cylinder" pos="-2.0 1.2 0.3" size="0.4 0.3"/>
    <geom name="obstacle_rock_2" type="box" pos="3.2 1.5 0.3" size="0.6 0.3 0.3" euler="0 0 -35"/>
    <geom name="obstacle_rock_3" type="cylinder" pos="-3.5 -3.5 0.3" size="0.5 0.3"/>
  </worldbody>
</mujoco>
