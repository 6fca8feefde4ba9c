<!--
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=301, size=(30, 20), n_obstacles=24, n_mud=5, n_water=4, name='b30_challenge')
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
  Challenge (sos_mj.experiments.challenge.generate_challenge, seed=300, tries=10): seed 301 is the first informative draw.
  Measured, mission seed 0, default profile: UGV Alone hazard at 36.0 s, T_ideal = 60.7 s (informative: UGV Alone fails or T_alone >= 1.15 T_ideal).
-->
<mujoco model="b30_challenge">
  <custom>
    <numeric name="ct_mud_01" data="0.71"/>
    <numeric name="ct_mud_02" data="0.56"/>
    <numeric name="ct_mud_03" data="0.68"/>
    <numeric name="ct_mud_04" data="0.50"/>
    <numeric name="ct_mud_05" data="0.43"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="15.00 10.00 0.1"/>
    <site name="start" pos="-13.92 -3.60 0" euler="0 0 17.4"/>
    <site name="goal" pos="13.96 5.12 0"/>
    <geom name="obstacle_01" type="box" pos="6.99 -8.03 0.300" size="0.22 0.35 0.300" euler="0 0 53.6"/>
    <geom name="obstacle_02" type="cylinder" pos="14.62 3.24 0.300" size="0.27 0.300"/>
    <geom name="obstacle_03" type="box" pos="-1.97 -6.02 0.300" size="0.74 0.20 0.300" euler="0 0 96.7"/>
    <geom name="obstacle_04" type="box" pos="8.02 -5.12 0.300" size="1.04 0.36 0.300" euler="0 0 132.4"/>
    <geom name="obstacle_05" type="box" pos="12.48 -2.62 0.300" size="1.27 0.20 0.300" euler="0 0 67.2"/>
    <geom name="obstacle_06" type="cylinder" pos="6.20 3.90 0.300" size="0.22 0.300"/>
    <geom name="obstacle_07" type="box" pos="-2.83 0.78 0.300" size="0.55 0.21 0.300" euler="0 0 116.8"/>
    <geom name="obstacle_08" type="cylinder" pos="-0.76 -8.78 0.300" size="0.48 0.300"/>
    <geom name="obstacle_09" type="cylinder" pos="-9.92 -3.16 0.300" size="0.29 0.300"/>
    <geom name="obstacle_10" type="box" pos="3.15 6.18 0.300" size="0.66 0.47 0.300" euler="0 0 71.4"/>
    <geom name="obstacle_11" type="box" pos="0.81 0.34 0.300" size="0.25 0.43 0.300" euler="0 0 142.5"/>
    <geom name="obstacle_12" type="cylinder" pos="-0.27 -4.64 0.300" size="0.39 0.300"/>
    <geom name="obstacle_13" type="box" pos="-2.18 7.44 0.300" size="0.45 0.46 0.300" euler="0 0 175.2"/>
    <geom name="obstacle_14" type="cylinder" pos="3.03 -3.30 0.300" size="0.29 0.300"/>
    <geom name="obstacle_15" type="box" pos="-12.98 2.75 0.300" size="0.94 0.49 0.300" euler="0 0 111.8"/>
    <geom name="obstacle_16" type="cylinder" pos="4.74 -2.27 0.300" size="0.43 0.300"/>
    <geom name="obstacle_17" type="cylinder" pos="9.92 -9.49 0.300" size="0.43 0.300"/>
    <geom name="obstacle_18" type="box" pos="5.66 7.96 0.300" size="0.34 0.41 0.300" euler="0 0 58.4"/>
    <geom name="obstacle_19" type="cylinder" pos="-5.95 1.17 0.300" size="0.41 0.300"/>
    <geom name="obstacle_20" type="cylinder" pos="-13.39 -6.11 0.300" size="0.43 0.300"/>
    <geom name="obstacle_21" type="box" pos="-3.77 6.92 0.300" size="0.37 0.23 0.300" euler="0 0 106.8"/>
    <geom name="obstacle_22" type="box" pos="-6.37 -9.00 0.300" size="0.36 0.20 0.300" euler="0 0 140.5"/>
    <geom name="obstacle_23" type="box" pos="-7.95 -1.95 0.300" size="1.02 0.35 0.300" euler="0 0 114.8"/>
    <geom name="obstacle_24" type="box" pos="-2.63 -6.39 0.300" size="0.42 0.48 0.300" euler="0 0 114.0"/>
    <geom name="mud_01" type="cylinder" pos="7.49 6.96 0.003" size="0.97 0.003"/>
    <geom name="mud_02" type="box" pos="5.27 2.40 0.003" size="1.11 0.50 0.003" euler="0 0 42.0"/>
    <geom name="mud_03" type="cylinder" pos="-9.39 2.93 0.003" size="1.13 0.003"/>
    <geom name="mud_04" type="cylinder" pos="-5.37 -2.27 0.003" size="1.02 0.003"/>
    <geom name="mud_05" type="cylinder" pos="-1.19 -0.52 0.003" size="0.50 0.003"/>
    <geom name="water_01" type="box" pos="-0.12 4.04 0.003" size="1.39 0.81 0.003" euler="0 0 124.6"/>
    <geom name="water_02" type="box" pos="7.22 1.54 0.003" size="0.87 0.64 0.003" euler="0 0 13.8"/>
    <geom name="water_03" type="cylinder" pos="2.14 2.05 0.003" size="0.60 0.003"/>
    <geom name="water_04" type="box" pos="10.90 -5.30 0.003" size="0.59 0.84 0.003" euler="0 0 166.6"/>
  </worldbody>
</mujoco>
