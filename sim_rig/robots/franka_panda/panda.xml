<mujoco model="franka_panda">
  <!-- Franka Emika Panda (7-DOF) with a parallel gripper whose finger pads carry GelSight-sized pads.
       Body frames follow the published modified-DH table (Craig convention): each body sits at
       (a, -sin(alpha) d, cos(alpha) d) with quat RotX(alpha). Sources: README.md. -->
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.001" integrator="implicitfast"/>

  <default>
    <default class="panda">
      <material specular="0.4" shininess="0.3"/>
      <joint axis="0 0 1" armature="0.1" damping="1" actuatorgravcomp="true"/>
      <position inheritrange="1" dampratio="1"/>
      <site group="4" rgba="1 0.3 0.3 1" size="0.004"/>
      <default class="shoulder">
        <position kp="4500" forcerange="-87 87"/>
      </default>
      <default class="elbow">
        <position kp="3500" forcerange="-87 87"/>
      </default>
      <default class="wrist">
        <position kp="2000" forcerange="-12 12"/>
      </default>
      <default class="finger">
        <joint axis="0 1 0" type="slide" range="0 0.04" armature="0.005" damping="2"/>
      </default>
      <default class="visual">
        <geom type="capsule" contype="0" conaffinity="0" group="2" density="0" material="white"/>
      </default>
      <default class="collision">
        <geom type="capsule" group="3" density="0"/>
      </default>
      <default class="pad">
        <geom type="box" group="2" density="0" material="gel" size="0.00715 0.0015 0.0093"
            pos="0 0.0015 0.045" friction="1.2 0.005 0.0001" condim="4" solref="0.01 1"
            solimp="0.9 0.95 0.002"/>
      </default>
    </default>
  </default>

  <asset>
    <material class="panda" name="white" rgba="0.95 0.95 0.95 1"/>
    <material class="panda" name="black" rgba="0.2 0.2 0.2 1"/>
    <material class="panda" name="gel" rgba="0.78 0.76 0.72 0.8" specular="0.05" shininess="0.05"/>
  </asset>

  <worldbody>
    <body name="link0" childclass="panda">
      <inertial pos="-0.041018 -0.00014 0.049974" mass="0.629769"
          fullinertia="0.00315 0.00388 0.004285 8.2904e-7 0.00015 8.2299e-6"/>
      <geom class="visual" type="cylinder" size="0.09 0.04" pos="-0.03 0 0.04" material="black"/>
      <geom class="visual" fromto="0 0 0.06 0 0 0.12" size="0.07"/>
      <geom class="collision" type="cylinder" size="0.09 0.04" pos="-0.03 0 0.04"/>
      <geom class="collision" fromto="0 0 0.06 0 0 0.12" size="0.07"/>
      <body name="link1" pos="0 0 0.333" gravcomp="1">
        <inertial pos="0.003875 0.002081 -0.04762" mass="4.970684"
            fullinertia="0.70337 0.70661 0.009117 -0.000139 0.006772 0.019169"/>
        <joint name="joint1" range="-2.8973 2.8973"/>
        <geom class="visual" fromto="0 0 -0.16 0 0 -0.06" size="0.06"/>
        <geom class="visual" fromto="0 -0.06 0 0 0.06 0" size="0.06"/>
        <geom class="collision" fromto="0 0 -0.16 0 0 -0.06" size="0.06"/>
        <geom class="collision" fromto="0 -0.06 0 0 0.06 0" size="0.06"/>
        <body name="link2" quat="0.7071068 -0.7071068 0 0" gravcomp="1">
          <inertial pos="-0.003141 -0.02872 0.003495" mass="0.646926"
              fullinertia="0.007962 0.02811 0.025995 -0.003925 0.010254 0.000704"/>
          <joint name="joint2" range="-1.7628 1.7628"/>
          <geom class="visual" fromto="0 -0.06 0 0 -0.14 0" size="0.06"/>
          <geom class="collision" fromto="0 -0.06 0 0 -0.14 0" size="0.06"/>
          <body name="link3" pos="0 -0.316 0" quat="0.7071068 0.7071068 0 0" gravcomp="1">
            <inertial pos="0.027518 0.039252 -0.066502" mass="3.228604"
                fullinertia="0.037242 0.036155 0.01083 -0.004761 -0.011396 -0.012805"/>
            <joint name="joint3" range="-2.8973 2.8973"/>
            <geom class="visual" fromto="0 0 -0.1 0 0 -0.03" size="0.06"/>
            <geom class="visual" fromto="0.0825 0.055 0 0.0825 -0.055 0" size="0.055" material="black"/>
            <geom class="collision" fromto="0 0 -0.1 0 0 -0.03" size="0.06"/>
            <geom class="collision" fromto="0.0825 0.055 0 0.0825 -0.055 0" size="0.055"/>
            <body name="link4" pos="0.0825 0 0" quat="0.7071068 0.7071068 0 0" gravcomp="1">
              <inertial pos="-0.05317 0.104419 0.027454" mass="3.587895"
                  fullinertia="0.025853 0.019552 0.028323 0.007796 -0.001332 0.008641"/>
              <joint name="joint4" range="-3.0718 -0.0698"/>
              <geom class="visual" fromto="-0.0825 0.12 0 -0.0825 0.2 0" size="0.055"/>
              <geom class="visual" fromto="0 0.05 0 -0.0825 0.12 0" size="0.055"/>
              <geom class="collision" fromto="-0.0825 0.12 0 -0.0825 0.2 0" size="0.055"/>
              <geom class="collision" fromto="0 0.05 0 -0.0825 0.12 0" size="0.055"/>
              <body name="link5" pos="-0.0825 0.384 0" quat="0.7071068 -0.7071068 0 0" gravcomp="1">
                <inertial pos="-0.011953 0.041065 -0.038437" mass="1.225946"
                    fullinertia="0.035549 0.029474 0.008627 -0.002117 -0.004037 0.000229"/>
                <joint name="joint5" range="-2.8973 2.8973"/>
                <geom class="visual" fromto="0 0 -0.17 0 0 -0.06" size="0.05"/>
                <geom class="visual" fromto="0 0.07 -0.23 0 0.07 -0.08" size="0.03"/>
                <geom class="collision" fromto="0 0 -0.17 0 0 -0.06" size="0.05"/>
                <geom class="collision" fromto="0 0.07 -0.23 0 0.07 -0.08" size="0.03"/>
                <body name="link6" quat="0.7071068 0.7071068 0 0" gravcomp="1">
                  <inertial pos="0.060149 -0.014117 -0.010517" mass="1.666555"
                      fullinertia="0.001964 0.004354 0.005433 0.000109 -0.001158 0.000341"/>
                  <joint name="joint6" range="-0.0175 3.7525"/>
                  <geom class="visual" fromto="0 0 -0.05 0 0 0.01" size="0.05" material="black"/>
                  <geom class="visual" fromto="0.01 0 0 0.088 0 0" size="0.045"/>
                  <geom class="collision" fromto="0 0 -0.05 0 0 0.01" size="0.05"/>
                  <geom class="collision" fromto="0.01 0 0 0.088 0 0" size="0.045"/>
                  <body name="link7" pos="0.088 0 0" quat="0.7071068 0.7071068 0 0" gravcomp="1">
                    <inertial pos="0.010517 -0.004252 0.061597" mass="0.735522"
                        fullinertia="0.012516 0.010027 0.004815 -0.000428 -0.001196 -0.000741"/>
                    <joint name="joint7" range="-2.8973 2.8973"/>
                    <geom class="visual" fromto="0 0 -0.02 0 0 0.07" size="0.045"/>
                    <geom class="visual" type="cylinder" size="0.035 0.009" pos="0 0 0.098" material="black"/>
                    <geom class="collision" fromto="0 0 -0.02 0 0 0.07" size="0.045"/>
                    <site name="flange" pos="0 0 0.107"/>
                    <!-- Franka Hand: mounted at the flange, turned -45 deg about the flange axis. -->
                    <body name="hand" pos="0 0 0.107" quat="0.9238795 0 0 -0.3826834" gravcomp="1">
                      <inertial pos="-0.01 0 0.03" mass="0.73" diaginertia="0.001 0.0025 0.0017"/>
                      <geom class="visual" type="box" size="0.022 0.1 0.025" pos="0 0 0.033"/>
                      <geom class="visual" type="cylinder" size="0.04 0.004" pos="0 0 0.004" material="black"/>
                      <geom class="collision" type="box" size="0.022 0.1 0.025" pos="0 0 0.033"/>
                      <!-- Tool centre point: between the pad centres, +z out of the hand. -->
                      <site name="tcp" pos="0 0 0.1034" rgba="0.3 1 0.3 1"/>
                      <body name="left_finger" pos="0 0 0.0584" gravcomp="1">
                        <inertial pos="0 0.009 0.027" mass="0.015" diaginertia="2.4e-6 2.4e-6 7.5e-7"/>
                        <joint name="finger_joint1" class="finger"/>
                        <geom class="visual" type="box" size="0.01 0.006 0.0275" pos="0 0.009 0.0275" material="black"/>
                        <geom class="collision" type="box" size="0.01 0.006 0.0275" pos="0 0.009 0.0275"/>
                        <geom name="left_pad" class="pad"/>
                        <!-- Pad surface centre; +z points out of the pad, towards the other finger. -->
                        <site name="left_pad" pos="0 0 0.045" quat="0.7071068 0.7071068 0 0"/>
                      </body>
                      <body name="right_finger" pos="0 0 0.0584" quat="0 0 0 1" gravcomp="1">
                        <inertial pos="0 0.009 0.027" mass="0.015" diaginertia="2.4e-6 2.4e-6 7.5e-7"/>
                        <joint name="finger_joint2" class="finger"/>
                        <geom class="visual" type="box" size="0.01 0.006 0.0275" pos="0 0.009 0.0275" material="black"/>
                        <geom class="collision" type="box" size="0.01 0.006 0.0275" pos="0 0.009 0.0275"/>
                        <geom name="right_pad" class="pad"/>
                        <site name="right_pad" pos="0 0 0.045" quat="0.7071068 0.7071068 0 0"/>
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

  <contact>
    <!-- The parent-child filter skips bodies welded to the world, so name the base pair. -->
    <exclude body1="link0" body2="link1"/>
    <exclude body1="link7" body2="hand"/>
    <exclude body1="left_finger" body2="right_finger"/>
  </contact>

  <tendon>
    <!-- Length = opening between the pads, so the gripper command is a width in metres. -->
    <fixed name="split">
      <joint joint="finger_joint1" coef="1"/>
      <joint joint="finger_joint2" coef="1"/>
    </fixed>
  </tendon>

  <equality>
    <joint joint1="finger_joint1" joint2="finger_joint2" solimp="0.95 0.99 0.001" solref="0.005 1"/>
  </equality>

  <actuator>
    <position class="shoulder" name="actuator1" joint="joint1"/>
    <position class="shoulder" name="actuator2" joint="joint2"/>
    <position class="elbow" name="actuator3" joint="joint3"/>
    <position class="elbow" name="actuator4" joint="joint4"/>
    <position class="wrist" name="actuator5" joint="joint5"/>
    <position class="wrist" name="actuator6" joint="joint6"/>
    <position class="wrist" name="actuator7" joint="joint7"/>
    <!-- Franka Hand: 70 N continuous grasp force. -->
    <position class="panda" name="gripper" tendon="split" kp="1000" ctrlrange="0 0.08" forcerange="-70 70"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 -0.785398 0 -2.356194 0 1.570796 0.785398 0.04 0.04"
        ctrl="0 -0.785398 0 -2.356194 0 1.570796 0.785398 0.08"/>
  </keyframe>
</mujoco>
