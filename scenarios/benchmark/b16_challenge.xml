<!--
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=101, size=(16, 10), n_obstacles=8, n_mud=2, n_water=2, name='b16_challenge')
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
  Challenge (sos_mj.experiments.challenge.generate_challenge, seed=100, tries=10): seed 101 is the first informative draw.
  Measured, mission seed 0, default profile: UGV Alone hazard at 10.8 s, T_ideal = 28.1 s (informative: UGV Alone fails or T_alone >= 1.15 T_ideal).
-->
<mujoco model="b16_challenge">
  <custom>
    <numeric name="ct_mud_01" data="0.59"/>
    <numeric name="ct_mud_02" data="0.44"/>
  </custom>
  <worldbody>
    <geom name="floor" type="plane" size="8.00 5.00 0.1"/>
    <site name="start" pos="-6.54 -0.84 0" euler="0 0 6.0"/>
    <site name="goal" pos="6.65 0.55 0"/>
    <geom name="obstacle_01" type="box" pos="3.28 1.31 0.300" size="1.47 0.23 0.300" euler="0 0 145.0"/>
    <geom name="obstacle_02" type="box" pos="-2.33 1.52 0.300" size="0.86 0.28 0.300" euler="0 0 9.9"/>
    <geom name="obstacle_03" type="cylinder" pos="2.65 1.09 0.300" size="0.39 0.300"/>
    <geom name="obstacle_04" type="box" pos="5.44 -2.55 0.300" size="1.44 0.42 0.300" euler="0 0 66.5"/>
    <geom name="obstacle_05" type="cylinder" pos="0.29 4.02 0.300" size="0.36 0.300"/>
    <geom name="obstacle_06" type="cylinder" pos="-5.13 0.68 0.300" size="0.59 0.300"/>
    <geom name="obstacle_07" type="cylinder" pos="3.39 -0.83 0.300" size="0.21 0.300"/>
    <geom name="obstacle_08" type="cylinder" pos="-2.96 0.75 0.300" size="0.46 0.300"/>
    <geom name="mud_01" type="box" pos="-4.20 3.12 0.003" size="0.60 0.52 0.003" euler="0 0 66.8"/>
    <geom name="mud_02" type="cylinder" pos="-1.81 -1.31 0.003" size="0.83 0.003"/>
    <geom name="water_01" type="box" pos="-0.37 0.09 0.003" size="0.49 0.92 0.003" euler="0 0 108.8"/>
    <geom name="water_02" type="box" pos="-4.25 -3.45 0.003" size="0.72 0.90 0.003" euler="0 0 83.7"/>
  </worldbody>
</mujoco>
