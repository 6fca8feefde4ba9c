<!-- The Crazyflie alone over a floor: RK4 and real air (density 1.225 kg/m3, viscosity 1.8e-5 Pa s). -->
<mujoco model="crazyflie scene">
  <include file="crazyflie.xml"/>
  <option timestep="0.002" integrator="RK4" density="1.225" viscosity="1.8e-5"/>
  <statistic center="0 0 0.3" extent="1"/>
  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
  </visual>
  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0" width="512" height="3072"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4"
             rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" size="0 0 0.05" type="plane" material="groundplane" group="0"/>
  </worldbody>
</mujoco>
