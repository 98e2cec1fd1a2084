<?xml version="1.0"?>
<!-- The simulated robot of nodes/simulator, as robot_state_publisher publishes it (sim.launch).
     A round differential-drive base (radius 0.25 m, the scenarios' default robot radius), an
     RPLiDAR-like 2D LiDAR 0.20 m above the floor on the base's centre, and an RGB-D camera
     (Orbbec Astra-like) on a mast, its optical centre 0.10 m ahead of base_link and 1.47 m
     above the floor as in the paper. base_link lies on the floor under the wheel axis.
     The joints are the simulator's sensor mountings (CameraModel, LidarModel and
     config/simulator.yaml's camera_height_m); test/unit/test_robot_description.py keeps them
     equal. Frames as the simulator's sensor messages name them: laser, camera_link,
     camera_rgb_optical_frame, camera_depth_optical_frame (z forward, x right, y down). -->
<robot name="person_follower_sim_robot">
  <material name="base_grey"><color rgba="0.55 0.55 0.58 1.0"/></material>
  <material name="sensor_black"><color rgba="0.1 0.1 0.1 1.0"/></material>
  <material name="mast_silver"><color rgba="0.8 0.8 0.8 1.0"/></material>

  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <geometry><cylinder radius="0.25" length="0.15"/></geometry>
      <material name="base_grey"/>
    </visual>
    <visual>  <!-- the mast carrying the camera -->
      <origin xyz="0.06 0 0.805" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 1.27"/></geometry>
      <material name="mast_silver"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <geometry><cylinder radius="0.25" length="0.15"/></geometry>
    </collision>
  </link>

  <link name="laser">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.038" length="0.04"/></geometry>
      <material name="sensor_black"/>
    </visual>
  </link>
  <joint name="laser_joint" type="fixed">
    <parent link="base_link"/>
    <child link="laser"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
  </joint>

  <link name="camera_link">
    <visual>
      <origin xyz="-0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.165 0.03"/></geometry>
      <material name="sensor_black"/>
    </visual>
  </link>
  <joint name="camera_joint" type="fixed">
    <parent link="base_link"/>
    <child link="camera_link"/>
    <origin xyz="0.1 0 1.47" rpy="0 0 0"/>
  </joint>

  <link name="camera_rgb_optical_frame"/>
  <joint name="camera_rgb_optical_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_rgb_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>

  <link name="camera_depth_optical_frame"/>
  <joint name="camera_depth_optical_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_depth_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
</robot>
