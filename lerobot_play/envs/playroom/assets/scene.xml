<!-- The Playroom: a desk with a block, three buttons + lights, a drawer, and a cabinet with a shelf and a
sliding door, in front of a Panda-like arm. World frame: x from the robot base towards the cabinet, y to
the robot's left, z up; the desk top is at z = 0 (lerobot_play.datasets.features.DESK_HEIGHT).

Solver choices (see docs/playroom.md): implicitfast integration with 1/480 s steps (16 per 30 Hz control
step), elliptic friction cones with impratio 10 (stable, non-slipping grasps), Newton solver, primitive
collision geoms only, and collision bitmasks so the arm never collides with itself (contype 2) while
everything collides with the scene (conaffinity 1). -->
<mujoco model="playroom">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.0020833333333333333" integrator="implicitfast" cone="elliptic" impratio="10"
          solver="Newton" iterations="50" ls_iterations="20" tolerance="1e-8"/>
  <!-- userdata: 3 light states (0/1) then 3 button latches (1 while a button is held past its press depth) -->
  <size memory="4M" nuserdata="6"/>
  <statistic center="0.35 0 0.1" extent="0.9"/>

  <visual>
    <global offwidth="640" offheight="480" azimuth="200" elevation="-30"/>
    <quality shadowsize="0" offsamples="0"/>
    <headlight ambient="0.45 0.45 0.45" diffuse="0.6 0.6 0.6" specular="0 0 0"/>
  </visual>

  <default>
    <default class="fixture">
      <geom type="box" contype="1" conaffinity="1" group="0" rgba="0.75 0.62 0.45 1" friction="0.8 0.01 0.001"
            solref="0.004 1" solimp="0.95 0.99 0.001"/>
    </default>
    <default class="fixture_moving">
      <geom type="box" contype="1" conaffinity="1" group="0" rgba="0.68 0.55 0.40 1" friction="0.8 0.01 0.001"
            solref="0.004 1" solimp="0.95 0.99 0.001" density="500"/>
    </default>
    <default class="handle">
      <geom type="box" contype="1" conaffinity="1" group="0" rgba="0.25 0.25 0.27 1" friction="1.0 0.01 0.001"
            solref="0.004 1" solimp="0.95 0.99 0.001" density="2000"/>
    </default>
    <default class="object">
      <geom contype="1" conaffinity="1" group="0" condim="4" friction="1.0 0.01 0.001" solref="0.004 1"
            solimp="0.95 0.99 0.001"/>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="2" density="0"/>
    </default>
  </default>

  <asset>
    <texture name="floor_tex" type="2d" builtin="checker" rgb1="0.55 0.55 0.58" rgb2="0.45 0.45 0.48"
             width="64" height="64"/>
    <material name="floor_mat" texture="floor_tex" texrepeat="8 8"/>
    <material name="light_red" rgba="0.35 0.08 0.08 1"/>
    <material name="light_green" rgba="0.08 0.3 0.1 1"/>
    <material name="light_blue" rgba="0.08 0.1 0.35 1"/>
  </asset>

  <worldbody>
    <light name="scene/top_light" pos="0.3 0 1.6" dir="0 0 -1" castshadow="false" diffuse="0.5 0.5 0.5"/>
    <geom name="scene/floor" type="plane" size="3 3 0.1" pos="0 0 -0.75" material="floor_mat" class="fixture"/>
    <!-- desk top (x -0.25..0.85, y -0.36..0.55, z -0.03..0) and legs (visual) -->
    <geom name="desk/top" type="box" size="0.55 0.455 0.015" pos="0.30 0.095 -0.015" class="fixture"/>
    <geom name="desk/leg_a" type="box" size="0.025 0.025 0.36" pos="-0.22 -0.33 -0.39" class="visual" rgba="0.4 0.35 0.3 1"/>
    <geom name="desk/leg_b" type="box" size="0.025 0.025 0.36" pos="-0.22 0.52 -0.39" class="visual" rgba="0.4 0.35 0.3 1"/>
    <geom name="desk/leg_c" type="box" size="0.025 0.025 0.36" pos="0.82 -0.33 -0.39" class="visual" rgba="0.4 0.35 0.3 1"/>
    <geom name="desk/leg_d" type="box" size="0.025 0.025 0.36" pos="0.82 0.52 -0.39" class="visual" rgba="0.4 0.35 0.3 1"/>
    <camera name="opposite" pos="1.35 -0.05 0.75" xyaxes="0.05 1 0 -0.5 0.02 0.86" fovy="50"/>
    <camera name="side" pos="0.35 -1.25 0.85" xyaxes="1 0 0 0 0.55 0.84" fovy="55"/>
    <camera name="top" pos="0.30 0.0 1.05" xyaxes="0 -1 0 0.94 0 0.34" fovy="55"/>
  </worldbody>

  <include file="arm.xml"/>
  <include file="block.xml"/>
  <include file="buttons.xml"/>
  <include file="lights.xml"/>
  <include file="drawer.xml"/>
  <include file="cabinet.xml"/>

  <keyframe>
    <!-- arm: gripper pointing down at (0.40, 0, 0.25), fingers open; block flat in front; all fixtures at 0 -->
    <key name="home"
         qpos="0 -0.4141 0 -2.5842 0 2.1701 0  0.04 0.04  0.40 -0.12 0.025 1 0 0 0  0 0 0  0 0"
         ctrl="0 -0.4141 0 -2.5842 0 2.1701 0  0.04 0.04"/>
  </keyframe>

</mujoco>
