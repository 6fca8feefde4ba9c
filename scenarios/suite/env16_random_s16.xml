<!--
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=16, size=(16, 10), n_obstacles=8, n_mud=3, n_water=2, name='env16_random_s16')
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
-->
<mujoco model="env16_random_s16">
  <custom>
    <numeric name="ct_mud_01" data="0.57"/>
    <numeric name="ct_mud_02" data="0.70"/>
    <numeric name="ct_mud_03" data="0.43"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="8.00 5.00 0.1"/>
    <site name="start" pos="-6.80 -0.42 0" euler="0 0 -2.0"/>
    <site name="goal" pos="7.13 -0.91 0"/>
    <geom name="obstacle_01" type="cylinder" pos="-7.65 3.75 0.300" size="0.22 0.300"/>
    <geom name="obstacle_02" type="box" pos="-5.04 1.96 0.300" size="1.10 0.49 0.300" euler="0 0 177.3"/>
    <geom name="obstacle_03" type="box" pos="-5.38 -1.05 0.300" size="1.44 0.25 0.300" euler="0 0 101.0"/>
    <geom name="obstacle_04" type="cylinder" pos="1.31 -4.23 0.300" size="0.47 0.300"/>
    <geom name="obstacle_05" type="box" pos="1.94 -1.29 0.300" size="1.11 0.37 0.300" euler="0 0 116.8"/>
    <geom name="obstacle_06" type="box" pos="4.84 1.67 0.300" size="0.61 0.38 0.300" euler="0 0 25.9"/>
    <geom name="obstacle_07" type="cylinder" pos="-2.37 -0.70 0.300" size="0.40 0.300"/>
    <geom name="obstacle_08" type="box" pos="0.49 -0.45 0.300" size="1.08 0.26 0.300" euler="0 0 178.6"/>
    <geom name="mud_01" type="cylinder" pos="-2.60 3.10 0.003" size="1.18 0.003"/>
    <geom name="mud_02" type="cylinder" pos="6.85 -3.76 0.003" size="0.98 0.003"/>
    <geom name="mud_03" type="box" pos="3.86 2.95 0.003" size="1.05 1.16 0.003" euler="0 0 115.1"/>
    <geom name="water_01" type="cylinder" pos="0.02 -2.15 0.003" size="0.45 0.003"/>
    <geom name="water_02" type="cylinder" pos="-3.09 -3.77 0.003" size="0.89 0.003"/>
  </worldbody>
</mujoco>
