<!-- The follower on a real robot: an RGB-D camera (openni2/astra-style topics), a 2D LiDAR,
     wheel odometry and a map_server map. Perception, prediction, follower_nav (map server,
     particle-filter localization, move_base) and the controller on one machine.
       roslaunch person_follower follow.launch map_file:=/path/to/map.yaml
     Set the robot's start pose with the args or with rviz's 2D Pose Estimate (/initialpose).
     The robot's own URDF: robot_description:=/path/robot.urdf loads it and runs
     robot_state_publisher for its fixed joints (the sensors' static tf); leave it empty when
     the robot's bringup already publishes robot_description and its tf. -->
<launch>
  <arg name="map_file" default="$(find person_follower)/maps/lab_corridor.yaml" doc="map_server YAML of the building"/>
  <!-- An arg left '' keeps the nodes' config/*.yaml value (topics: the openni2 / astra names); one given replaces it. -->
  <arg name="rgb_topic" default="" doc="colour image, bgr8/rgb8 ('' = the configs', /camera/rgb/image_raw)"/>
  <arg name="depth_topic" default="" doc="registered depth, 16UC1 mm or 32FC1 m ('' = the configs', /camera/depth_registered/image_raw)"/>
  <arg name="camera_info_topic" default="" doc="colour camera intrinsics ('' = the configs')"/>
  <arg name="scan_topic" default="" doc="sensor_msgs/LaserScan ('' = the configs', /scan)"/>
  <arg name="odom_topic" default="" doc="nav_msgs/Odometry, the base also publishes odom -> base_link ('' = the configs', /odom)"/>
  <arg name="cmd_vel_topic" default="" doc="geometry_msgs/Twist to the base ('' = the configs', /cmd_vel)"/>
  <arg name="backend" default="" doc="detector: ssd (make setup fetches the model), caffe, hog ('' = the config's, ssd)"/>
  <arg name="caffe_prototxt" default="" doc="the paper's MobileNet-SSD prototxt (backend caffe)"/>
  <arg name="caffe_model" default="" doc="the paper's MobileNet-SSD caffemodel (backend caffe)"/>
  <arg name="learn_colour_at_start" default="true" doc="INIT: learn the target's HSV range from the person centred within 2 m"/>
  <arg name="strategy" default="" doc="recovery: paper, lop_search, predictive, map_aware, belief ('' = the config's, paper)"/>
  <arg name="model" default="" doc="predictor: cv_map, lr (the paper), lasso_cv, huber, vblr, constant_velocity, lr_map, map_aware, belief ('' = the config's, cv_map)"/>
  <arg name="initial_pose_x" default="" doc="robot start in the map, m ('' = config/localizer.yaml's; or rviz's 2D Pose Estimate)"/>
  <arg name="initial_pose_y" default="" doc="robot start in the map, m ('' = the config's)"/>
  <arg name="initial_pose_a" default="" doc="robot start yaw in the map, rad ('' = the config's)"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/follow.rviz"/>
  <arg name="robot_description" default="" doc="the robot's URDF file ('' = the robot's bringup publishes it and its tf)"/>
  <arg name="respawn" default="true" doc="restart a stack node that dies, after respawn_delay (the follower resumes by itself)"/>
  <arg name="respawn_delay" default="1.0" doc="wait this long before restarting a dead node, s"/>
  <arg name="nice" default="-5" doc="niceness of the stack's nodes, [-20, 19]: below 0 they get the cores before ordinary background work (spurious watchdog stops on a loaded machine); below 0 needs root or a limits.conf &quot;nice&quot; entry, else nice warns and they run at 0"/>
  <arg name="diagnostics" default="true" doc="run diagnostic_aggregator: /diagnostics_agg, rosrun person_follower rosdiagnostic"/>

  <group unless="$(eval robot_description == '')">
    <param name="robot_description" textfile="$(arg robot_description)"/>
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  </group>

  <include file="$(find person_follower)/launch/perception.launch">
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
    <arg name="nice" value="$(arg nice)"/>
    <arg name="backend" value="$(arg backend)"/>
    <arg name="image_topic" value="$(arg rgb_topic)"/>
    <arg name="depth_topic" value="$(arg depth_topic)"/>
    <arg name="camera_info_topic" value="$(arg camera_info_topic)"/>
    <arg name="caffe_prototxt" value="$(arg caffe_prototxt)"/>
    <arg name="caffe_model" value="$(arg caffe_model)"/>
    <arg name="learn_colour_at_start" value="$(arg learn_colour_at_start)"/>
  </include>
  <include file="$(find person_follower)/launch/prediction.launch">
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
    <arg name="nice" value="$(arg nice)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="depth_topic" value="$(arg depth_topic)"/>
    <arg name="camera_info_topic" value="$(arg camera_info_topic)"/>
  </include>
  <group>  <!-- follower_nav subscribes scan and odom; move_base drives through the velocity mux -->
    <remap if="$(eval arg('scan_topic') != '')" from="scan" to="$(arg scan_topic)"/>
    <remap if="$(eval arg('odom_topic') != '')" from="odom" to="$(arg odom_topic)"/>
    <remap from="cmd_vel" to="/cmd_vel_mux/navigation"/>
    <include file="$(find follower_nav)/launch/nav.launch">
      <arg name="respawn" value="$(arg respawn)"/>
      <arg name="respawn_delay" value="$(arg respawn_delay)"/>
      <arg name="nice" value="$(arg nice)"/>
      <arg name="map_file" value="$(arg map_file)"/>
      <arg name="initial_pose_x" value="$(arg initial_pose_x)"/>
      <arg name="initial_pose_y" value="$(arg initial_pose_y)"/>
      <arg name="initial_pose_a" value="$(arg initial_pose_a)"/>
    </include>
  </group>
  <include file="$(find person_follower)/launch/control_core.launch">
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
    <arg name="nice" value="$(arg nice)"/>
    <arg name="strategy" value="$(arg strategy)"/>
    <arg name="odom_topic" value="$(arg odom_topic)"/>
    <arg name="scan_topic" value="$(arg scan_topic)"/>
    <arg name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find person_follower)/rviz/follow.rviz"/>
  <include if="$(arg diagnostics)" file="$(find person_follower)/launch/diagnostics.launch">
    <arg name="simulator" value="false"/>
  </include>
</launch>
