<mujoco model="bad"><worldbody>
  <site name="start" pos="-6 0 0"/>
  <site name="goal" pos="6 0 0"/>
</worldbody></mujoco>
