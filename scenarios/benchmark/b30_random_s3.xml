<!--
  Benchmark b30_random_s3, generated: a copy of scenarios/large/arena30x20_s3.xml.
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=3, size=(30, 20), n_obstacles=24, n_mud=5, n_water=4)
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
-->
<mujoco model="b30_random_s3">
  <custom>
    <numeric name="ct_mud_01" data="0.45"/>
    <numeric name="ct_mud_02" data="0.69"/>
    <numeric name="ct_mud_03" data="0.32"/>
    <numeric name="ct_mud_04" data="0.39"/>
    <numeric name="ct_mud_05" data="0.69"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="15.00 10.00 0.1"/>
    <site name="start" pos="-14.14 -3.16 0" euler="0 0 8.5"/>
    <site name="goal" pos="13.64 0.99 0"/>
    <geom name="obstacle_01" type="box" pos="-1.36 -1.31 0.300" size="1.15 0.19 0.300" euler="0 0 70.4"/>
    <geom name="obstacle_02" type="cylinder" pos="-2.08 1.74 0.300" size="0.58 0.300"/>
    <geom name="obstacle_03" type="box" pos="2.14 -0.13 0.300" size="0.20 0.49 0.300" euler="0 0 53.7"/>
    <geom name="obstacle_04" type="box" pos="11.75 1.70 0.300" size="1.21 0.16 0.300" euler="0 0 127.3"/>
    <geom name="obstacle_05" type="cylinder" pos="-12.27 3.21 0.300" size="0.28 0.300"/>
    <geom name="obstacle_06" type="cylinder" pos="-6.06 4.84 0.300" size="0.29 0.300"/>
    <geom name="obstacle_07" type="cylinder" pos="4.73 3.66 0.300" size="0.37 0.300"/>
    <geom name="obstacle_08" type="cylinder" pos="11.35 -7.95 0.300" size="0.36 0.300"/>
    <geom name="obstacle_09" type="box" pos="-10.61 3.97 0.300" size="1.33 0.25 0.300" euler="0 0 101.1"/>
    <geom name="obstacle_10" type="box" pos="3.39 -6.07 0.300" size="1.17 0.41 0.300" euler="0 0 102.1"/>
    <geom name="obstacle_11" type="box" pos="-8.83 7.02 0.300" size="1.45 0.37 0.300" euler="0 0 109.2"/>
    <geom name="obstacle_12" type="box" pos="8.61 5.80 0.300" size="0.68 0.18 0.300" euler="0 0 34.8"/>
    <geom name="obstacle_13" type="box" pos="5.89 -1.30 0.300" size="0.84 0.45 0.300" euler="0 0 173.7"/>
    <geom name="obstacle_14" type="cylinder" pos="-8.59 0.90 0.300" size="0.22 0.300"/>
    <geom name="obstacle_15" type="cylinder" pos="-3.95 1.79 0.300" size="0.47 0.300"/>
    <geom name="obstacle_16" type="box" pos="1.64 -6.04 0.300" size="0.36 0.32 0.300" euler="0 0 96.5"/>
    <geom name="obstacle_17" type="box" pos="12.28 -2.14 0.300" size="0.65 0.32 0.300" euler="0 0 16.8"/>
    <geom name="obstacle_18" type="box" pos="-4.72 -4.77 0.300" size="0.61 0.37 0.300" euler="0 0 104.8"/>
    <geom name="obstacle_19" type="cylinder" pos="-1.16 -1.56 0.300" size="0.24 0.300"/>
    <geom name="obstacle_20" type="box" pos="7.06 -0.77 0.300" size="0.56 0.27 0.300" euler="0 0 40.5"/>
    <geom name="obstacle_21" type="cylinder" pos="-2.84 -4.70 0.300" size="0.32 0.300"/>
    <geom name="obstacle_22" type="cylinder" pos="5.58 1.22 0.300" size="0.55 0.300"/>
    <geom name="obstacle_23" type="box" pos="3.45 5.72 0.300" size="0.24 0.34 0.300" euler="0 0 154.4"/>
    <geom name="obstacle_24" type="box" pos="13.87 -7.29 0.300" size="1.36 0.29 0.300" euler="0 0 48.7"/>
    <geom name="mud_01" type="cylinder" pos="-6.42 -2.79 0.003" size="1.01 0.003"/>
    <geom name="mud_02" type="cylinder" pos="-2.98 -0.57 0.003" size="0.56 0.003"/>
    <geom name="mud_03" type="cylinder" pos="-11.30 -5.74 0.003" size="0.71 0.003"/>
    <geom name="mud_04" type="box" pos="5.35 6.29 0.003" size="1.21 0.45 0.003" euler="0 0 11.7"/>
    <geom name="mud_05" type="cylinder" pos="2.02 -8.27 0.003" size="0.93 0.003"/>
    <geom name="water_01" type="cylinder" pos="-4.91 -1.31 0.003" size="0.51 0.003"/>
    <geom name="water_02" type="cylinder" pos="-8.54 -1.25 0.003" size="0.54 0.003"/>
    <geom name="water_03" type="box" pos="11.42 -5.37 0.003" size="0.80 0.53 0.003" euler="0 0 83.1"/>
    <geom name="water_04" type="cylinder" pos="-10.40 -1.98 0.003" size="0.42 0.003"/>
  </worldbody>
</mujoco>
