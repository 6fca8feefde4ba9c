<!--
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=19, size=(16, 10), n_obstacles=6, n_mud=4, n_water=0, name='env19_random_s19')
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
-->
<mujoco model="env19_random_s19">
  <custom>
    <numeric name="ct_mud_01" data="0.39"/>
    <numeric name="ct_mud_02" data="0.74"/>
    <numeric name="ct_mud_03" data="0.43"/>
    <numeric name="ct_mud_04" data="0.32"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="8.00 5.00 0.1"/>
    <site name="start" pos="-6.91 2.56 0" euler="0 0 -20.5"/>
    <site name="goal" pos="7.01 -2.64 0"/>
    <geom name="obstacle_01" type="box" pos="3.49 2.81 0.300" size="0.61 0.47 0.300" euler="0 0 167.1"/>
    <geom name="obstacle_02" type="cylinder" pos="-1.44 1.13 0.300" size="0.45 0.300"/>
    <geom name="obstacle_03" type="cylinder" pos="-0.93 1.46 0.300" size="0.22 0.300"/>
    <geom name="obstacle_04" type="cylinder" pos="2.19 -0.97 0.300" size="0.42 0.300"/>
    <geom name="obstacle_05" type="cylinder" pos="-1.11 -3.71 0.300" size="0.40 0.300"/>
    <geom name="obstacle_06" type="box" pos="0.13 -4.63 0.300" size="0.32 0.17 0.300" euler="0 0 148.9"/>
    <geom name="mud_01" type="cylinder" pos="0.70 -0.35 0.003" size="0.58 0.003"/>
    <geom name="mud_02" type="cylinder" pos="-4.67 -1.12 0.003" size="1.08 0.003"/>
    <geom name="mud_03" type="box" pos="3.82 0.70 0.003" size="0.84 0.80 0.003" euler="0 0 93.1"/>
    <geom name="mud_04" type="cylinder" pos="-3.53 2.84 0.003" size="1.00 0.003"/>
  </worldbody>
</mujoco>
