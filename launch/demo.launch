<!-- make demo: one scenario headless with the whole stack, recorded and reported.
     The episode recorder prints the state transitions, ends the run when the robot has
     followed the target to the destination (or at the timeout), writes
     output_dir/{metrics.json, report.md, trajectory.png}, and takes the launch down.
     With record:=true (default) rosbag records the run into output_dir/run.bag: tf, the map,
     scan, odom, people, follower state, predictions, plans, cmd_vel, the markers and the camera
     at camera_record_hz; replay it with roslaunch person_follower replay.launch bag:=... -->
<launch>
  <arg name="scenario" default="paper_two_corners" doc="scenario name under scenarios/ or a path"/>
  <arg name="map" default="lab_corridor" doc="the scenario's map, by name under maps/"/>
  <!-- The demo's own choices, the paper's experiment with the real SSD: the stack runs them and the
       episode recorder labels the report with them (test/unit/test_launch_params.py LAUNCH_CHOICES). -->
  <arg name="strategy" default="paper" doc="recovery strategy"/>
  <arg name="model" default="lr" doc="predictor model"/>
  <arg name="detector" default="ssd" doc="person detector: ssd (the real SSD on the rendered sprites) or ground_truth"/>
  <arg name="speed" default="" doc="simulated seconds per wall-clock second ('' = config/simulator.yaml's, 1)"/>
  <arg name="localizer" default="false" doc="particle-filter localization instead of the exact map -> odom"/>
  <arg name="odom_noise" default="" doc="odometry noise, fraction of the motion (0.05: a robot's wheel odometry; '' = the config's, 0)"/>
  <arg name="output_dir" default="$(find person_follower)/results/demo" doc="where the report goes"/>
  <arg name="rviz" default="false"/>
  <arg name="start_x" default="" doc="the localizer's start, m ('' = config/localizer.yaml's, the scenarios' -0.5)"/>
  <arg name="start_y" default=""/>
  <arg name="start_yaw" default=""/>
  <arg name="record" default="true" doc="record the run into output_dir/run.bag"/>
  <arg name="camera_record_hz" default="2.0" doc="rate of the camera images in the bag, Hz"/>

  <include file="$(find person_follower)/launch/sim.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="map" value="$(arg map)"/>
    <arg name="strategy" value="$(arg strategy)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="detector" value="$(arg detector)"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="localizer" value="$(arg localizer)"/>
    <arg name="odom_noise" value="$(arg odom_noise)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="start_x" value="$(arg start_x)"/>
    <arg name="start_y" value="$(arg start_y)"/>
    <arg name="start_yaw" value="$(arg start_yaw)"/>
  </include>

  <node pkg="person_follower" type="episode_recorder" name="episode_recorder" output="screen" required="true">
    <rosparam file="$(find person_follower)/config/episode_recorder.yaml" command="load"/>
    <param name="scenario" value="$(arg scenario)"/>
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="strategy" value="$(arg strategy)"/>
    <param name="model" value="$(arg model)"/>
    <param name="detector" value="$(arg detector)"/>
  </node>

  <group if="$(arg record)">
    <!-- The camera at a reduced rate: /camera/rgb/image_throttled (replay.launch maps it back). -->
    <node pkg="topic_tools" type="throttle" name="camera_throttle"
          args="messages /camera/rgb/image_raw $(arg camera_record_hz) /camera/rgb/image_throttled"/>
    <node pkg="rosbag" type="record" name="recorder" args="--lz4 -O $(arg output_dir)/run.bag
          /tf /tf_static /map /scan /odom /cmd_vel /camera/rgb/image_throttled
          /person_detector/detections /target_identifier/people /target_identifier/markers
          /follower_controller/state /follower_controller/markers
          /trajectory_predictor/predicted_path /trajectory_predictor/goal
          /trajectory_predictor/last_predicted_position /trajectory_predictor/goal_hypotheses
          /trajectory_predictor/markers /move_base/global_plan /move_base/local_plan
          /sim/markers /sim/ground_truth/robot /sim/ground_truth/people /sim/ground_truth/labelled_boxes"/>
  </group>
</launch>
