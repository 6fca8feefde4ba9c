<!--
  Suite env01, hand-made: an open field with a few scattered pillars, one of them on the
  straight line start -> goal. Nothing is hidden from the UGV's LiDAR for long, so the UGV
  alone is close to the ideal; the baseline where the UAV has little to add.
-->
<mujoco model="env01_open_field">
  <worldbody>
    <geom name="floor" type="plane" size="8 5 0.1"/>
    <site name="start" pos="-6.5 -1 0" euler="0 0 11"/>
    <site name="goal" pos="6.5 1.5 0"/>
    <geom name="obstacle_pillar_1" type="cylinder" pos="-3 1.2 0.3" size="0.4 0.3"/>
    <geom name="obstacle_pillar_2" type="cylinder" pos="0 -1.5 0.3" size="0.5 0.3"/>
    <geom name="obstacle_pillar_3" type="cylinder" pos="1.5 0.6 0.3" size="0.35 0.3"/>
    <geom name="obstacle_pillar_4" type="cylinder" pos="4 -0.5 0.3" size="0.45 0.3"/>
    <geom name="obstacle_pillar_5" type="cylinder" pos="-1.2 3 0.3" size="0.3 0.3"/>
    <geom name="obstacle_pillar_6" type="cylinder" pos="3 3.5 0.3" size="0.4 0.3"/>
    <geom name="obstacle_pillar_7" type="cylinder" pos="-4.5 -3.2 0.3" size="0.35 0.3"/>
  </worldbody>
</mujoco>
