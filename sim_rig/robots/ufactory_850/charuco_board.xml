<mujoco model="charuco_board">
  <!-- ChArUco calibration board (7x5 squares of 25 mm, 18 mm DICT_4X4_50 markers) on a short post.
       Attached in place of the GelSight at the `flange` site: load_spec("ufactory_850", tool="charuco").
       The texture is cv2.aruco's own drawing of the board (sim_rig/robots/charuco.py). -->
  <compiler angle="radian"/>

  <default>
    <default class="charuco">
      <geom contype="0" conaffinity="0" group="2" density="0"/>
      <site group="4" rgba="1 0.3 0.3 1" size="0.004"/>
      <default class="charuco_collision">
        <geom contype="1" conaffinity="1" group="3"/>
      </default>
    </default>
  </default>

  <asset>
    <texture name="charuco" type="2d" file="assets/charuco_7x5_25mm_4x4_50.png"/>
    <material name="charuco" texture="charuco" specular="0.1" shininess="0.1"/>
    <material name="charuco_post" rgba="0.16 0.16 0.18 1"/>
  </asset>

  <worldbody>
    <body name="charuco_mount" childclass="charuco" gravcomp="1">
      <inertial pos="0 0 0.01" mass="0.03" diaginertia="4e-6 4e-6 4e-6"/>
      <geom type="cylinder" size="0.02 0.01" pos="0 0 0.01" material="charuco_post"/>
      <geom class="charuco_collision" type="cylinder" size="0.02 0.01" pos="0 0 0.01"/>
      <body name="charuco_board" pos="0 0 0.02" gravcomp="1">
        <inertial pos="0 0 0.0015" mass="0.12" diaginertia="1.6e-4 3.1e-4 4.6e-4"/>
        <!-- The printed face is +z of this body; the default box mapping puts image x along +x and
             image y along -y on that face. -->
        <geom type="box" size="0.0875 0.0625 0.0015" pos="0 0 0.0015" material="charuco"/>
        <geom class="charuco_collision" type="box" size="0.0875 0.0625 0.0015" pos="0 0 0.0015"/>
        <!-- OpenCV board frame: outer corner of square (0, 0), x along 7 squares, y along 5, z into
             the board. -->
        <site name="charuco_board" pos="-0.0875 0.0625 0.003" quat="0 1 0 0"/>
        <site name="tcp" pos="0 0 0.003" rgba="0.3 1 0.3 1"/>
      </body>
    </body>
  </worldbody>
</mujoco>
