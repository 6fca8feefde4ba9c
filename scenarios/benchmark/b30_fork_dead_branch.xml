<!--
  Benchmark b30_fork_dead_branch, hand-made (a fork, after Fig. 5(a), at 30 x 20 m): a
  12 m block across the straight line start -> goal splits the way into two 2 m corridors.
  The goal lies a little north, so the northern corridor looks shorter, but a wall closes
  it 10 m in; the southern corridor runs through. The UGV alone, seeing 2 m, takes the
  northern branch and must come back.
-->
<mujoco model="b30_fork_dead_branch">
  <worldbody>
    <geom name="floor" type="plane" size="15 10 0.1"/>
    <site name="start" pos="-13.5 1.5 0"/>
    <site name="goal" pos="13.5 1.5 0"/>
    <geom name="obstacle_split" type="box" pos="3 0 0.3" size="6 1.5 0.3"/>
    <geom name="obstacle_bank_north" type="box" pos="3 6.75 0.3" size="6 3.25 0.3"/>
    <geom name="obstacle_bank_south" type="box" pos="3 -6.75 0.3" size="6 3.25 0.3"/>
    <!-- the wall that closes the northern corridor, out of the LiDAR's reach from its mouth -->
    <geom name="obstacle_plug" type="box" pos="7 2.5 0.3" size="0.15 1.1 0.3"/>
    <geom name="obstacle_rock_1" type="cylinder" pos="-8 -3 0.3" size="0.5 0.3"/>
    <geom name="obstacle_rock_2" type="cylinder" pos="11 -2 0.3" size="0.4 0.3"/>
  </worldbody>
</mujoco>
