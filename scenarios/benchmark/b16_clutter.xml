<!--
  Benchmark b16_clutter, hand-made: a copy of suite env10.
  Suite env10, hand-made: a forest of pillars on a staggered 1.8 m lattice (gaps of at least
  1 m) with two mud patches and two small pools among them; one patch of deep mud
  (C_t 0.45) and one pool lie on the straight line start -> goal. The LiDAR sees only the
  nearest pillars, so the UGV alone weaves on and drives over the mud and into the pool.
-->
<mujoco model="b16_clutter">
  <custom>
    <numeric name="ct_mud_west" data="0.45"/>
    <numeric name="ct_mud_east" data="0.7"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="8 5 0.1"/>
    <site name="start" pos="-6.5 0 0"/>
    <site name="goal" pos="6.5 0 0"/>
    <geom name="mud_west" type="cylinder" pos="-1.3 -0.6 0.003" size="1.1 0.003"/>
    <geom name="mud_east" type="cylinder" pos="2.7 2.0 0.003" size="1.0 0.003"/>
    <geom name="water_north" type="cylinder" pos="0.6 2.6 0.003" size="0.8 0.003"/>
    <geom name="water_line" type="cylinder" pos="2.7 0 0.003" size="0.5 0.003"/>
    <geom name="obstacle_pillar_01" type="cylinder" pos="-4.5 -3.6 0.3" size="0.25 0.3"/>
    <geom name="obstacle_pillar_02" type="cylinder" pos="-2.7 -3.6 0.3" size="0.25 0.3"/>
    <geom name="obstacle_pillar_03" type="cylinder" pos="-0.9 -3.6 0.3" size="0.25 0.3"/>
    <geom name="obstacle_pillar_04" type="cylinder" pos="0.9 -3.6 0.3" size="0.25 0.3"/>
    <geom name="obstacle_pillar_05" type="cylinder" pos="2.7 -3.6 0.3" size="0.25 0.3"/>
    <geom name="obstacle_pillar_06" type="cylinder" pos="4.5 -3.6 0.3" size="0.25 0.3"/>
    <geom name="obstacle_pillar_07" type="cylinder" pos="-3.6 -1.8 0.3" size="0.30 0.3"/>
    <geom name="obstacle_pillar_08" type="cylinder" pos="0.0 -1.8 0.3" size="0.30 0.3"/>
    <geom name="obstacle_pillar_09" type="cylinder" pos="1.8 -1.8 0.3" size="0.30 0.3"/>
    <geom name="obstacle_pillar_10" type="cylinder" pos="3.6 -1.8 0.3" size="0.30 0.3"/>
    <geom name="obstacle_pillar_11" type="cylinder" pos="-4.5 0.0 0.3" size="0.35 0.3"/>
    <geom name="obstacle_pillar_12" type="cylinder" pos="0.9 0.0 0.3" size="0.35 0.3"/>
    <geom name="obstacle_pillar_13" type="cylinder" pos="4.5 0.0 0.3" size="0.35 0.3"/>
    <geom name="obstacle_pillar_14" type="cylinder" pos="-3.6 1.8 0.3" size="0.25 0.3"/>
    <geom name="obstacle_pillar_15" type="cylinder" pos="-1.8 1.8 0.3" size="0.25 0.3"/>
    <geom name="obstacle_pillar_16" type="cylinder" pos="-4.5 3.6 0.3" size="0.30 0.3"/>
    <geom name="obstacle_pillar_17" type="cylinder" pos="-2.7 3.6 0.3" size="0.30 0.3"/>
    <geom name="obstacle_pillar_18" type="cylinder" pos="-0.9 3.6 0.3" size="0.30 0.3"/>
    <geom name="obstacle_pillar_19" type="cylinder" pos="2.7 3.6 0.3" size="0.30 0.3"/>
    <geom name="obstacle_pillar_20" type="cylinder" pos="4.5 3.6 0.3" size="0.30 0.3"/>
  </worldbody>
</mujoco>
