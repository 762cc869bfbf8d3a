<mujoco model="ufactory_850">
  <!-- uFactory 850 (6-DOF, 850 mm reach) with a GelSight Mini on the flange.
       Body frames are the vendor's modified-DH frames with the theta offsets folded into each body's
       quat, so q = 0 is the vendor's zero pose. Figures and their sources: README.md. -->
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.001" integrator="implicitfast"/>

  <default>
    <default class="ufactory_850">
      <material specular="0.3" shininess="0.4"/>
      <!-- Damping: the vendor URDF's identified viscous terms. Armature: reflected rotor inertia of
           the harmonic drives (assumed). Coulomb friction is left out: the real servo compensates it,
           and in a position loop it would become a deadband of friction / kp. -->
      <joint axis="0 0 1" armature="0.1" damping="12.5" actuatorgravcomp="true"/>
      <position inheritrange="1" dampratio="1"/>
      <site group="4" rgba="1 0.3 0.3 1" size="0.004"/>
      <default class="size1">
        <joint armature="0.1"/>
        <position kp="4000" forcerange="-200 200"/>
      </default>
      <default class="size2">
        <joint armature="0.06" damping="4"/>
        <position kp="2500" forcerange="-90 90"/>
      </default>
      <default class="size3">
        <joint armature="0.03" damping="3.5"/>
        <position kp="1200" forcerange="-68 68"/>
      </default>
      <default class="size4">
        <joint armature="0.02" damping="3.4"/>
        <position kp="600" forcerange="-19 19"/>
      </default>
      <default class="visual">
        <geom type="capsule" contype="0" conaffinity="0" group="2" density="0" material="white"/>
      </default>
      <default class="collision">
        <geom type="capsule" group="3" density="0"/>
      </default>
      <default class="gel">
        <!-- Softer than the default contact so the pad visibly yields; the tactile simulation models
             the gel's real mechanics separately. -->
        <geom type="box" group="2" density="0" material="gel" friction="1.2 0.005 0.0001" condim="4"
            solref="0.01 1" solimp="0.9 0.95 0.002"/>
      </default>
    </default>
  </default>

  <asset>
    <material class="ufactory_850" name="white" rgba="0.92 0.92 0.93 1"/>
    <material class="ufactory_850" name="silver" rgba="0.62 0.63 0.66 1"/>
    <material class="ufactory_850" name="dark" rgba="0.16 0.16 0.18 1"/>
    <material class="ufactory_850" name="gel" rgba="0.78 0.76 0.72 0.8" specular="0.05" shininess="0.05"/>
  </asset>

  <worldbody>
    <body name="link_base" childclass="ufactory_850">
      <inertial pos="-0.00026 0 0.0857" mass="2.268" diaginertia="0.0064 0.0064 0.0049"/>
      <geom class="visual" type="cylinder" size="0.08 0.06" pos="0 0 0.06" material="dark"/>
      <geom class="visual" size="0.065 0.05" pos="0 0 0.17"/>
      <geom class="collision" type="cylinder" size="0.08 0.06" pos="0 0 0.06"/>
      <geom class="collision" size="0.065 0.05" pos="0 0 0.17"/>
      <body name="link1" pos="0 0 0.364" gravcomp="1">
        <inertial pos="-0.00005 0.01392 -0.02031" mass="4.811" diaginertia="0.025 0.025 0.012"/>
        <joint name="joint1" class="size1" range="-6.2832 6.2832" damping="16.6"/>
        <geom class="visual" fromto="0 0 -0.13 0 0 -0.02" size="0.065"/>
        <geom class="visual" fromto="0 -0.07 0 0 0.07 0" size="0.062" material="silver"/>
        <geom class="collision" fromto="0 0 -0.13 0 0 -0.02" size="0.065"/>
        <geom class="collision" fromto="0 -0.07 0 0 0.07 0" size="0.062"/>
        <body name="link2" quat="0.5 0.5 -0.5 0.5" gravcomp="1">
          <inertial pos="0.32798 0.00007 0.00648" mass="3.166" diaginertia="0.006 0.035 0.035"/>
          <joint name="joint2" class="size1" range="-2.3038 2.3038"/>
          <geom class="visual" fromto="0.07 0 0 0.33 0 0" size="0.048"/>
          <geom class="visual" fromto="0.39 0 -0.06 0.39 0 0.06" size="0.055" material="silver"/>
          <geom class="collision" fromto="0.07 0 0 0.33 0 0" size="0.048"/>
          <geom class="collision" fromto="0.39 0 -0.06 0.39 0 0.06" size="0.055"/>
          <body name="link3" pos="0.39 0 0" quat="0 0.7071068 -0.7071068 0" gravcomp="1">
            <inertial pos="0.13023 0.10518 0.00897" mass="2.247" diaginertia="0.014 0.012 0.006"/>
            <joint name="joint3" class="size2" range="-4.2237 0.0611"/>
            <geom class="visual" fromto="0 0 0 0.15 0 0" size="0.048"/>
            <geom class="visual" fromto="0.15 0 0 0.15 0.2 0" size="0.045"/>
            <geom class="collision" fromto="0 0 0 0.15 0 0" size="0.048"/>
            <geom class="collision" fromto="0.15 0 0 0.15 0.2 0" size="0.045"/>
            <body name="link4" pos="0.15 0.426 0" quat="0.7071068 -0.7071068 0 0" gravcomp="1">
              <inertial pos="0.00002 -0.03847 -0.0983" mass="2.12" diaginertia="0.015 0.015 0.004"/>
              <joint name="joint4" class="size3" range="-6.2832 6.2832" damping="3.6"/>
              <geom class="visual" fromto="0 0 -0.2 0 0 -0.07" size="0.042"/>
              <geom class="visual" fromto="0 -0.05 0 0 0.05 0" size="0.045" material="silver"/>
              <geom class="collision" fromto="0 0 -0.2 0 0 -0.07" size="0.042"/>
              <geom class="collision" fromto="0 -0.05 0 0 0.05 0" size="0.045"/>
              <body name="link5" quat="0.7071068 -0.7071068 0 0" gravcomp="1">
                <inertial pos="-0.00042 -0.0176 -0.00142" mass="1.346" diaginertia="0.0025 0.002 0.0025"/>
                <joint name="joint5" class="size4" range="-2.1642 2.1642" damping="3.45"/>
                <geom class="visual" fromto="0 0 0 0 -0.065 0" size="0.04"/>
                <geom class="collision" fromto="0 0 0 0 -0.065 0" size="0.04"/>
                <body name="link6" pos="0 -0.09 0" quat="0.7071068 0.7071068 0 0" gravcomp="1">
                  <inertial pos="0.00015 0.00138 -0.01397" mass="0.225" diaginertia="0.0002 0.0002 0.0003"/>
                  <joint name="joint6" class="size4" range="-6.2832 6.2832"/>
                  <geom class="visual" type="cylinder" size="0.032 0.005" pos="0 0 -0.005" material="dark"/>
                  <site name="flange"/>
                  <!-- Printed adapter between the flange and the sensor. -->
                  <geom class="visual" type="cylinder" size="0.025 0.01" pos="0 0 0.01" material="dark"/>
                  <geom class="collision" type="cylinder" size="0.025 0.01" pos="0 0 0.01"/>
                  <body name="gelsight" pos="0 0 0.02" gravcomp="1">
                    <inertial pos="0 0 0.014" mass="0.07" diaginertia="1.5e-5 1.5e-5 1.5e-5"/>
                    <!-- GelSight Mini: housing about 32 x 28 mm, gel sensing area 18.6 x 14.3 mm. -->
                    <geom class="visual" type="box" size="0.016 0.014 0.014" pos="0 0 0.014" material="dark"/>
                    <geom class="collision" type="box" size="0.016 0.014 0.014" pos="0 0 0.014"/>
                    <geom name="gelsight_pad" class="gel" size="0.0093 0.00715 0.002" pos="0 0 0.030"/>
                    <!-- Pad surface centre; +z points out of the gel (the press direction). -->
                    <site name="gelsight" pos="0 0 0.032"/>
                    <site name="tcp" pos="0 0 0.032" rgba="0.3 1 0.3 1"/>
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
    <exclude body1="link_base" body2="link1"/>
  </contact>

  <actuator>
    <position class="size1" name="actuator1" joint="joint1"/>
    <position class="size1" name="actuator2" joint="joint2"/>
    <position class="size2" name="actuator3" joint="joint3"/>
    <position class="size3" name="actuator4" joint="joint4"/>
    <position class="size4" name="actuator5" joint="joint5"/>
    <position class="size4" name="actuator6" joint="joint6"/>
  </actuator>

  <keyframe>
    <!-- GelSight pad 0.35 m in front of and 0.30 m above the base, pressing straight down. -->
    <key name="home" qpos="0 -0.0585 -0.5302 0 -0.4717 0" ctrl="0 -0.0585 -0.5302 0 -0.4717 0"/>
  </keyframe>
</mujoco>
