<!--
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=500, size=(60, 40), n_obstacles=28, n_mud=6, n_water=6, name='b60_challenge')
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
  Challenge (sos_mj.experiments.challenge.generate_challenge, seed=500, tries=10): seed 500 is the first informative draw.
  Measured, mission seed 0, default profile: UGV Alone hazard at 25.3 s, T_ideal = 119.2 s (informative: UGV Alone fails or T_alone >= 1.15 T_ideal).
-->
<mujoco model="b60_challenge">
  <custom>
    <numeric name="ct_mud_01" data="0.53"/>
    <numeric name="ct_mud_02" data="0.58"/>
    <numeric name="ct_mud_03" data="0.33"/>
    <numeric name="ct_mud_04" data="0.46"/>
    <numeric name="ct_mud_05" data="0.71"/>
    <numeric name="ct_mud_06" data="0.72"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="30.00 20.00 0.1"/>
    <site name="start" pos="-28.80 8.50 0" euler="0 0 -10.5"/>
    <site name="goal" pos="28.75 -2.13 0"/>
    <geom name="obstacle_01" type="cylinder" pos="19.28 -7.50 0.300" size="0.37 0.300"/>
    <geom name="obstacle_02" type="box" pos="-1.81 4.73 0.300" size="0.89 0.25 0.300" euler="0 0 157.5"/>
    <geom name="obstacle_03" type="box" pos="10.33 0.12 0.300" size="0.65 0.33 0.300" euler="0 0 66.4"/>
    <geom name="obstacle_04" type="box" pos="-18.38 -10.02 0.300" size="0.55 0.32 0.300" euler="0 0 115.1"/>
    <geom name="obstacle_05" type="cylinder" pos="19.77 5.44 0.300" size="0.58 0.300"/>
    <geom name="obstacle_06" type="cylinder" pos="-27.19 -0.19 0.300" size="0.55 0.300"/>
    <geom name="obstacle_07" type="box" pos="-14.15 5.49 0.300" size="0.82 0.25 0.300" euler="0 0 147.8"/>
    <geom name="obstacle_08" type="box" pos="-23.85 -6.68 0.300" size="1.43 0.19 0.300" euler="0 0 119.0"/>
    <geom name="obstacle_09" type="cylinder" pos="-17.61 2.52 0.300" size="0.40 0.300"/>
    <geom name="obstacle_10" type="box" pos="7.78 0.28 0.300" size="0.67 0.23 0.300" euler="0 0 153.0"/>
    <geom name="obstacle_11" type="box" pos="-23.40 0.10 0.300" size="0.36 0.46 0.300" euler="0 0 24.6"/>
    <geom name="obstacle_12" type="cylinder" pos="0.41 7.82 0.300" size="0.35 0.300"/>
    <geom name="obstacle_13" type="box" pos="-27.35 0.23 0.300" size="0.71 0.42 0.300" euler="0 0 148.2"/>
    <geom name="obstacle_14" type="cylinder" pos="-12.28 9.54 0.300" size="0.32 0.300"/>
    <geom name="obstacle_15" type="box" pos="-3.05 2.79 0.300" size="1.49 0.20 0.300" euler="0 0 159.2"/>
    <geom name="obstacle_16" type="box" pos="21.41 -6.75 0.300" size="0.38 0.50 0.300" euler="0 0 155.5"/>
    <geom name="obstacle_17" type="cylinder" pos="-6.49 9.75 0.300" size="0.57 0.300"/>
    <geom name="obstacle_18" type="box" pos="20.99 15.76 0.300" size="0.56 0.37 0.300" euler="0 0 84.9"/>
    <geom name="obstacle_19" type="box" pos="7.04 2.50 0.300" size="0.65 0.31 0.300" euler="0 0 98.6"/>
    <geom name="obstacle_20" type="box" pos="-14.28 15.82 0.300" size="1.04 0.49 0.300" euler="0 0 28.0"/>
    <geom name="obstacle_21" type="box" pos="24.06 7.40 0.300" size="1.46 0.32 0.300" euler="0 0 126.4"/>
    <geom name="obstacle_22" type="cylinder" pos="4.60 12.20 0.300" size="0.59 0.300"/>
    <geom name="obstacle_23" type="cylinder" pos="-20.87 14.22 0.300" size="0.42 0.300"/>
    <geom name="obstacle_24" type="box" pos="-25.13 -12.30 0.300" size="0.22 0.34 0.300" euler="0 0 94.2"/>
    <geom name="obstacle_25" type="cylinder" pos="4.33 1.77 0.300" size="0.44 0.300"/>
    <geom name="obstacle_26" type="cylinder" pos="22.71 -12.32 0.300" size="0.22 0.300"/>
    <geom name="obstacle_27" type="cylinder" pos="-1.41 -5.63 0.300" size="0.38 0.300"/>
    <geom name="obstacle_28" type="cylinder" pos="-6.85 4.36 0.300" size="0.20 0.300"/>
    <geom name="mud_01" type="box" pos="1.86 13.74 0.003" size="1.57 0.75 0.003" euler="0 0 90.4"/>
    <geom name="mud_02" type="cylinder" pos="-9.91 4.73 0.003" size="1.01 0.003"/>
    <geom name="mud_03" type="box" pos="8.69 2.41 0.003" size="1.48 0.42 0.003" euler="0 0 74.6"/>
    <geom name="mud_04" type="box" pos="1.14 2.34 0.003" size="0.80 0.48 0.003" euler="0 0 149.7"/>
    <geom name="mud_05" type="box" pos="-23.64 15.00 0.003" size="1.37 0.67 0.003" euler="0 0 127.7"/>
    <geom name="mud_06" type="cylinder" pos="-10.52 -2.21 0.003" size="1.12 0.003"/>
    <geom name="water_01" type="box" pos="15.56 -0.60 0.003" size="0.82 0.68 0.003" euler="0 0 37.8"/>
    <geom name="water_02" type="cylinder" pos="-16.06 6.37 0.003" size="0.42 0.003"/>
    <geom name="water_03" type="box" pos="2.59 6.43 0.003" size="0.46 0.80 0.003" euler="0 0 28.8"/>
    <geom name="water_04" type="box" pos="-4.16 18.61 0.003" size="0.48 0.74 0.003" euler="0 0 171.2"/>
    <geom name="water_05" type="cylinder" pos="15.11 -8.86 0.003" size="0.47 0.003"/>
    <geom name="water_06" type="box" pos="24.98 -8.57 0.003" size="1.19 0.68 0.003" euler="0 0 113.1"/>
  </worldbody>
</mujoco>
