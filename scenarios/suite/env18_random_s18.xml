<!--
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=18, size=(16, 10), n_obstacles=12, n_mud=2, n_water=2, name='env18_random_s18')
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
-->
<mujoco model="env18_random_s18">
  <custom>
    <numeric name="ct_mud_01" data="0.59"/>
    <numeric name="ct_mud_02" data="0.55"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="8.00 5.00 0.1"/>
    <site name="start" pos="-6.92 1.30 0" euler="0 0 -15.3"/>
    <site name="goal" pos="7.00 -2.50 0"/>
    <geom name="obstacle_01" type="box" pos="1.02 1.44 0.300" size="0.82 0.19 0.300" euler="0 0 56.4"/>
    <geom name="obstacle_02" type="cylinder" pos="6.52 3.89 0.300" size="0.21 0.300"/>
    <geom name="obstacle_03" type="cylinder" pos="2.76 1.25 0.300" size="0.25 0.300"/>
    <geom name="obstacle_04" type="box" pos="0.81 1.08 0.300" size="0.70 0.46 0.300" euler="0 0 71.4"/>
    <geom name="obstacle_05" type="cylinder" pos="-2.72 1.26 0.300" size="0.25 0.300"/>
    <geom name="obstacle_06" type="box" pos="1.65 -2.20 0.300" size="0.45 0.29 0.300" euler="0 0 126.5"/>
    <geom name="obstacle_07" type="box" pos="-4.57 -2.75 0.300" size="0.23 0.20 0.300" euler="0 0 135.3"/>
    <geom name="obstacle_08" type="box" pos="-2.43 -1.55 0.300" size="1.42 0.48 0.300" euler="0 0 167.8"/>
    <geom name="obstacle_09" type="box" pos="2.61 4.23 0.300" size="0.86 0.27 0.300" euler="0 0 3.6"/>
    <geom name="obstacle_10" type="cylinder" pos="4.66 1.71 0.300" size="0.31 0.300"/>
    <geom name="obstacle_11" type="box" pos="0.68 0.74 0.300" size="0.62 0.19 0.300" euler="0 0 27.5"/>
    <geom name="obstacle_12" type="cylinder" pos="-2.35 1.32 0.300" size="0.40 0.300"/>
    <geom name="mud_01" type="cylinder" pos="-1.17 0.81 0.003" size="0.77 0.003"/>
    <geom name="mud_02" type="box" pos="-5.71 0.12 0.003" size="0.87 0.81 0.003" euler="0 0 40.5"/>
    <geom name="water_01" type="box" pos="-5.54 3.51 0.003" size="0.86 0.43 0.003" euler="0 0 103.6"/>
    <geom name="water_02" type="cylinder" pos="4.00 -2.31 0.003" size="0.75 0.003"/>
  </worldbody>
</mujoco>
