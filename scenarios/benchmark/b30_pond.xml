<!--
  Benchmark b30_pond, hand-made: a copy of scenarios/large/arena30x20_pond.xml.
  A 30 x 20 m arena of walls, a mud field and a pond, as in the issue that asked for
  routes that stay good on large arenas: the straight line start -> goal crosses a long
  north-south wall with a gap at its north end, then a pond invisible to the UGV, then a
  mud field (C_t 0.4) that reaches across the south half. A second wall east of the pond
  leaves a dry corridor round the pond's north side or through the mud's edge.
-->
<mujoco model="b30_pond">
  <custom>
    <numeric name="ct_mud_field" data="0.4"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="15 10 0.1"/>
    <site name="start" pos="-13.5 0 0"/>
    <site name="goal" pos="13.5 0 0"/>
    <!-- the first wall: closed from the south edge to 4 m north of the line -->
    <geom name="obstacle_wall_west" type="box" pos="-7 -3 0.3" size="0.1 7 0.3"/>
    <!-- the pond, on the line from start to goal beyond the wall's gap -->
    <geom name="water_pond" type="box" pos="0 1 0.003" size="2.5 3 0.003"/>
    <!-- the second wall, from the north edge down to the pond's latitude -->
    <geom name="obstacle_wall_east" type="box" pos="5 6 0.3" size="0.1 4 0.3"/>
    <!-- the mud field, south and east of the pond -->
    <geom name="mud_field" type="box" pos="7 -4 0.002" size="4 4 0.002"/>
    <!-- clutter the LiDAR sees -->
    <geom name="obstacle_crate_a" type="box" pos="-10 5 0.3" size="0.6 0.6 0.3"/>
    <geom name="obstacle_crate_b" type="box" pos="10 3 0.3" size="0.5 0.8 0.3" euler="0 0 25"/>
    <geom name="obstacle_pillar" type="cylinder" pos="-3 -5 0.3" size="0.4 0.3"/>
  </worldbody>
</mujoco>
