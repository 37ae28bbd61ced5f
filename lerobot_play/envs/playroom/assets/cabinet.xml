<!-- The cabinet at the back of the desk: a static box with the shelf (an open-front, open-top cubby on its
left half, floor = cabinet top at z=0.15 m) and the sliding door in front of its lower compartment. The door
slides along -y (to the robot's right) on "door/joint" (metres, 0 = fully left/closed, 0.28 = fully right),
with a vertical bar handle the closed fingers can push sideways. -->
<mujoco model="cabinet">
  <worldbody>
    <geom name="cabinet/body" type="box" size="0.09 0.30 0.075" pos="0.65 0 0.075" class="fixture"/>
    <geom name="shelf/back" type="box" size="0.005 0.15 0.04" pos="0.735 0.15 0.19" class="fixture"/>
    <geom name="shelf/side_right" type="box" size="0.09 0.005 0.04" pos="0.65 0.0 0.19" class="fixture"/>
    <geom name="shelf/side_left" type="box" size="0.09 0.005 0.04" pos="0.65 0.30 0.19" class="fixture"/>
    <site name="shelf/center" pos="0.65 0.15 0.175" size="0.005" group="4"/>
    <body name="door" pos="0.55 0.15 0.075">
      <joint name="door/joint" type="slide" axis="0 -1 0" range="0 0.28" damping="8" frictionloss="0.3"
             armature="0.2"/>
      <geom name="door/panel" type="box" size="0.005 0.14 0.065" class="fixture_moving" rgba="0.55 0.75 0.85 1"/>
      <geom name="door/handle" type="box" size="0.006 0.01 0.05" pos="-0.065 0 0.04" class="handle"/>
      <geom name="door/handle_post_a" type="box" size="0.0275 0.005 0.005" pos="-0.0325 0 0.0" class="handle"/>
      <geom name="door/handle_post_b" type="box" size="0.0275 0.005 0.005" pos="-0.0325 0 0.06" class="handle"/>
      <site name="door/handle_site" pos="-0.065 0 0.04" size="0.005" group="4"/>
    </body>
  </worldbody>
  <contact>
    <!-- the door never touches the static scene: it only slides along y, and its panel and handles keep
    >= 5 mm from every world geom in x and z at any door position (even far outside the joint range;
    tests/envs/test_contact_exclusions.py sweeps it). Excluding the pair saves the box-box tests against
    the desk top and cabinet every physics step and cannot change the dynamics. -->
    <exclude body1="world" body2="door"/>
  </contact>
</mujoco>
