<!-- The drawer under the right edge of the desk top. It slides out towards -y (the robot's right) on
"drawer/joint" (metres, 0 = closed, 0.15 = fully open). Open tray: floor, back and side walls and a front
panel with a bar handle standing 0.04 m off the panel: the closed fingers fit in the gap to pull or push.
The drawer keeps its contacts with the world (no <exclude>): at the closed stop the panel is only 2 mm
from the desk top's front edge, and a hard push past the soft joint limit (~100 N, within the arm's
reach) closes that gap, so an exclusion could change the dynamics. -->
<mujoco model="drawer">
  <worldbody>
    <body name="drawer" pos="0.28 -0.362 0">
      <joint name="drawer/joint" type="slide" axis="0 -1 0" range="0 0.15" damping="8" frictionloss="0.3"
             armature="0.2"/>
      <geom name="drawer/panel" type="box" size="0.12 0.006 0.06" pos="0 -0.006 -0.065" class="fixture_moving"/>
      <geom name="drawer/floor" type="box" size="0.10 0.085 0.005" pos="0 0.085 -0.12" class="fixture_moving"/>
      <geom name="drawer/back" type="box" size="0.11 0.005 0.045" pos="0 0.165 -0.08" class="fixture_moving"/>
      <geom name="drawer/side_left" type="box" size="0.005 0.085 0.045" pos="-0.105 0.085 -0.08"
            class="fixture_moving"/>
      <geom name="drawer/side_right" type="box" size="0.005 0.085 0.045" pos="0.105 0.085 -0.08"
            class="fixture_moving"/>
      <geom name="drawer/handle" type="box" size="0.04 0.006 0.012" pos="0 -0.058 -0.02" class="handle"/>
      <geom name="drawer/handle_post_a" type="box" size="0.005 0.02 0.008" pos="-0.035 -0.032 -0.02" class="handle"/>
      <geom name="drawer/handle_post_b" type="box" size="0.005 0.02 0.008" pos="0.035 -0.032 -0.02" class="handle"/>
      <site name="drawer/handle_site" pos="0 -0.032 -0.02" size="0.005" group="4"/>
    </body>
  </worldbody>
</mujoco>
