<!-- Panda-like 7-DoF arm with a parallel two-finger gripper, authored from primitives.

Kinematics follow Franka Emika Panda (modified DH: d1=0.333, d3=0.316, a4=0.0825, a5=-0.0825, d5=0.384,
a7=0.088, flange 0.107 m) and its joint limits. Collision geometry is capsules/boxes only. All bodies have
gravity compensation (gravcomp="1"), so the joint-space position actuators only fight inertia and contacts.
Scene-agnostic: it only assumes a defaults class "arm" tree defined here and that it is placed in a
worldbody. Every body, joint, geom, site and actuator is named with the prefix "arm/" or "gripper/".
-->
<mujoco model="panda_like_arm">
  <default>
    <default class="arm">
      <joint armature="0.1" damping="1.0"/>
      <geom type="capsule" contype="2" conaffinity="1" group="0" rgba="0.92 0.92 0.95 1" friction="0.8 0.01 0.001"
            solref="0.004 1" solimp="0.95 0.99 0.001"/>
      <position ctrllimited="true" forcelimited="true"/>
      <default class="arm_big">
        <joint frictionloss="0.2"/>
        <position kp="4500" kv="450" forcerange="-87 87"/>
      </default>
      <default class="arm_small">
        <joint frictionloss="0.1"/>
        <position kp="2000" kv="200" forcerange="-12 12"/>
      </default>
      <default class="finger">
        <joint type="slide" range="0 0.04" armature="0.01" damping="4" frictionloss="0" solreflimit="0.005 1"
               solimplimit="0.95 0.99 0.001"/>
        <geom type="box" friction="1.5 0.02 0.002" condim="4" rgba="0.25 0.25 0.28 1" priority="1"/>
        <position kp="600" kv="0" ctrlrange="0 0.04" forcerange="-30 30"/>
      </default>
      <default class="arm_dark">
        <geom rgba="0.2 0.2 0.22 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="arm/link0" childclass="arm">
      <geom name="arm/link0_geom" type="cylinder" size="0.075 0.05" pos="0 0 0.05" class="arm_dark"/>
      <body name="arm/link1" pos="0 0 0.333" gravcomp="1">
        <inertial pos="0 -0.03 -0.07" mass="4.97" diaginertia="0.70 0.70 0.009"/>
        <joint name="arm/joint1" axis="0 0 1" range="-2.8973 2.8973" class="arm_big"/>
        <geom name="arm/link1_geom" size="0.06" fromto="0 0 -0.23 0 0 -0.06"/>
        <body name="arm/link2" quat="1 -1 0 0" gravcomp="1">
          <inertial pos="0 -0.07 0.03" mass="0.646" diaginertia="0.008 0.028 0.025"/>
          <joint name="arm/joint2" axis="0 0 1" range="-1.7628 1.7628" class="arm_big"/>
          <geom name="arm/link2_geom" size="0.06" fromto="0 0 -0.06 0 0 0.06"/>
          <geom name="arm/link2_upper" size="0.055" fromto="0 -0.06 0 0 -0.20 0"/>
          <body name="arm/link3" pos="0 -0.316 0" quat="1 1 0 0" gravcomp="1">
            <inertial pos="0.04 0.03 -0.07" mass="3.228" diaginertia="0.037 0.036 0.011"/>
            <joint name="arm/joint3" axis="0 0 1" range="-2.8973 2.8973" class="arm_big"/>
            <geom name="arm/link3_geom" size="0.055" fromto="0 0 -0.12 0 0 -0.02"/>
            <body name="arm/link4" pos="0.0825 0 0" quat="1 1 0 0" gravcomp="1">
              <inertial pos="-0.05 0.1 0.03" mass="3.587" diaginertia="0.026 0.027 0.01"/>
              <joint name="arm/joint4" axis="0 0 1" range="-3.0718 -0.0698" class="arm_big"/>
              <geom name="arm/link4_geom" size="0.055" fromto="0 0 -0.05 0 0 0.05"/>
              <body name="arm/link5" pos="-0.0825 0.384 0" quat="1 -1 0 0" gravcomp="1">
                <inertial pos="0 0.04 -0.11" mass="1.226" diaginertia="0.036 0.029 0.008"/>
                <joint name="arm/joint5" axis="0 0 1" range="-2.8973 2.8973" class="arm_small"/>
                <geom name="arm/link5_geom" size="0.05" fromto="0 0 -0.31 0 0 -0.08"/>
                <geom name="arm/link5_elbow" size="0.05" fromto="0 0.08 -0.31 0 0 -0.31"/>
                <body name="arm/link6" quat="1 1 0 0" gravcomp="1">
                  <inertial pos="0.06 -0.01 0.01" mass="1.666" diaginertia="0.002 0.004 0.005"/>
                  <joint name="arm/joint6" axis="0 0 1" range="-0.0175 3.7525" class="arm_small"/>
                  <geom name="arm/link6_geom" size="0.05" fromto="0 0 -0.04 0 0 0.04"/>
                  <geom name="arm/link6_arm" size="0.045" fromto="0 0 0 0.088 0 0"/>
                  <body name="arm/link7" pos="0.088 0 0" quat="1 1 0 0" gravcomp="1">
                    <inertial pos="0 0 0.08" mass="0.735" diaginertia="0.012 0.010 0.005"/>
                    <joint name="arm/joint7" axis="0 0 1" range="-2.8973 2.8973" class="arm_small"/>
                    <geom name="arm/link7_geom" type="cylinder" size="0.045 0.045" pos="0 0 0.06" class="arm_dark"/>
                    <body name="gripper/hand" pos="0 0 0.107" gravcomp="1">
                      <inertial pos="0 0 0.03" mass="0.73" diaginertia="0.0025 0.0003 0.0024"/>
                      <geom name="gripper/palm" type="box" size="0.025 0.065 0.03" pos="0 0 0.03"/>
                      <site name="gripper/ee" pos="0 0 0.15" size="0.006" rgba="1 0.5 0 1" group="4"/>
                      <body name="gripper/left_finger" pos="0 0 0.0" gravcomp="1">
                        <inertial pos="0 0.005 0.11" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
                        <joint name="gripper/left_finger_joint" axis="0 1 0" class="finger"/>
                        <geom name="gripper/left_pad" size="0.012 0.005 0.0525" pos="0 0.005 0.1125" class="finger"/>
                      </body>
                      <body name="gripper/right_finger" pos="0 0 0.0" gravcomp="1">
                        <inertial pos="0 -0.005 0.11" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
                        <joint name="gripper/right_finger_joint" axis="0 -1 0" class="finger"/>
                        <geom name="gripper/right_pad" size="0.012 0.005 0.0525" pos="0 -0.005 0.1125" class="finger"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="arm/act1" joint="arm/joint1" ctrlrange="-2.8973 2.8973" class="arm_big"/>
    <position name="arm/act2" joint="arm/joint2" ctrlrange="-1.7628 1.7628" class="arm_big"/>
    <position name="arm/act3" joint="arm/joint3" ctrlrange="-2.8973 2.8973" class="arm_big"/>
    <position name="arm/act4" joint="arm/joint4" ctrlrange="-3.0718 -0.0698" class="arm_big"/>
    <position name="arm/act5" joint="arm/joint5" ctrlrange="-2.8973 2.8973" class="arm_small"/>
    <position name="arm/act6" joint="arm/joint6" ctrlrange="-0.0175 3.7525" class="arm_small"/>
    <position name="arm/act7" joint="arm/joint7" ctrlrange="-2.8973 2.8973" class="arm_small"/>
    <position name="gripper/left_act" joint="gripper/left_finger_joint" class="finger"/>
    <position name="gripper/right_act" joint="gripper/right_finger_joint" class="finger"/>
  </actuator>

  <contact>
    <exclude body1="gripper/hand" body2="gripper/left_finger"/>
    <exclude body1="gripper/hand" body2="gripper/right_finger"/>
  </contact>
</mujoco>
