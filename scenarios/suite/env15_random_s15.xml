<!--
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=15, size=(16, 10), n_obstacles=14, n_mud=1, n_water=1, name='env15_random_s15')
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
-->
<mujoco model="env15_random_s15">
  <custom>
    <numeric name="ct_mud_01" data="0.59"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="8.00 5.00 0.1"/>
    <site name="start" pos="-6.72 1.89 0" euler="0 0 -18.7"/>
    <site name="goal" pos="6.96 -2.73 0"/>
    <geom name="obstacle_01" type="box" pos="4.23 2.83 0.300" size="0.96 0.24 0.300" euler="0 0 144.0"/>
    <geom name="obstacle_02" type="box" pos="1.13 -2.11 0.300" size="0.67 0.21 0.300" euler="0 0 46.9"/>
    <geom name="obstacle_03" type="box" pos="-3.81 0.41 0.300" size="0.74 0.46 0.300" euler="0 0 16.0"/>
    <geom name="obstacle_04" type="box" pos="4.39 3.69 0.300" size="0.64 0.45 0.300" euler="0 0 74.4"/>
    <geom name="obstacle_05" type="box" pos="-0.68 -2.99 0.300" size="0.70 0.17 0.300" euler="0 0 124.8"/>
    <geom name="obstacle_06" type="box" pos="0.31 1.09 0.300" size="0.47 0.29 0.300" euler="0 0 47.0"/>
    <geom name="obstacle_07" type="cylinder" pos="5.26 0.85 0.300" size="0.47 0.300"/>
    <geom name="obstacle_08" type="box" pos="-3.78 -3.36 0.300" size="0.80 0.40 0.300" euler="0 0 133.9"/>
    <geom name="obstacle_09" type="cylinder" pos="-1.90 1.42 0.300" size="0.52 0.300"/>
    <geom name="obstacle_10" type="box" pos="1.50 -1.76 0.300" size="1.01 0.37 0.300" euler="0 0 165.3"/>
    <geom name="obstacle_11" type="box" pos="-0.92 2.07 0.300" size="0.95 0.18 0.300" euler="0 0 45.7"/>
    <geom name="obstacle_12" type="box" pos="-3.41 3.40 0.300" size="1.15 0.28 0.300" euler="0 0 98.0"/>
    <geom name="obstacle_13" type="cylinder" pos="2.04 0.58 0.300" size="0.23 0.300"/>
    <geom name="obstacle_14" type="box" pos="2.79 -3.02 0.300" size="0.66 0.48 0.300" euler="0 0 158.0"/>
    <geom name="mud_01" type="cylinder" pos="3.19 -0.53 0.003" size="0.69 0.003"/>
    <geom name="water_01" type="cylinder" pos="-1.84 -0.92 0.003" size="0.76 0.003"/>
  </worldbody>
</mujoco>
