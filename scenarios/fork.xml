<!--
  Paper Fig. 5(a), a fork: a long block stands square across the straight line start -> goal
  and, with a block along each wall, splits the way into two corridors 1.1 m wide and of the
  same length, north and south of it. A UGV that meets the block head-on may turn either
  way. Mud (C_t 0.4) floors 3 m of the southern corridor's 4 m, so the northern one is
  clearly better: the UAV, seeing the virtual particles split at the fork, must scout a
  branch and make the UGV take the one it scouted.
-->
<mujoco model="fork">
  <custom>
    <numeric name="ct_mud_fork_south" data="0.4"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="8 5 0.1"/>
    <site name="start" pos="-6.5 0 0"/>
    <site name="goal" pos="6.5 0 0"/>
    <!-- the splitting block, centred on the straight line -->
    <geom name="obstacle_split" type="box" pos="1 0 0.3" size="2.0 1.5 0.3"/>
    <!-- the blocks along the north and south walls that bound the two branches -->
    <geom name="obstacle_bank_north" type="box" pos="1 3.8 0.3" size="2.0 1.2 0.3"/>
    <geom name="obstacle_bank_south" type="box" pos="1 -3.8 0.3" size="2.0 1.2 0.3"/>
    <!-- mud along the middle of the southern branch -->
    <geom name="mud_fork_south" type="box" pos="1 -2.05 0.003" size="1.5 0.55 0.003"/>
  </worldbody>
</mujoco>
