<!--
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=14, size=(16, 10), n_obstacles=6, n_mud=2, n_water=3, name='env14_random_s14')
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
-->
<mujoco model="env14_random_s14">
  <custom>
    <numeric name="ct_mud_01" data="0.46"/>
    <numeric name="ct_mud_02" data="0.46"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="8.00 5.00 0.1"/>
    <site name="start" pos="-6.62 -0.83 0" euler="0 0 12.6"/>
    <site name="goal" pos="6.71 2.16 0"/>
    <geom name="obstacle_01" type="cylinder" pos="0.77 2.62 0.300" size="0.39 0.300"/>
    <geom name="obstacle_02" type="cylinder" pos="3.94 -4.36 0.300" size="0.49 0.300"/>
    <geom name="obstacle_03" type="cylinder" pos="0.11 -2.71 0.300" size="0.59 0.300"/>
    <geom name="obstacle_04" type="box" pos="3.24 0.33 0.300" size="1.40 0.41 0.300" euler="0 0 175.9"/>
    <geom name="obstacle_05" type="cylinder" pos="6.76 -1.56 0.300" size="0.27 0.300"/>
    <geom name="obstacle_06" type="box" pos="3.75 0.95 0.300" size="0.96 0.50 0.300" euler="0 0 161.4"/>
    <geom name="mud_01" type="box" pos="-2.36 -1.07 0.003" size="0.94 1.03 0.003" euler="0 0 121.7"/>
    <geom name="mud_02" type="box" pos="2.17 -1.94 0.003" size="0.59 1.06 0.003" euler="0 0 149.5"/>
    <geom name="water_01" type="box" pos="-3.81 1.12 0.003" size="0.55 0.98 0.003" euler="0 0 125.5"/>
    <geom name="water_02" type="box" pos="-0.74 0.72 0.003" size="0.47 0.46 0.003" euler="0 0 56.5"/>
    <geom name="water_03" type="cylinder" pos="4.58 -2.14 0.003" size="0.83 0.003"/>
  </worldbody>
</mujoco>
