<!--
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=2, size=(30, 20), n_obstacles=24, n_mud=5, n_water=4)
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
-->
<mujoco model="random_2">
  <custom>
    <numeric name="ct_mud_01" data="0.74"/>
    <numeric name="ct_mud_02" data="0.40"/>
    <numeric name="ct_mud_03" data="0.70"/>
    <numeric name="ct_mud_04" data="0.61"/>
    <numeric name="ct_mud_05" data="0.62"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="15.00 10.00 0.1"/>
    <site name="start" pos="-14.02 -2.42 0" euler="0 0 -5.1"/>
    <site name="goal" pos="13.63 -4.90 0"/>
    <geom name="obstacle_01" type="box" pos="6.86 -6.24 0.300" size="0.56 0.38 0.300" euler="0 0 101.2"/>
    <geom name="obstacle_02" type="box" pos="-1.27 -3.05 0.300" size="1.02 0.49 0.300" euler="0 0 123.0"/>
    <geom name="obstacle_03" type="box" pos="-9.38 -3.08 0.300" size="1.36 0.42 0.300" euler="0 0 57.3"/>
    <geom name="obstacle_04" type="box" pos="-0.87 3.88 0.300" size="0.34 0.22 0.300" euler="0 0 159.2"/>
    <geom name="obstacle_05" type="box" pos="10.48 2.89 0.300" size="0.87 0.36 0.300" euler="0 0 155.2"/>
    <geom name="obstacle_06" type="box" pos="-4.83 0.46 0.300" size="0.33 0.16 0.300" euler="0 0 126.4"/>
    <geom name="obstacle_07" type="box" pos="11.93 6.70 0.300" size="1.47 0.36 0.300" euler="0 0 137.9"/>
    <geom name="obstacle_08" type="box" pos="-9.11 -6.56 0.300" size="0.98 0.19 0.300" euler="0 0 3.6"/>
    <geom name="obstacle_09" type="box" pos="-12.02 -0.99 0.300" size="1.01 0.33 0.300" euler="0 0 168.7"/>
    <geom name="obstacle_10" type="box" pos="2.23 2.35 0.300" size="1.45 0.23 0.300" euler="0 0 124.0"/>
    <geom name="obstacle_11" type="cylinder" pos="-13.74 -4.08 0.300" size="0.51 0.300"/>
    <geom name="obstacle_12" type="cylinder" pos="-3.70 -4.82 0.300" size="0.24 0.300"/>
    <geom name="obstacle_13" type="box" pos="7.78 -4.54 0.300" size="0.26 0.29 0.300" euler="0 0 65.9"/>
    <geom name="obstacle_14" type="box" pos="6.72 -2.89 0.300" size="0.47 0.35 0.300" euler="0 0 138.7"/>
    <geom name="obstacle_15" type="cylinder" pos="-5.44 -3.32 0.300" size="0.56 0.300"/>
    <geom name="obstacle_16" type="cylinder" pos="8.81 -8.95 0.300" size="0.45 0.300"/>
    <geom name="obstacle_17" type="box" pos="-4.23 -2.93 0.300" size="0.78 0.43 0.300" euler="0 0 148.3"/>
    <geom name="obstacle_18" type="cylinder" pos="8.77 -1.88 0.300" size="0.44 0.300"/>
    <geom name="obstacle_19" type="box" pos="-13.68 7.65 0.300" size="1.13 0.22 0.300" euler="0 0 98.8"/>
    <geom name="obstacle_20" type="cylinder" pos="-6.87 -4.56 0.300" size="0.47 0.300"/>
    <geom name="obstacle_21" type="box" pos="-12.39 -0.60 0.300" size="1.01 0.39 0.300" euler="0 0 160.4"/>
    <geom name="obstacle_22" type="box" pos="-6.97 -4.81 0.300" size="0.58 0.38 0.300" euler="0 0 171.3"/>
    <geom name="obstacle_23" type="box" pos="0.15 -3.16 0.300" size="1.39 0.41 0.300" euler="0 0 158.8"/>
    <geom name="obstacle_24" type="cylinder" pos="4.66 -3.41 0.300" size="0.31 0.300"/>
    <geom name="mud_01" type="box" pos="5.44 -5.52 0.003" size="0.78 0.75 0.003" euler="0 0 39.9"/>
    <geom name="mud_02" type="cylinder" pos="3.97 -0.26 0.003" size="1.04 0.003"/>
    <geom name="mud_03" type="cylinder" pos="-5.21 -8.16 0.003" size="0.58 0.003"/>
    <geom name="mud_04" type="box" pos="-2.64 5.60 0.003" size="1.10 0.94 0.003" euler="0 0 23.3"/>
    <geom name="mud_05" type="box" pos="6.48 -0.92 0.003" size="1.26 0.77 0.003" euler="0 0 56.1"/>
    <geom name="water_01" type="cylinder" pos="-7.88 -8.48 0.003" size="0.43 0.003"/>
    <geom name="water_02" type="cylinder" pos="-6.50 -0.25 0.003" size="0.55 0.003"/>
    <geom name="water_03" type="box" pos="-7.63 1.98 0.003" size="0.63 0.35 0.003" euler="0 0 30.4"/>
    <geom name="water_04" type="cylinder" pos="-8.43 8.80 0.003" size="0.50 0.003"/>
  </worldbody>
</mujoco>
