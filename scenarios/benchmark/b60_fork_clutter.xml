<!--
  Benchmark b60_fork_clutter, hand-made, 60 x 40 m: a block 20 m long across the straight
  line start -> goal splits the way into two 3 m corridors. The goal lies north of the
  line's middle, so the northern corridor looks shorter, but a wall closes it 16 m in;
  the southern corridor runs through. West of the fork a forest of pillars on a staggered
  3 m lattice (gaps of at least 2 m) hides the block from far off.
-->
<mujoco model="b60_fork_clutter">
  <worldbody>
    <geom name="floor" type="plane" size="30 20 0.1"/>
    <site name="start" pos="-28 2 0"/>
    <site name="goal" pos="28 2 0"/>
    <geom name="obstacle_split" type="box" pos="8 0 0.3" size="10 2 0.3"/>
    <geom name="obstacle_bank_north" type="box" pos="8 12.5 0.3" size="10 7.5 0.3"/>
    <geom name="obstacle_bank_south" type="box" pos="8 -12.5 0.3" size="10 7.5 0.3"/>
    <geom name="obstacle_plug" type="box" pos="14 3.5 0.3" size="0.15 1.6 0.3"/>
    <geom name="obstacle_pillar_01" type="cylinder" pos="-20 -6 0.3" size="0.4 0.3"/>
    <geom name="obstacle_pillar_02" type="cylinder" pos="-20 0 0.3" size="0.4 0.3"/>
    <geom name="obstacle_pillar_03" type="cylinder" pos="-20 6 0.3" size="0.4 0.3"/>
    <geom name="obstacle_pillar_04" type="cylinder" pos="-17 -3 0.3" size="0.5 0.3"/>
    <geom name="obstacle_pillar_05" type="cylinder" pos="-17 3 0.3" size="0.5 0.3"/>
    <geom name="obstacle_pillar_06" type="cylinder" pos="-14 -6 0.3" size="0.4 0.3"/>
    <geom name="obstacle_pillar_07" type="cylinder" pos="-14 0 0.3" size="0.4 0.3"/>
    <geom name="obstacle_pillar_08" type="cylinder" pos="-14 6 0.3" size="0.4 0.3"/>
    <geom name="obstacle_pillar_09" type="cylinder" pos="-11 -3 0.3" size="0.5 0.3"/>
    <geom name="obstacle_pillar_10" type="cylinder" pos="-11 3 0.3" size="0.5 0.3"/>
    <geom name="obstacle_pillar_11" type="cylinder" pos="-8 -6 0.3" size="0.4 0.3"/>
    <geom name="obstacle_pillar_12" type="cylinder" pos="-8 0 0.3" size="0.4 0.3"/>
    <geom name="obstacle_pillar_13" type="cylinder" pos="-8 6 0.3" size="0.4 0.3"/>
    <geom name="obstacle_pillar_14" type="cylinder" pos="-5 -3 0.3" size="0.5 0.3"/>
    <geom name="obstacle_pillar_15" type="cylinder" pos="-5 3 0.3" size="0.5 0.3"/>
    <geom name="obstacle_pillar_16" type="cylinder" pos="24 -6 0.3" size="0.5 0.3"/>
    <geom name="obstacle_pillar_17" type="cylinder" pos="24 8 0.3" size="0.5 0.3"/>
  </worldbody>
</mujoco>
