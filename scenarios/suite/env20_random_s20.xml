<!--
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=20, size=(20, 12), n_obstacles=16, n_mud=2, n_water=3, name='env20_random_s20')
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
-->
<mujoco model="env20_random_s20">
  <custom>
    <numeric name="ct_mud_01" data="0.76"/>
    <numeric name="ct_mud_02" data="0.41"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="10.00 6.00 0.1"/>
    <site name="start" pos="-9.00 -0.28 0" euler="0 0 1.4"/>
    <site name="goal" pos="9.11 0.16 0"/>
    <geom name="obstacle_01" type="cylinder" pos="-8.57 -4.81 0.300" size="0.48 0.300"/>
    <geom name="obstacle_02" type="box" pos="2.80 -2.75 0.300" size="0.30 0.17 0.300" euler="0 0 145.3"/>
    <geom name="obstacle_03" type="box" pos="2.25 0.33 0.300" size="0.59 0.47 0.300" euler="0 0 15.0"/>
    <geom name="obstacle_04" type="cylinder" pos="-1.25 -0.81 0.300" size="0.48 0.300"/>
    <geom name="obstacle_05" type="cylinder" pos="5.48 -3.90 0.300" size="0.30 0.300"/>
    <geom name="obstacle_06" type="box" pos="-5.58 3.75 0.300" size="0.76 0.37 0.300" euler="0 0 125.5"/>
    <geom name="obstacle_07" type="box" pos="5.33 -0.56 0.300" size="0.60 0.16 0.300" euler="0 0 44.0"/>
    <geom name="obstacle_08" type="cylinder" pos="1.50 -5.17 0.300" size="0.28 0.300"/>
    <geom name="obstacle_09" type="cylinder" pos="-2.88 -1.69 0.300" size="0.56 0.300"/>
    <geom name="obstacle_10" type="box" pos="-4.40 -4.14 0.300" size="0.42 0.32 0.300" euler="0 0 12.7"/>
    <geom name="obstacle_11" type="cylinder" pos="0.41 -0.37 0.300" size="0.35 0.300"/>
    <geom name="obstacle_12" type="box" pos="-2.21 3.28 0.300" size="0.53 0.31 0.300" euler="0 0 144.6"/>
    <geom name="obstacle_13" type="box" pos="7.34 3.23 0.300" size="1.16 0.17 0.300" euler="0 0 58.9"/>
    <geom name="obstacle_14" type="cylinder" pos="9.74 1.22 0.300" size="0.23 0.300"/>
    <geom name="obstacle_15" type="box" pos="-5.16 4.56 0.300" size="0.51 0.45 0.300" euler="0 0 33.0"/>
    <geom name="obstacle_16" type="cylinder" pos="9.02 -3.76 0.300" size="0.46 0.300"/>
    <geom name="mud_01" type="box" pos="0.80 -4.11 0.003" size="1.07 0.44 0.003" euler="0 0 61.0"/>
    <geom name="mud_02" type="cylinder" pos="-5.31 -0.86 0.003" size="1.18 0.003"/>
    <geom name="water_01" type="box" pos="4.13 1.48 0.003" size="0.49 0.34 0.003" euler="0 0 26.5"/>
    <geom name="water_02" type="cylinder" pos="0.93 3.08 0.003" size="0.87 0.003"/>
    <geom name="water_03" type="box" pos="-4.47 0.97 0.003" size="0.85 0.57 0.003" euler="0 0 4.3"/>
  </worldbody>
</mujoco>
