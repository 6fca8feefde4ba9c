<!--
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=1, size=(30, 20), n_obstacles=24, n_mud=5, n_water=4)
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
-->
<mujoco model="random_1">
  <custom>
    <numeric name="ct_mud_01" data="0.37"/>
    <numeric name="ct_mud_02" data="0.66"/>
    <numeric name="ct_mud_03" data="0.58"/>
    <numeric name="ct_mud_04" data="0.51"/>
    <numeric name="ct_mud_05" data="0.76"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="15.00 10.00 0.1"/>
    <site name="start" pos="-13.84 5.41 0" euler="0 0 -0.1"/>
    <site name="goal" pos="14.10 5.38 0"/>
    <geom name="obstacle_01" type="box" pos="-2.30 6.55 0.300" size="0.91 0.16 0.300" euler="0 0 135.6"/>
    <geom name="obstacle_02" type="box" pos="-5.11 5.77 0.300" size="0.79 0.20 0.300" euler="0 0 72.6"/>
    <geom name="obstacle_03" type="box" pos="1.24 -4.46 0.300" size="1.46 0.33 0.300" euler="0 0 20.9"/>
    <geom name="obstacle_04" type="cylinder" pos="8.30 2.26 0.300" size="0.22 0.300"/>
    <geom name="obstacle_05" type="cylinder" pos="-1.22 -8.75 0.300" size="0.54 0.300"/>
    <geom name="obstacle_06" type="box" pos="-7.20 6.80 0.300" size="0.86 0.41 0.300" euler="0 0 26.6"/>
    <geom name="obstacle_07" type="box" pos="5.50 5.74 0.300" size="1.24 0.22 0.300" euler="0 0 14.7"/>
    <geom name="obstacle_08" type="box" pos="10.84 7.53 0.300" size="0.56 0.15 0.300" euler="0 0 116.2"/>
    <geom name="obstacle_09" type="box" pos="10.07 -4.36 0.300" size="1.03 0.43 0.300" euler="0 0 173.5"/>
    <geom name="obstacle_10" type="box" pos="-0.17 6.58 0.300" size="0.97 0.16 0.300" euler="0 0 121.2"/>
    <geom name="obstacle_11" type="box" pos="5.74 -6.43 0.300" size="0.21 0.24 0.300" euler="0 0 75.8"/>
    <geom name="obstacle_12" type="cylinder" pos="2.36 5.03 0.300" size="0.46 0.300"/>
    <geom name="obstacle_13" type="cylinder" pos="11.02 2.64 0.300" size="0.34 0.300"/>
    <geom name="obstacle_14" type="box" pos="5.94 -7.43 0.300" size="0.75 0.38 0.300" euler="0 0 82.1"/>
    <geom name="obstacle_15" type="box" pos="10.19 4.53 0.300" size="0.78 0.28 0.300" euler="0 0 19.8"/>
    <geom name="obstacle_16" type="cylinder" pos="7.78 1.94 0.300" size="0.48 0.300"/>
    <geom name="obstacle_17" type="box" pos="-12.69 -0.23 0.300" size="0.37 0.33 0.300" euler="0 0 141.3"/>
    <geom name="obstacle_18" type="box" pos="4.64 5.47 0.300" size="1.45 0.29 0.300" euler="0 0 53.1"/>
    <geom name="obstacle_19" type="box" pos="-11.27 4.67 0.300" size="0.71 0.23 0.300" euler="0 0 151.4"/>
    <geom name="obstacle_20" type="cylinder" pos="14.24 2.51 0.300" size="0.41 0.300"/>
    <geom name="obstacle_21" type="box" pos="-3.57 -2.37 0.300" size="0.22 0.32 0.300" euler="0 0 174.9"/>
    <geom name="obstacle_22" type="box" pos="4.29 5.22 0.300" size="1.38 0.16 0.300" euler="0 0 54.6"/>
    <geom name="obstacle_23" type="cylinder" pos="-7.14 6.98 0.300" size="0.52 0.300"/>
    <geom name="obstacle_24" type="box" pos="-4.52 5.59 0.300" size="1.23 0.36 0.300" euler="0 0 155.0"/>
    <geom name="mud_01" type="box" pos="-10.18 -1.16 0.003" size="1.20 0.70 0.003" euler="0 0 121.6"/>
    <geom name="mud_02" type="cylinder" pos="-0.25 5.05 0.003" size="0.68 0.003"/>
    <geom name="mud_03" type="box" pos="-9.89 2.28 0.003" size="0.60 0.57 0.003" euler="0 0 178.5"/>
    <geom name="mud_04" type="cylinder" pos="11.04 -9.01 0.003" size="0.81 0.003"/>
    <geom name="mud_05" type="box" pos="-9.08 -7.92 0.003" size="0.65 0.84 0.003" euler="0 0 103.3"/>
    <geom name="water_01" type="cylinder" pos="-13.98 -6.26 0.003" size="0.74 0.003"/>
    <geom name="water_02" type="box" pos="-7.48 4.43 0.003" size="0.94 0.62 0.003" euler="0 0 172.3"/>
    <geom name="water_03" type="cylinder" pos="13.41 -3.01 0.003" size="0.44 0.003"/>
    <geom name="water_04" type="cylinder" pos="-6.98 -4.34 0.003" size="0.85 0.003"/>
  </worldbody>
</mujoco>
