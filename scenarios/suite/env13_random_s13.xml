<!--
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=13, size=(16, 10), n_obstacles=10, n_mud=3, n_water=1, name='env13_random_s13')
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
-->
<mujoco model="env13_random_s13">
  <custom>
    <numeric name="ct_mud_01" data="0.30"/>
    <numeric name="ct_mud_02" data="0.63"/>
    <numeric name="ct_mud_03" data="0.47"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="8.00 5.00 0.1"/>
    <site name="start" pos="-6.59 2.13 0" euler="0 0 -15.1"/>
    <site name="goal" pos="6.63 -1.43 0"/>
    <geom name="obstacle_01" type="box" pos="3.65 -0.27 0.300" size="1.38 0.49 0.300" euler="0 0 51.5"/>
    <geom name="obstacle_02" type="cylinder" pos="-6.68 -0.62 0.300" size="0.36 0.300"/>
    <geom name="obstacle_03" type="box" pos="0.59 0.89 0.300" size="0.91 0.17 0.300" euler="0 0 133.1"/>
    <geom name="obstacle_04" type="cylinder" pos="-6.82 4.58 0.300" size="0.38 0.300"/>
    <geom name="obstacle_05" type="cylinder" pos="-0.35 -3.75 0.300" size="0.50 0.300"/>
    <geom name="obstacle_06" type="cylinder" pos="0.83 4.28 0.300" size="0.55 0.300"/>
    <geom name="obstacle_07" type="cylinder" pos="-3.72 0.30 0.300" size="0.26 0.300"/>
    <geom name="obstacle_08" type="box" pos="6.53 1.00 0.300" size="1.23 0.21 0.300" euler="0 0 57.7"/>
    <geom name="obstacle_09" type="box" pos="-1.20 -0.39 0.300" size="0.25 0.28 0.300" euler="0 0 148.8"/>
    <geom name="obstacle_10" type="box" pos="2.97 3.37 0.300" size="1.19 0.32 0.300" euler="0 0 96.2"/>
    <geom name="mud_01" type="box" pos="-1.45 2.30 0.003" size="1.28 0.56 0.003" euler="0 0 93.6"/>
    <geom name="mud_02" type="cylinder" pos="1.20 -1.44 0.003" size="0.87 0.003"/>
    <geom name="mud_03" type="cylinder" pos="-2.92 4.05 0.003" size="0.84 0.003"/>
    <geom name="water_01" type="cylinder" pos="-2.86 1.91 0.003" size="0.46 0.003"/>
  </worldbody>
</mujoco>
