<!-- The rectangular block: a free body, 0.10 x 0.05 x 0.05 m, 0.15 kg (wood-like, 600 kg/m^3).
It fits between the open fingers (max opening 0.08 m) lying flat and standing upright, in the drawer
and in the shelf. Its pose is set only through its free joint at reset; afterwards it moves by contact. -->
<mujoco model="block">
  <worldbody>
    <body name="block" pos="0.40 0.0 0.025">
      <freejoint name="block/free"/>
      <geom name="block/geom" type="box" size="0.05 0.025 0.025" mass="0.15" class="object"
            rgba="0.95 0.75 0.1 1"/>
      <site name="block/center" size="0.005" group="4"/>
    </body>
  </worldbody>
</mujoco>
