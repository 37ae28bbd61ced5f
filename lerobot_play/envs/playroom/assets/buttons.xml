<!-- Three spring-loaded push buttons (red, green, blue) on the desk, each on a vertical slide joint whose
positive displacement is "pressed" (metres, 0 = up). The caps are preloaded against their upper stop by a
spring (springref below 0), so they rest at exactly 0 and a resting block (1.5 N) cannot press them.
Each button toggles its own light (lights.xml) on every press past the press depth (logic in physics.py). -->
<mujoco model="buttons">
  <default>
    <default class="button">
      <joint type="slide" axis="0 0 -1" range="0 0.015" stiffness="200" springref="-0.003" damping="2" solreflimit="0.002 1"
             armature="0.001"/>
      <geom type="cylinder" size="0.02 0.012" contype="1" conaffinity="1" condim="4" friction="1.0 0.01 0.001"
            solref="0.004 1" solimp="0.95 0.99 0.001" mass="0.02"/>
    </default>
  </default>
  <worldbody>
    <geom name="buttons/housing_red" type="box" size="0.032 0.032 0.01" pos="0.30 0.36 0.01" class="fixture"
          rgba="0.3 0.3 0.32 1"/>
    <geom name="buttons/housing_green" type="box" size="0.032 0.032 0.01" pos="0.40 0.36 0.01" class="fixture"
          rgba="0.3 0.3 0.32 1"/>
    <geom name="buttons/housing_blue" type="box" size="0.032 0.032 0.01" pos="0.50 0.36 0.01" class="fixture"
          rgba="0.3 0.3 0.32 1"/>
    <body name="buttons/red" pos="0.30 0.36 0.033" gravcomp="1">
      <joint name="buttons/red_joint" class="button"/>
      <geom name="buttons/red_cap" class="button" rgba="0.85 0.1 0.1 1"/>
    </body>
    <body name="buttons/green" pos="0.40 0.36 0.033" gravcomp="1">
      <joint name="buttons/green_joint" class="button"/>
      <geom name="buttons/green_cap" class="button" rgba="0.1 0.7 0.15 1"/>
    </body>
    <body name="buttons/blue" pos="0.50 0.36 0.033" gravcomp="1">
      <joint name="buttons/blue_joint" class="button"/>
      <geom name="buttons/blue_cap" class="button" rgba="0.1 0.25 0.9 1"/>
    </body>
  </worldbody>
  <contact>
    <!-- the caps slide inside their housings: no contact with the static scene -->
    <exclude body1="world" body2="buttons/red"/>
    <exclude body1="world" body2="buttons/green"/>
    <exclude body1="world" body2="buttons/blue"/>
  </contact>
</mujoco>
