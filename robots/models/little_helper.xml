<!--
  Little Helper (Aalborg University): KUKA LWR 4+ on a Neobotix MP-L655 differential-drive base,
  Schunk WSG-50 gripper, hand-written from primitive geoms.

  LWR kinematics, limits, masses and efforts follow /work/shared/robot-facts.md. Modelling
  choices (no verified source, kept here and in robots/profiles.py):
    * base footprint 1.2 x 0.72 m (larger than the ~1.0 x 0.65 m MP-L655) so that the free rear
      half of the deck holds a 0.6 x 0.7 m carrying platform; deck top 0.55 m; base mass 200 kg;
    * arm mounted on the front half at (0.35, 0, 0.55) in the base frame;
    * a fixed mast camera at (0.14, -0.32, 1.5) pitched 40 deg down and turned 15 deg to the
      left, plus a wrist camera.
  The root body "base" is the footprint centre on the floor, x forward. The base is modelled as
  x/y slides + a yaw hinge driven by velocity actuators; the differential constraint (no
  sideways motion) is enforced by the navigation controller, which only commands a forward
  speed along the heading and a yaw rate.
  Arm joints: position servo (kp) + velocity servo (kv; ctrl = desired joint velocity, 0 = pure
  damping); total actuator torque per joint clamped to its effort by actuatorfrcrange. The arm
  carries gravcomp="1" (the KUKA joint controller compensates gravity).
  WSG-50: two jaw slides (each 0.0027 .. 0.055 m from the centre line, gap = sum) coupled by an
  equality, driven through the tendon "gripper" (length = jaw gap [m]) by one position actuator:
  ctrl = target gap [m], forcerange = grip force [N] (WSG-50: 5 .. 80 N).
-->
<mujoco model="little_helper">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="lh">
      <geom contype="2" conaffinity="1" condim="3" friction="0.8 0.005 0.0001" rgba="0.9 0.55 0.1 1"/>
      <joint damping="0.5" armature="0.2"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" density="0" group="1"/>
      </default>
      <default class="lwr">
        <geom rgba="0.95 0.45 0.05 1"/>
        <joint armature="0.5" damping="1"/>
      </default>
      <default class="grey">
        <geom rgba="0.55 0.57 0.6 1"/>
      </default>
      <default class="pad">
        <geom condim="4" friction="1.5 0.02 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001"
              priority="1" rgba="0.1 0.1 0.1 1"/>
      </default>
      <default class="jaw">
        <!-- armature 0.1 (reflected drive inertia): with 0.01 the light jaws chatter on a squeezed
             box at 25-60 N (a contact limit cycle at dt = 2 ms) -->
        <joint type="slide" range="0.0027 0.055" damping="150" armature="0.1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="lh">
      <joint name="base_x" type="slide" axis="1 0 0" damping="0" armature="0"/>
      <joint name="base_y" type="slide" axis="0 1 0" damping="0" armature="0"/>
      <joint name="base_yaw" type="hinge" axis="0 0 1" damping="0" armature="0"/>
      <site name="base_site" pos="0 0 0" size="0.02" group="3"/>
      <!-- Neobotix base: footprint 1.2 x 0.72 (modelling choice), deck top at 0.55 m (the
           chassis box ends 5 mm lower so that the platform plate's top face is the deck top) -->
      <geom name="chassis" class="grey" type="box" size="0.6 0.36 0.2425" pos="0 0 0.3025" mass="200"/>
      <geom name="front_mark" class="visual" type="box" size="0.004 0.25 0.04" pos="0.6 0 0.35"
            rgba="0.9 0.9 0.1 1"/>
      <geom class="visual" type="cylinder" size="0.09 0.03" pos="0 0.33 0.09" euler="1.5708 0 0" rgba="0.1 0.1 0.1 1"/>
      <geom class="visual" type="cylinder" size="0.09 0.03" pos="0 -0.33 0.09" euler="1.5708 0 0" rgba="0.1 0.1 0.1 1"/>
      <geom class="visual" type="sphere" size="0.04" pos="0.5 0.26 0.04" rgba="0.1 0.1 0.1 1"/>
      <geom class="visual" type="sphere" size="0.04" pos="0.5 -0.26 0.04" rgba="0.1 0.1 0.1 1"/>
      <geom class="visual" type="sphere" size="0.04" pos="-0.5 0.26 0.04" rgba="0.1 0.1 0.1 1"/>
      <geom class="visual" type="sphere" size="0.04" pos="-0.5 -0.26 0.04" rgba="0.1 0.1 0.1 1"/>
      <!-- camera mast (modelling choice) -->
      <geom name="mast" class="grey" type="cylinder" size="0.02 0.475" pos="0.1 -0.32 1.025" mass="2"/>
      <geom class="visual" type="box" size="0.03 0.07 0.02" pos="0.11 -0.32 1.52" rgba="0.15 0.15 0.17 1"/>
      <!-- Kinect-class camera (57 deg horizontal at 640x480 -> fovy 44.3), pitched 40 deg down and
           turned 15 deg towards the robot's centre line -->
      <camera name="mast_camera" pos="0.14 -0.32 1.5" xyaxes="0.2588 -0.9659 0 0.6209 0.1664 0.766"
              fovy="44.3"/>
      <!-- platform camera (modelling choice): on the mast, looking back and down at the carrying
           platform, so the robot can see what it carries (perception uses every fixed robot camera) -->
      <camera name="platform_camera" pos="0.06 -0.32 1.52"
              xyaxes="0.6644 0.7474 0 -0.6694 0.5950 0.4447" fovy="58"/>

      <!-- KUKA LWR 4+, link0 on the deck; at zero the arm stands straight up -->
      <body name="lwr_link0" pos="0.35 0 0.55" childclass="lwr">
        <geom name="lwr_link0" type="cylinder" size="0.075 0.06" pos="0 0 0.05" mass="1.21"/>
        <body name="lwr_link1" pos="0 0 0.11" gravcomp="1">
          <joint name="lwr_j1" type="hinge" axis="0 0 1" range="-2.967 2.967" actuatorfrcrange="-176 176"/>
          <geom name="lwr_link1" type="capsule" fromto="0 0 0.03 0 0 0.2005" size="0.065" mass="2.3"/>
          <body name="lwr_link2" pos="0 0 0.2005" gravcomp="1">
            <joint name="lwr_j2" type="hinge" axis="0 -1 0" range="-2.094 2.094" actuatorfrcrange="-176 176"/>
            <geom name="lwr_link2" type="capsule" fromto="0 0 0 0 0 0.17" size="0.065" mass="2.3"/>
            <body name="lwr_link3" pos="0 0 0.2" gravcomp="1">
              <joint name="lwr_j3" type="hinge" axis="0 0 1" range="-2.967 2.967" actuatorfrcrange="-100 100"/>
              <geom name="lwr_link3" type="capsule" fromto="0 0 0.03 0 0 0.2" size="0.06" mass="2.3"/>
              <body name="lwr_link4" pos="0 0 0.2" gravcomp="1">
                <joint name="lwr_j4" type="hinge" axis="0 1 0" range="-2.094 2.094" actuatorfrcrange="-100 100"/>
                <geom name="lwr_link4" type="capsule" fromto="0 0 0 0 0 0.17" size="0.06" mass="2.3"/>
                <body name="lwr_link5" pos="0 0 0.2" gravcomp="1">
                  <joint name="lwr_j5" type="hinge" axis="0 0 1" range="-2.967 2.967" actuatorfrcrange="-100 100"/>
                  <geom name="lwr_link5" type="capsule" fromto="0 0 0.03 0 0 0.17" size="0.055" mass="1.6"/>
                  <body name="lwr_link6" pos="0 0 0.19" gravcomp="1">
                    <joint name="lwr_j6" type="hinge" axis="0 -1 0" range="-2.094 2.094" actuatorfrcrange="-38 38"/>
                    <geom name="lwr_link6" type="sphere" size="0.06" mass="1.49"/>
                    <body name="lwr_link7" pos="0 0 0.078" gravcomp="1">
                      <joint name="lwr_j7" type="hinge" axis="0 0 1" range="-2.967 2.967" actuatorfrcrange="-38 38"/>
                      <geom name="lwr_flange" class="grey" type="cylinder" size="0.04 0.006" pos="0 0 -0.006" mass="0.11"/>
                      <!-- F/T sensor between flange and gripper; its site measures everything distal -->
                      <body name="wsg_link" pos="0 0 0" gravcomp="1">
                        <site name="ft_site" pos="0 0 0" size="0.01" group="3"/>
                        <geom name="ft_sensor" class="grey" type="cylinder" size="0.04 0.015" pos="0 0 0.015" mass="0.25"/>
                        <!-- WSG-50 housing (jaws move along y) -->
                        <geom name="wsg_body" class="grey" type="box" size="0.025 0.073 0.036" pos="0 0 0.066" mass="1.0"/>
                        <!-- tool frame: midway between the jaw pads, +z along the fingers, +y closing -->
                        <site name="tool" pos="0 0 0.155" size="0.008" group="3" rgba="1 0 0 1"/>
                        <camera name="wrist_camera" pos="0.05 0 0.07" xyaxes="1 0 0 0 -1 0" fovy="44.3"/>
                        <geom class="visual" type="box" size="0.012 0.02 0.012" pos="0.04 0 0.07" rgba="0.15 0.15 0.17 1"/>
                        <body name="wsg_left_jaw" pos="0 0 0.102" gravcomp="1">
                          <joint name="wsg_left_joint" class="jaw" axis="0 1 0"/>
                          <geom name="wsg_left_finger" class="grey" type="box" size="0.012 0.008 0.015" pos="0 0.016 0.015" mass="0.08"/>
                          <geom name="wsg_left_pad" class="pad" type="box" size="0.012 0.005 0.025" pos="0 0.005 0.053" mass="0.02"/>
                        </body>
                        <body name="wsg_right_jaw" pos="0 0 0.102" gravcomp="1">
                          <joint name="wsg_right_joint" class="jaw" axis="0 -1 0"/>
                          <geom name="wsg_right_finger" class="grey" type="box" size="0.012 0.008 0.015" pos="0 -0.016 0.015" mass="0.08"/>
                          <geom name="wsg_right_pad" class="pad" type="box" size="0.012 0.005 0.025" pos="0 -0.005 0.053" mass="0.02"/>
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
    </body>
  </worldbody>

  <tendon>
    <fixed name="gripper">
      <joint joint="wsg_left_joint" coef="1"/>
      <joint joint="wsg_right_joint" coef="1"/>
    </fixed>
  </tendon>

  <equality>
    <joint joint1="wsg_left_joint" joint2="wsg_right_joint" polycoef="0 1 0 0 0" solref="0.005 1"/>
  </equality>

  <actuator>
    <!-- base velocity servos (world-frame x, y and yaw rate); total mass about 220 kg -->
    <velocity name="base_x" joint="base_x" kv="60000" ctrlrange="-1.0 1.0" forcerange="-4000 4000"/>
    <velocity name="base_y" joint="base_y" kv="60000" ctrlrange="-1.0 1.0" forcerange="-4000 4000"/>
    <velocity name="base_yaw" joint="base_yaw" kv="10000" ctrlrange="-1.2 1.2" forcerange="-3000 3000"/>
    <position name="lwr_j1" joint="lwr_j1" kp="3000" ctrlrange="-2.967 2.967"/>
    <position name="lwr_j2" joint="lwr_j2" kp="3000" ctrlrange="-2.094 2.094"/>
    <position name="lwr_j3" joint="lwr_j3" kp="1500" ctrlrange="-2.967 2.967"/>
    <position name="lwr_j4" joint="lwr_j4" kp="1500" ctrlrange="-2.094 2.094"/>
    <position name="lwr_j5" joint="lwr_j5" kp="600" ctrlrange="-2.967 2.967"/>
    <position name="lwr_j6" joint="lwr_j6" kp="400" ctrlrange="-2.094 2.094"/>
    <position name="lwr_j7" joint="lwr_j7" kp="200" ctrlrange="-2.967 2.967"/>
    <velocity name="lwr_j1_vel" joint="lwr_j1" kv="80" ctrlrange="-1.92 1.92"/>
    <velocity name="lwr_j2_vel" joint="lwr_j2" kv="80" ctrlrange="-1.92 1.92"/>
    <velocity name="lwr_j3_vel" joint="lwr_j3" kv="40" ctrlrange="-2.234 2.234"/>
    <velocity name="lwr_j4_vel" joint="lwr_j4" kv="40" ctrlrange="-2.234 2.234"/>
    <velocity name="lwr_j5_vel" joint="lwr_j5" kv="17" ctrlrange="-3.56 3.56"/>
    <velocity name="lwr_j6_vel" joint="lwr_j6" kv="10" ctrlrange="-3.211 3.211"/>
    <velocity name="lwr_j7_vel" joint="lwr_j7" kv="8" ctrlrange="-3.211 3.211"/>
    <position name="gripper" tendon="gripper" kp="2000" ctrlrange="0.0054 0.11" forcerange="-80 80"/>
  </actuator>

  <sensor>
    <force name="ft_force" site="ft_site"/>
    <torque name="ft_torque" site="ft_site"/>
  </sensor>
</mujoco>
