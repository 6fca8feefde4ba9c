<!--
  Random scenario from sos_mj.experiments.generate:
  generate_scenario(seed=17, size=(16, 10), n_obstacles=10, n_mud=0, n_water=3, name='env17_random_s17')
  Start near the west end facing the goal near the east end; a route at least 0.8 m wide avoids all water.
-->
<mujoco model="env17_random_s17">
  <worldbody>
    <geom name="floor" type="plane" size="8.00 5.00 0.1"/>
    <site name="start" pos="-6.61 -2.03 0" euler="0 0 5.3"/>
    <site name="goal" pos="6.81 -0.79 0"/>
    <geom name="obstacle_01" type="cylinder" pos="-0.80 -1.71 0.300" size="0.49 0.300"/>
    <geom name="obstacle_02" type="box" pos="-1.91 -1.28 0.300" size="1.50 0.44 0.300" euler="0 0 6.6"/>
    <geom name="obstacle_03" type="box" pos="6.72 3.15 0.300" size="0.46 0.28 0.300" euler="0 0 155.2"/>
    <geom name="obstacle_04" type="cylinder" pos="1.15 -1.38 0.300" size="0.42 0.300"/>
    <geom name="obstacle_05" type="box" pos="3.52 -2.55 0.300" size="0.42 0.27 0.300" euler="0 0 111.2"/>
    <geom name="obstacle_06" type="cylinder" pos="3.46 -0.11 0.300" size="0.34 0.300"/>
    <geom name="obstacle_07" type="cylinder" pos="-0.96 -1.07 0.300" size="0.37 0.300"/>
    <geom name="obstacle_08" type="cylinder" pos="5.99 -3.44 0.300" size="0.39 0.300"/>
    <geom name="obstacle_09" type="box" pos="6.79 3.13 0.300" size="0.74 0.39 0.300" euler="0 0 146.1"/>
    <geom name="obstacle_10" type="box" pos="1.72 -1.20 0.300" size="0.88 0.31 0.300" euler="0 0 79.9"/>
    <geom name="water_01" type="box" pos="-0.11 2.91 0.003" size="1.09 0.56 0.003" euler="0 0 105.1"/>
    <geom name="water_02" type="box" pos="2.70 1.69 0.003" size="0.71 0.60 0.003" euler="0 0 124.4"/>
    <geom name="water_03" type="cylinder" pos="-1.69 -3.90 0.003" size="0.94 0.003"/>
  </worldbody>
</mujoco>
