<mujoco model="bad"><worldbody>
  <geom name="floor" type="plane" size="8 5 0.1"/>
  <site name="start" pos="-6 0 0"/>
  <site name="goal" pos="6 0 0"/>
  <geom name="obstacle_block" type="box" pos="-6 0 0.3" size="0.5 0.5 0.3"/>
</worldbody></mujoco>
