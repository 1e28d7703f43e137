<!--
  Gorilla-Robot-II-class brachiation robot for brachi. See README.md beside this file for how
  every number was chosen. Units: m, kg, rad, N, N m.

  Frame at qpos0: the robot faces +y, its right side is +x, z is up; both arms point straight
  up (the hanging pose), both legs hang straight down. Hinge axes are mirrored left/right so
  that one angle gives mirror-symmetric motion on both sides:
    shoulder_pitch +  swings the arm forward (+y)      elbow +       flexes the forearm forward
    shoulder_roll  +  abducts the arm (away from body)  shoulder_yaw + turns the arm outward
    hip_pitch      +  swings the leg forward (+y)      knee +        flexes the shank back
    hip_roll       +  abducts the leg                  hip_yaw +     turns the toes outward
    ankle_pitch    +  raises the toes                  ankle_roll +  turns the sole outward
-->
<mujoco model="gorilla_ii">
  <compiler angle="radian" autolimits="true"/>
  <!-- actuator user[0]: the servo's no-load speed, rad/s (see README.md, Servos) -->
  <size nuser_actuator="1"/>

  <default>
    <default class="gorilla">
      <joint type="hinge" armature="0.02" damping="0.5" frictionloss="0.05"/>
      <geom contype="1" conaffinity="0" condim="3" friction="0.8 0.02 0.01" rgba="0.25 0.27 0.3 1"/>
      <site group="4" rgba="1 0.4 0 1" size="0.012"/>
      <position dampratio="1.0" forcelimited="true"/>
      <default class="arm_servo">
        <!-- stall 90 N m, no-load 6 rad/s: back-EMF 15 N m s/rad + 0.5 friction -->
        <joint damping="15.5"/>
        <position kp="400" forcerange="-90 90" user="6"/>
      </default>
      <default class="yaw_servo">
        <!-- stall 40 N m, no-load 8 rad/s: back-EMF 5 N m s/rad + 0.5 friction -->
        <joint damping="5.5"/>
        <position kp="200" forcerange="-40 40" user="8"/>
      </default>
      <default class="hip_servo">
        <!-- stall 70 N m, no-load 7 rad/s: back-EMF 10 N m s/rad + 0.5 friction -->
        <joint damping="10.5"/>
        <position kp="300" forcerange="-70 70" user="7"/>
      </default>
      <default class="hip_minor_servo">
        <!-- stall 40 N m, no-load 8 rad/s: back-EMF 5 N m s/rad + 0.5 friction -->
        <joint damping="5.5"/>
        <position kp="200" forcerange="-40 40" user="8"/>
      </default>
      <default class="ankle_servo">
        <!-- stall 20 N m, no-load 10 rad/s: back-EMF 2 N m s/rad + 0.5 friction -->
        <joint damping="2.5"/>
        <position kp="100" forcerange="-20 20" user="10"/>
      </default>
      <default class="marker">
        <site type="sphere" size="0.015" group="3" rgba="1 0.9 0.1 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- the free joint is added where the robot is attached to the ladder arena -->
    <body name="torso" childclass="gorilla">
      <!-- trunk 0.30 x 0.15 x 0.42 m: electronics, battery and the motor drivers -->
      <geom name="trunk" type="box" size="0.15 0.075 0.21" mass="7.0" rgba="0.3 0.32 0.36 1"/>
      <geom name="head" type="sphere" size="0.075" pos="0 0.01 0.31" mass="1.2"/>
      <site name="neck" class="marker" pos="0 0 0.22"/>
      <site name="pelvis" class="marker" pos="0 0 -0.21"/>

      <!-- right arm (+x) -->
      <body name="upper_arm_r" pos="0.19 0 0.17">
        <joint name="shoulder_pitch_r" class="arm_servo" axis="-1 0 0" range="-1.2 3.3"/>
        <joint name="shoulder_roll_r" class="arm_servo" axis="0 1 0" range="-0.6 1.6"/>
        <joint name="shoulder_yaw_r" class="yaw_servo" axis="0 0 1" range="-1.7 1.7"/>
        <geom name="upper_arm_r" type="capsule" fromto="0 0 0 0 0 0.24" size="0.04" mass="1.3"/>
        <site name="shoulder_r" class="marker" pos="0 0 0"/>
        <body name="forearm_r" pos="0 0 0.24">
          <joint name="elbow_r" class="arm_servo" axis="-1 0 0" range="-0.05 2.5"/>
          <geom name="forearm_r" type="capsule" fromto="0 0 0 0 0 0.17" size="0.035" mass="0.9"/>
          <site name="elbow_r" class="marker" pos="0 0 0"/>
          <body name="hand_r" pos="0 0 0.22">
            <!-- palm below the bar; grip axis along x, 0.05 m above the wrist -->
            <geom name="palm_r" type="capsule" fromto="-0.035 0 0.005 0.035 0 0.005" size="0.02"
                  mass="0.4"/>
            <site name="wrist_r" pos="0 0 0" size="0.01"/>
            <site name="grip_r" pos="0 0 0.05" size="0.01" rgba="0 1 0 1"/>
            <site name="hand_r" class="marker" pos="0 0 0.05"/>
          </body>
        </body>
      </body>

      <!-- left arm (-x), mirror of the right -->
      <body name="upper_arm_l" pos="-0.19 0 0.17">
        <joint name="shoulder_pitch_l" class="arm_servo" axis="-1 0 0" range="-1.2 3.3"/>
        <joint name="shoulder_roll_l" class="arm_servo" axis="0 -1 0" range="-0.6 1.6"/>
        <joint name="shoulder_yaw_l" class="yaw_servo" axis="0 0 -1" range="-1.7 1.7"/>
        <geom name="upper_arm_l" type="capsule" fromto="0 0 0 0 0 0.24" size="0.04" mass="1.3"/>
        <site name="shoulder_l" class="marker" pos="0 0 0"/>
        <body name="forearm_l" pos="0 0 0.24">
          <joint name="elbow_l" class="arm_servo" axis="-1 0 0" range="-0.05 2.5"/>
          <geom name="forearm_l" type="capsule" fromto="0 0 0 0 0 0.17" size="0.035" mass="0.9"/>
          <site name="elbow_l" class="marker" pos="0 0 0"/>
          <body name="hand_l" pos="0 0 0.22">
            <geom name="palm_l" type="capsule" fromto="-0.035 0 0.005 0.035 0 0.005" size="0.02"
                  mass="0.4"/>
            <site name="wrist_l" pos="0 0 0" size="0.01"/>
            <site name="grip_l" pos="0 0 0.05" size="0.01" rgba="0 1 0 1"/>
            <site name="hand_l" class="marker" pos="0 0 0.05"/>
          </body>
        </body>
      </body>

      <!-- right leg -->
      <body name="thigh_r" pos="0.085 0 -0.23">
        <joint name="hip_yaw_r" class="hip_minor_servo" axis="0 0 -1" range="-0.8 0.8"/>
        <joint name="hip_roll_r" class="hip_minor_servo" axis="0 -1 0" range="-0.4 0.8"/>
        <joint name="hip_pitch_r" class="hip_servo" axis="1 0 0" range="-1.0 2.2"/>
        <geom name="thigh_r" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.045" mass="1.6"/>
        <body name="shank_r" pos="0 0 -0.2">
          <joint name="knee_r" class="hip_servo" axis="-1 0 0" range="-0.05 2.3"/>
          <geom name="shank_r" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.04" mass="1.1"/>
          <site name="knee_r" class="marker" pos="0 0 0"/>
          <body name="foot_r" pos="0 0 -0.2">
            <joint name="ankle_pitch_r" class="ankle_servo" axis="1 0 0" range="-0.8 0.8"/>
            <joint name="ankle_roll_r" class="ankle_servo" axis="0 -1 0" range="-0.4 0.4"/>
            <geom name="foot_r" type="box" pos="0 0.03 -0.02" size="0.05 0.09 0.02" mass="0.5"/>
            <site name="ankle_r" class="marker" pos="0 0 0"/>
          </body>
        </body>
      </body>

      <!-- left leg, mirror of the right -->
      <body name="thigh_l" pos="-0.085 0 -0.23">
        <joint name="hip_yaw_l" class="hip_minor_servo" axis="0 0 1" range="-0.8 0.8"/>
        <joint name="hip_roll_l" class="hip_minor_servo" axis="0 1 0" range="-0.4 0.8"/>
        <joint name="hip_pitch_l" class="hip_servo" axis="1 0 0" range="-1.0 2.2"/>
        <geom name="thigh_l" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.045" mass="1.6"/>
        <body name="shank_l" pos="0 0 -0.2">
          <joint name="knee_l" class="hip_servo" axis="-1 0 0" range="-0.05 2.3"/>
          <geom name="shank_l" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.04" mass="1.1"/>
          <site name="knee_l" class="marker" pos="0 0 0"/>
          <body name="foot_l" pos="0 0 -0.2">
            <joint name="ankle_pitch_l" class="ankle_servo" axis="1 0 0" range="-0.8 0.8"/>
            <joint name="ankle_roll_l" class="ankle_servo" axis="0 1 0" range="-0.4 0.4"/>
            <geom name="foot_l" type="box" pos="0 0.03 -0.02" size="0.05 0.09 0.02" mass="0.5"/>
            <site name="ankle_l" class="marker" pos="0 0 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="shoulder_pitch_r" joint="shoulder_pitch_r" class="arm_servo" ctrlrange="-1.2 3.3"/>
    <position name="shoulder_roll_r" joint="shoulder_roll_r" class="arm_servo" ctrlrange="-0.6 1.6"/>
    <position name="shoulder_yaw_r" joint="shoulder_yaw_r" class="yaw_servo" ctrlrange="-1.7 1.7"/>
    <position name="elbow_r" joint="elbow_r" class="arm_servo" ctrlrange="-0.05 2.5"/>
    <position name="shoulder_pitch_l" joint="shoulder_pitch_l" class="arm_servo" ctrlrange="-1.2 3.3"/>
    <position name="shoulder_roll_l" joint="shoulder_roll_l" class="arm_servo" ctrlrange="-0.6 1.6"/>
    <position name="shoulder_yaw_l" joint="shoulder_yaw_l" class="yaw_servo" ctrlrange="-1.7 1.7"/>
    <position name="elbow_l" joint="elbow_l" class="arm_servo" ctrlrange="-0.05 2.5"/>
    <position name="hip_yaw_r" joint="hip_yaw_r" class="hip_minor_servo" ctrlrange="-0.8 0.8"/>
    <position name="hip_roll_r" joint="hip_roll_r" class="hip_minor_servo" ctrlrange="-0.4 0.8"/>
    <position name="hip_pitch_r" joint="hip_pitch_r" class="hip_servo" ctrlrange="-1.0 2.2"/>
    <position name="knee_r" joint="knee_r" class="hip_servo" ctrlrange="-0.05 2.3"/>
    <position name="ankle_pitch_r" joint="ankle_pitch_r" class="ankle_servo" ctrlrange="-0.8 0.8"/>
    <position name="ankle_roll_r" joint="ankle_roll_r" class="ankle_servo" ctrlrange="-0.4 0.4"/>
    <position name="hip_yaw_l" joint="hip_yaw_l" class="hip_minor_servo" ctrlrange="-0.8 0.8"/>
    <position name="hip_roll_l" joint="hip_roll_l" class="hip_minor_servo" ctrlrange="-0.4 0.8"/>
    <position name="hip_pitch_l" joint="hip_pitch_l" class="hip_servo" ctrlrange="-1.0 2.2"/>
    <position name="knee_l" joint="knee_l" class="hip_servo" ctrlrange="-0.05 2.3"/>
    <position name="ankle_pitch_l" joint="ankle_pitch_l" class="ankle_servo" ctrlrange="-0.8 0.8"/>
    <position name="ankle_roll_l" joint="ankle_roll_l" class="ankle_servo" ctrlrange="-0.4 0.4"/>
  </actuator>

  <sensor>
    <!-- wrist force/torque sensors: the arm's load tells whether its hand holds a bar -->
    <force name="wrist_force_r" site="wrist_r"/>
    <torque name="wrist_torque_r" site="wrist_r"/>
    <force name="wrist_force_l" site="wrist_l"/>
    <torque name="wrist_torque_l" site="wrist_l"/>
  </sensor>
</mujoco>
