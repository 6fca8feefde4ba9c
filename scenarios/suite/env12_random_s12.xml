<!--
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=12, size=(16, 10), n_obstacles=12, n_mud=0, n_water=0, name='env12_random_s12')
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
-->
<mujoco model="env12_random_s12">
  <worldbody>
    <geom name="floor" type="plane" size="8.00 5.00 0.1"/>
    <site name="start" pos="-7.02 2.68 0" euler="0 0 -18.1"/>
    <site name="goal" pos="7.07 -1.92 0"/>
    <geom name="obstacle_01" type="box" pos="-4.31 1.70 0.300" size="1.37 0.45 0.300" euler="0 0 0.5"/>
    <geom name="obstacle_02" type="box" pos="-6.29 -2.42 0.300" size="0.79 0.31 0.300" euler="0 0 167.0"/>
    <geom name="obstacle_03" type="cylinder" pos="-2.45 1.73 0.300" size="0.57 0.300"/>
    <geom name="obstacle_04" type="cylinder" pos="-6.97 4.37 0.300" size="0.55 0.300"/>
    <geom name="obstacle_05" type="box" pos="-2.82 2.14 0.300" size="1.43 0.20 0.300" euler="0 0 108.0"/>
    <geom name="obstacle_06" type="cylinder" pos="-2.82 -3.30 0.300" size="0.57 0.300"/>
    <geom name="obstacle_07" type="box" pos="1.60 2.11 0.300" size="0.93 0.47 0.300" euler="0 0 50.9"/>
    <geom name="obstacle_08" type="box" pos="4.22 0.41 0.300" size="1.24 0.41 0.300" euler="0 0 170.9"/>
    <geom name="obstacle_09" type="box" pos="3.39 -0.72 0.300" size="1.09 0.37 0.300" euler="0 0 78.6"/>
    <geom name="obstacle_10" type="box" pos="3.86 0.13 0.300" size="0.73 0.42 0.300" euler="0 0 158.2"/>
    <geom name="obstacle_11" type="cylinder" pos="-0.68 -3.07 0.300" size="0.26 0.300"/>
    <geom name="obstacle_12" type="box" pos="4.71 3.60 0.300" size="1.21 0.25 0.300" euler="0 0 27.0"/>
  </worldbody>
</mujoco>
