<!--
  Benchmark b60_river, hand-made, 60 x 40 m: a river of water runs north-south across the
  whole arena east of the middle, on the straight line start -> goal. It can be crossed on
  a 4 m band of mud (C_t 0.6) 5 m south of the line, the shortcut, or on a dry bridge by
  the north wall, far round. West of the river a field of deep mud (C_t 0.35) lies on the
  line, a trap the dry ground north of it avoids. The UGV alone, blind to water and mud,
  crawls through the field and drives into the river.
-->
<mujoco model="b60_river">
  <custom>
    <numeric name="ct_mud_ford" data="0.6"/>
    <numeric name="ct_mud_field" data="0.35"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="30 20 0.1"/>
    <site name="start" pos="-28 -2 0"/>
    <site name="goal" pos="28 -2 0"/>
    <!-- the river, x 6 to 9: water from the south wall to y = -9, mud to y = -5, water to
         y = 16, and the dry bridge y = 16 to 20 -->
    <geom name="water_river_south" type="box" pos="7.5 -14.5 0.003" size="1.5 5.5 0.003"/>
    <geom name="mud_ford" type="box" pos="7.5 -7 0.003" size="1.5 2 0.003"/>
    <geom name="water_river_north" type="box" pos="7.5 5.5 0.003" size="1.5 10.5 0.003"/>
    <!-- the mud field on the line, west of the river -->
    <geom name="mud_field" type="box" pos="-10 -4 0.003" size="5 6 0.003"/>
    <geom name="obstacle_rock_1" type="cylinder" pos="-20 5 0.3" size="0.6 0.3"/>
    <geom name="obstacle_rock_2" type="box" pos="0 10 0.3" size="1.2 0.5 0.3" euler="0 0 -20"/>
    <geom name="obstacle_rock_3" type="cylinder" pos="18 -8 0.3" size="0.5 0.3"/>
    <geom name="obstacle_rock_4" type="box" pos="20 6 0.3" size="0.8 0.6 0.3" euler="0 0 35"/>
    <geom name="obstacle_rock_5" type="cylinder" pos="-2 -14 0.3" size="0.5 0.3"/>
  </worldbody>
</mujoco>
