<!-- Three indicator lights on the cabinet top, one per button. Visual only (no contacts, no mass); physics.py
switches each between its "off" and "on" rgba/emission when its button is pressed. -->
<mujoco model="lights">
  <worldbody>
    <geom name="lights/red" type="sphere" size="0.018" pos="0.66 -0.08 0.15" class="visual" material="light_red"/>
    <geom name="lights/green" type="sphere" size="0.018" pos="0.66 -0.16 0.15" class="visual" material="light_green"/>
    <geom name="lights/blue" type="sphere" size="0.018" pos="0.66 -0.24 0.15" class="visual" material="light_blue"/>
  </worldbody>
</mujoco>
