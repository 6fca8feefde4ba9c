<!--
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=11, size=(16, 10), n_obstacles=8, n_mud=2, n_water=2, name='env11_random_s11')
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
-->
<mujoco model="env11_random_s11">
  <custom>
    <numeric name="ct_mud_01" data="0.76"/>
    <numeric name="ct_mud_02" data="0.52"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="8.00 5.00 0.1"/>
    <site name="start" pos="-7.11 0.00 0" euler="0 0 -11.5"/>
    <site name="goal" pos="6.78 -2.83 0"/>
    <geom name="obstacle_01" type="box" pos="3.15 -3.40 0.300" size="1.43 0.37 0.300" euler="0 0 66.4"/>
    <geom name="obstacle_02" type="box" pos="2.61 -2.25 0.300" size="1.22 0.38 0.300" euler="0 0 92.2"/>
    <geom name="obstacle_03" type="cylinder" pos="-4.24 3.02 0.300" size="0.25 0.300"/>
    <geom name="obstacle_04" type="cylinder" pos="-3.57 -4.17 0.300" size="0.37 0.300"/>
    <geom name="obstacle_05" type="cylinder" pos="1.10 -2.58 0.300" size="0.29 0.300"/>
    <geom name="obstacle_06" type="box" pos="-2.75 -1.36 0.300" size="1.38 0.39 0.300" euler="0 0 61.1"/>
    <geom name="obstacle_07" type="cylinder" pos="-0.54 -3.73 0.300" size="0.28 0.300"/>
    <geom name="obstacle_08" type="box" pos="-1.75 -0.40 0.300" size="1.31 0.23 0.300" euler="0 0 56.7"/>
    <geom name="mud_01" type="cylinder" pos="-0.72 -0.72 0.003" size="0.60 0.003"/>
    <geom name="mud_02" type="box" pos="-2.15 -3.46 0.003" size="0.60 0.93 0.003" euler="0 0 145.7"/>
    <geom name="water_01" type="cylinder" pos="3.08 2.81 0.003" size="0.49 0.003"/>
    <geom name="water_02" type="box" pos="-0.06 3.81 0.003" size="1.28 0.56 0.003" euler="0 0 16.4"/>
  </worldbody>
</mujoco>
