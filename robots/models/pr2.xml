<!--
  PR2 (Willow Garage), hand-written from primitive geoms.

  Kinematics, joint limits, masses and effort limits follow /work/shared/robot-facts.md (from
  pr2_description). Frames: the root body "base" is base_footprint on the floor, x forward.
  The base is quasi-holonomic: x/y slides + a yaw hinge driven by velocity actuators.
  The arm bodies and the torso carry gravcomp="1": the real PR2 arm and torso are passively
  counterbalanced by springs. Arm joints have a position actuator (kp) plus a velocity actuator
  (kv; its ctrl is the desired joint velocity, 0 = pure damping); each joint's total actuator
  torque is clamped to its effort limit by actuatorfrcrange.
  Gripper: two finger slides (0 .. 0.045 m each, fingertip gap = sum) coupled by an equality,
  driven through the fixed tendon "gripper" (length = fingertip gap [m]) by one force-limited
  position actuator: ctrl = target gap [m], forcerange = grip force [N].
  Contact bits (contype/conaffinity) are rewritten by the scene builder per robot.
-->
<mujoco model="pr2">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="pr2">
      <geom contype="2" conaffinity="1" condim="3" friction="0.8 0.005 0.0001" rgba="0.75 0.75 0.78 1"/>
      <joint damping="0.5" armature="0.2"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" density="0" group="1"/>
      </default>
      <default class="dark">
        <geom rgba="0.15 0.15 0.17 1"/>
      </default>
      <!-- rubber fingertip pads: high friction, torsional friction, stiff contact -->
      <default class="pad">
        <geom condim="4" friction="1.5 0.02 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001"
              priority="1" rgba="0.1 0.1 0.1 1"/>
      </default>
      <default class="finger">
        <joint type="slide" range="0 0.045" damping="150" armature="0.01"/>
      </default>
      <default class="arm">
        <joint armature="0.2"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="pr2">
      <joint name="base_x" type="slide" axis="1 0 0" damping="0" armature="0"/>
      <joint name="base_y" type="slide" axis="0 1 0" damping="0" armature="0"/>
      <joint name="base_yaw" type="hinge" axis="0 0 1" damping="0" armature="0"/>
      <site name="base_site" pos="0 0 0" size="0.02" group="3"/>
      <!-- base_link is +0.051 m above base_footprint; box 0.65 x 0.65, 116 kg -->
      <geom name="base_link" type="box" size="0.325 0.325 0.135" pos="0 0 0.186" mass="116"/>
      <geom name="base_front_mark" class="visual" type="box" size="0.01 0.2 0.01" pos="0.32 0 0.322"
            rgba="0.9 0.5 0.1 1"/>
      <geom class="visual" type="cylinder" size="0.055 0.02" pos="0.225 0.225 0.055" euler="1.5708 0 0" rgba="0.1 0.1 0.1 1"/>
      <geom class="visual" type="cylinder" size="0.055 0.02" pos="0.225 -0.225 0.055" euler="1.5708 0 0" rgba="0.1 0.1 0.1 1"/>
      <geom class="visual" type="cylinder" size="0.055 0.02" pos="-0.225 0.225 0.055" euler="1.5708 0 0" rgba="0.1 0.1 0.1 1"/>
      <geom class="visual" type="cylinder" size="0.055 0.02" pos="-0.225 -0.225 0.055" euler="1.5708 0 0" rgba="0.1 0.1 0.1 1"/>

      <body name="torso_lift_link" pos="-0.05 0 0.790675" gravcomp="1">
        <joint name="torso_lift_joint" type="slide" axis="0 0 1" range="0 0.33" damping="1000"
               armature="10"/>
        <geom name="torso" type="box" size="0.11 0.2 0.3" pos="-0.07 0 -0.1" mass="36.25"/>
        <geom class="visual" type="cylinder" size="0.05 0.07" pos="-0.02 0 0.27" rgba="0.3 0.3 0.32 1"/>

        <!-- left arm: fixed tucked shape (not actuated) -->
        <body name="l_arm_tucked" pos="0 0.188 0" gravcomp="1">
          <geom class="dark" type="capsule" fromto="0 0 -0.17 0 0 0.05" size="0.1" mass="25.8"/>
          <!-- folded inside the footprint: forearm ends 0.26 m ahead of the base centre -->
          <geom type="capsule" fromto="0.1 0 0 0.1 0 -0.28" size="0.065" mass="6"/>
          <geom class="dark" type="capsule" fromto="0.1 0 -0.28 0.24 -0.07 -0.19" size="0.05" mass="2.6"/>
          <geom class="dark" type="box" size="0.04 0.035 0.03" pos="0.27 -0.08 -0.17" mass="1"/>
        </body>

        <!-- right arm -->
        <body name="r_shoulder_pan_link" pos="0 -0.188 0" gravcomp="1">
          <joint name="r_shoulder_pan_joint" class="arm" type="hinge" axis="0 0 1" range="-2.285 0.715"
                 damping="10" actuatorfrcrange="-30 30"/>
          <geom name="r_shoulder_pan" class="dark" type="capsule" fromto="0 0 -0.17 0 0 0.05" size="0.1" mass="25.8"/>
          <body name="r_shoulder_lift_link" pos="0.1 0 0" gravcomp="1">
            <joint name="r_shoulder_lift_joint" class="arm" type="hinge" axis="0 1 0"
                   range="-0.5236 1.3963" damping="10" actuatorfrcrange="-30 30"/>
            <geom name="r_shoulder_lift" type="capsule" fromto="0 -0.06 0 0 0.06 0" size="0.08" mass="2.75"/>
            <body name="r_upper_arm_roll_link" pos="0 0 0" gravcomp="1">
              <joint name="r_upper_arm_roll_joint" class="arm" type="hinge" axis="1 0 0"
                     range="-3.9 0.8" damping="0.1" actuatorfrcrange="-30 30"/>
              <geom name="r_upper_arm" type="capsule" fromto="0.1 0 0 0.33 0 0" size="0.065" mass="6.02"/>
              <body name="r_elbow_flex_link" pos="0.4 0 0" gravcomp="1">
                <joint name="r_elbow_flex_joint" class="arm" type="hinge" axis="0 1 0"
                       range="-2.3213 0" damping="1" actuatorfrcrange="-30 30"/>
                <geom name="r_elbow" class="dark" type="capsule" fromto="0 -0.045 0 0 0.045 0" size="0.055" mass="1.9"/>
                <body name="r_forearm_roll_link" pos="0 0 0" gravcomp="1">
                  <joint name="r_forearm_roll_joint" class="arm" type="hinge" axis="1 0 0"
                         limited="false" damping="0.1" actuatorfrcrange="-30 30"/>
                  <geom name="r_forearm" type="capsule" fromto="0.07 0 0 0.26 0 0" size="0.05" mass="2.58"/>
                  <body name="r_wrist_flex_link" pos="0.321 0 0" gravcomp="1">
                    <joint name="r_wrist_flex_joint" class="arm" type="hinge" axis="0 1 0"
                           range="-2.18 0" damping="0.1" actuatorfrcrange="-10 10"/>
                    <geom name="r_wrist_flex" class="dark" type="capsule" fromto="0 -0.03 0 0 0.03 0" size="0.035" mass="0.61"/>
                    <body name="r_wrist_roll_link" pos="0 0 0" gravcomp="1">
                      <joint name="r_wrist_roll_joint" class="arm" type="hinge" axis="1 0 0"
                             limited="false" damping="0.1" actuatorfrcrange="-10 10"/>
                      <geom class="visual" type="cylinder" size="0.03 0.01" pos="0.03 0 0" euler="0 1.5708 0" rgba="0.3 0.3 0.3 1"/>
                      <inertial pos="0 0 0" mass="0.05" diaginertia="1e-4 1e-4 1e-4"/>
                      <!-- everything distal of the F/T site: palm, fingers (and a held object) -->
                      <body name="r_gripper_palm_link" pos="0 0 0" gravcomp="1">
                        <site name="r_ft_site" pos="0.04 0 0" size="0.01" group="3"/>
                        <geom name="r_palm" type="box" size="0.04 0.045 0.03" pos="0.08 0 0" mass="0.58"/>
                        <!-- tool frame: midway between the fingertips, +z along the fingers,
                             +y the closing axis -->
                        <site name="r_tool" pos="0.18 0 0" quat="0.70710678 0 0.70710678 0" size="0.008"
                              group="3" rgba="1 0 0 1"/>
                        <camera name="r_wrist_camera" pos="0.09 0 0.045" xyaxes="0 -1 0 0 0 1"
                                fovy="44.3"/>
                        <body name="r_gripper_l_finger_link" pos="0 0 0" gravcomp="1">
                          <joint name="r_gripper_l_finger_joint" class="finger" axis="0 1 0"/>
                          <geom name="r_l_finger" type="box" size="0.025 0.008 0.012" pos="0.14 0.02 0" mass="0.17"/>
                          <geom name="r_l_pad" class="pad" type="box" size="0.02 0.006 0.012" pos="0.18 0.006 0"
                                mass="0.044"/>
                        </body>
                        <body name="r_gripper_r_finger_link" pos="0 0 0" gravcomp="1">
                          <joint name="r_gripper_r_finger_joint" class="finger" axis="0 -1 0"/>
                          <geom name="r_r_finger" type="box" size="0.025 0.008 0.012" pos="0.14 -0.02 0" mass="0.17"/>
                          <geom name="r_r_pad" class="pad" type="box" size="0.02 0.006 0.012" pos="0.18 -0.006 0"
                                mass="0.044"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>

        <!-- head with pan/tilt and a Kinect-style camera (57 deg horizontal at 640x480:
             MuJoCo fovy is vertical, 2 atan(tan(28.5 deg) * 480/640) = 44.3 deg) -->
        <body name="head_pan_link" pos="-0.01707 0 0.38145" gravcomp="1">
          <joint name="head_pan_joint" type="hinge" axis="0 0 1" range="-3.007 3.007" damping="0.5"
                 armature="0.05"/>
          <geom name="head_pan" class="dark" type="cylinder" size="0.06 0.04" pos="0 0 0.0" mass="2"/>
          <body name="head_tilt_link" pos="0.068 0 0" gravcomp="1">
            <joint name="head_tilt_joint" type="hinge" axis="0 1 0" range="-0.4712 1.3963" damping="0.5"
                   armature="0.05"/>
            <geom name="head" type="box" size="0.09 0.14 0.07" pos="0.02 0 0.06" mass="3"/>
            <geom class="dark" type="box" size="0.03 0.14 0.025" pos="0.03 0 0.27" mass="0.5"/>
            <geom class="visual" type="box" size="0.01 0.01 0.08" pos="0.0 0 0.2"/>
            <camera name="head_camera" pos="0.065 0 0.29" xyaxes="0 -1 0 0 0 1" fovy="44.3"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <fixed name="gripper">
      <joint joint="r_gripper_l_finger_joint" coef="1"/>
      <joint joint="r_gripper_r_finger_joint" coef="1"/>
    </fixed>
  </tendon>

  <equality>
    <joint joint1="r_gripper_l_finger_joint" joint2="r_gripper_r_finger_joint" polycoef="0 1 0 0 0"
           solref="0.005 1"/>
  </equality>

  <actuator>
    <!-- base velocity servos (world-frame x, y and yaw rate) -->
    <velocity name="base_x" joint="base_x" kv="40000" ctrlrange="-0.6 0.6" forcerange="-3000 3000"/>
    <velocity name="base_y" joint="base_y" kv="40000" ctrlrange="-0.6 0.6" forcerange="-3000 3000"/>
    <velocity name="base_yaw" joint="base_yaw" kv="8000" ctrlrange="-1.0 1.0" forcerange="-2000 2000"/>
    <position name="torso_lift" joint="torso_lift_joint" kp="50000" kv="20000" ctrlrange="0 0.33"
              forcerange="-5000 5000"/>
    <!-- arm: position servos (kp) + velocity servos (kv) per joint -->
    <position name="r_shoulder_pan" joint="r_shoulder_pan_joint" kp="2400" ctrlrange="-2.285 0.715"/>
    <position name="r_shoulder_lift" joint="r_shoulder_lift_joint" kp="1200" ctrlrange="-0.5236 1.3963"/>
    <position name="r_upper_arm_roll" joint="r_upper_arm_roll_joint" kp="1000" ctrlrange="-3.9 0.8"/>
    <position name="r_elbow_flex" joint="r_elbow_flex_joint" kp="700" ctrlrange="-2.3213 0"/>
    <position name="r_forearm_roll" joint="r_forearm_roll_joint" kp="300"/>
    <position name="r_wrist_flex" joint="r_wrist_flex_joint" kp="300" ctrlrange="-2.18 0"/>
    <position name="r_wrist_roll" joint="r_wrist_roll_joint" kp="300"/>
    <velocity name="r_shoulder_pan_vel" joint="r_shoulder_pan_joint" kv="14" ctrlrange="-2.088 2.088"/>
    <velocity name="r_shoulder_lift_vel" joint="r_shoulder_lift_joint" kv="12" ctrlrange="-2.082 2.082"/>
    <velocity name="r_upper_arm_roll_vel" joint="r_upper_arm_roll_joint" kv="8" ctrlrange="-3.27 3.27"/>
    <velocity name="r_elbow_flex_vel" joint="r_elbow_flex_joint" kv="8" ctrlrange="-3.3 3.3"/>
    <velocity name="r_forearm_roll_vel" joint="r_forearm_roll_joint" kv="5" ctrlrange="-3.6 3.6"/>
    <velocity name="r_wrist_flex_vel" joint="r_wrist_flex_joint" kv="3" ctrlrange="-3.078 3.078"/>
    <velocity name="r_wrist_roll_vel" joint="r_wrist_roll_joint" kv="2" ctrlrange="-3.6 3.6"/>
    <!-- gripper: ctrl = target fingertip gap [m]; forcerange = grip force limit [N] (assumed max 50) -->
    <position name="gripper" tendon="gripper" kp="2000" ctrlrange="0 0.09" forcerange="-50 50"/>
    <position name="head_pan" joint="head_pan_joint" kp="30" kv="3" ctrlrange="-3.007 3.007"
              forcerange="-10 10"/>
    <position name="head_tilt" joint="head_tilt_joint" kp="30" kv="3" ctrlrange="-0.4712 1.3963"
              forcerange="-10 10"/>
  </actuator>

  <sensor>
    <force name="r_ft_force" site="r_ft_site"/>
    <torque name="r_ft_torque" site="r_ft_site"/>
  </sensor>
</mujoco>
