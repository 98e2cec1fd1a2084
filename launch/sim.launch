<!-- The whole follower on the simulated robot: simulator (sim time, photo-real sprite people),
     perception with the detector chosen by detector:= (ssd: the real SSD on the rendered frames;
     ground_truth: the simulator's boxes with misses and jitter), real HSV identification and
     depth positions on the rendered images, trajectory prediction, follower_nav and the
     controller; rviz optional.
       roslaunch person_follower sim.launch scenario:=paper_two_corners rviz:=true
       roslaunch person_follower sim.launch detector:=ssd
       roslaunch person_follower sim.launch scenario:=u_turn map:=u_turn strategy:=map_aware model:=map_aware
     With stack:=false only the simulator (and, with map_server:=true, the map server and rviz) run. -->
<launch>
  <arg name="scenario" default="paper_two_corners" doc="scenario name under scenarios/ or a path to a YAML file"/>
  <arg name="map" default="lab_corridor" doc="map name under maps/ (the scenario's map) for the map server"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/follow.rviz"/>
  <arg name="speed" default="" doc="simulated seconds per wall-clock second ('' = config/simulator.yaml's, 1)"/>
  <arg name="camera_rate" default="" doc="simulated RGB-D frame rate, Hz: the physics rate (50 Hz) divided by a whole number ('' = config/simulator.yaml's, 25)"/>
  <arg name="stack" default="true" doc="run perception, prediction, navigation and control too"/>
  <arg name="strategy" default="" doc="recovery strategy: paper, lop_search, predictive, map_aware, belief ('' = config/follower_controller.yaml's, paper)"/>
  <arg name="model" default="" doc="predictor: cv_map, lr (the paper), lasso_cv, huber, vblr, constant_velocity, lr_map, map_aware, belief ('' = config/trajectory_predictor.yaml's, cv_map)"/>
  <arg name="localizer" default="false" doc="run the particle-filter localizer instead of the simulator's exact map -> odom"/>
  <arg name="publish_map_to_odom" default="$(eval 'false' if arg('localizer') else '')" doc="the simulator publishes the exact map -> odom ('' = config/simulator.yaml's, true; false with localizer:=true, whose map -> odom it is)"/>
  <arg name="map_server" default="false" doc="with stack:=false: start a map server for rviz"/>
  <arg name="odom_noise" default="" doc="odometry noise, fraction of the motion, translation and rotation ('' = config/simulator.yaml's, 0)"/>
  <arg name="start_x" default="" doc="robot start x in map for the localizer, m ('' = config/localizer.yaml's, the scenarios' -0.5)"/>
  <arg name="start_y" default="" doc="robot start y in map for the localizer, m ('' = the config's)"/>
  <arg name="start_yaw" default="" doc="robot start yaw in map for the localizer, rad ('' = the config's)"/>
  <arg name="detector" default="" doc="person detector: ssd (the SSD on the rendered sprites) or ground_truth (the simulator's boxes; '' = config/sim_world.yaml's, ground_truth)"/>
  <arg name="person_model" default="" doc="people drawn as sprites (photo-real, the SSD sees them) or blocks ('' = config/simulator.yaml's, sprites)"/>
  <arg name="gt_miss_rate" default="" doc="ground_truth detector: probability of missing a visible person ('' = the config's, 0)"/>
  <arg name="gt_jitter_px" default="" doc="ground_truth detector: box edge noise, px ('' = config/sim_world.yaml's, 2)"/>
  <arg name="patience" default="" doc="walkers: waits (for a robot left behind, as in the paper's experiments) or natural (never; target at 1.0-1.3 m/s); '' = config/simulator.yaml's, waits"/>
  <arg name="walker_speed" default="" doc="natural target's speed, m/s; 0 = drawn from 1.0-1.3 m/s with the seed ('' = the config's, 0)"/>
  <arg name="seed" default="" doc="simulator random seed: noise, natural walker's speed ('' = the config's, 0)"/>
  <arg name="profile" default="$(eval 'natural' if arg('patience') == 'natural' else 'default')" doc="robot profile: default, or natural (config/robot_natural.yaml laid over the defaults: base and planners up to 1.4 m/s)"/>
  <arg name="respawn" default="true" doc="restart a stack node that dies, after respawn_delay (the follower resumes by itself)"/>
  <arg name="respawn_delay" default="1.0" doc="wait this long before restarting a dead node, s"/>
  <arg name="nice" default="-5" doc="niceness of the stack's nodes and the simulator (the robot's sensors), [-20, 19]: below 0 they get the cores before ordinary background work (spurious watchdog stops on a loaded machine); below 0 needs root or a limits.conf &quot;nice&quot; entry, else nice warns and they run at 0"/>
  <arg name="diagnostics" default="true" doc="run diagnostic_aggregator: /diagnostics_agg, rosrun person_follower rosdiagnostic"/>
  <arg name="target_waits_for_init" default="$(arg stack)" doc="the target stays at its start (past its start delay) while /follower_controller/state says INIT (or nothing yet), as the paper's target stood until learned; only with a follower that publishes it (default: with stack)"/>

  <param name="/use_sim_time" value="true"/>

  <!-- The simulated robot's URDF: robot_state_publisher alone publishes its sensor mountings
       (static tf); the simulator checks them against what it renders and publishes odom -> base_link. -->
  <param name="robot_description" textfile="$(find person_follower)/urdf/sim_robot.urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>

  <node pkg="person_follower" type="simulator" name="simulator" output="screen" required="true"
        launch-prefix="nice -n $(arg nice)">
    <rosparam file="$(find person_follower)/config/simulator.yaml" command="load"/>
    <param name="scenario" value="$(arg scenario)"/>
    <param if="$(eval arg('speed') != '')" name="speed_factor" type="double" value="$(arg speed)"/>
    <param if="$(eval arg('camera_rate') != '')" name="camera_rate_hz" type="double" value="$(arg camera_rate)"/>
    <param if="$(eval arg('publish_map_to_odom') != '')" name="publish_map_to_odom" type="bool" value="$(arg publish_map_to_odom)"/>
    <param if="$(eval arg('odom_noise') != '')" name="odom_noise_translation" type="double" value="$(arg odom_noise)"/>
    <param if="$(eval arg('odom_noise') != '')" name="odom_noise_rotation" type="double" value="$(arg odom_noise)"/>
    <param if="$(eval arg('patience') != '')" name="patience" value="$(arg patience)"/>
    <param if="$(eval arg('walker_speed') != '')" name="walker_speed_mps" type="double" value="$(arg walker_speed)"/>
    <param if="$(eval arg('seed') != '')" name="seed" type="int" value="$(arg seed)"/>
    <param if="$(eval arg('person_model') != '')" name="person_model" value="$(arg person_model)"/>
    <param name="follower_state_topic" value="$(eval '/follower_controller/state' if arg('target_waits_for_init') else '')"/>
  </node>

  <group if="$(arg stack)">
    <include file="$(find person_follower)/launch/perception.launch">
      <arg name="world" value="$(find person_follower)/config/sim_world.yaml"/>
      <arg name="respawn" value="$(arg respawn)"/>
      <arg name="respawn_delay" value="$(arg respawn_delay)"/>
      <arg name="nice" value="$(arg nice)"/>
      <arg name="backend" value="$(arg detector)"/>
      <arg name="gt_miss_rate" value="$(arg gt_miss_rate)"/>
      <arg name="gt_jitter_px" value="$(arg gt_jitter_px)"/>
    </include>
    <include file="$(find person_follower)/launch/prediction.launch">
      <arg name="respawn" value="$(arg respawn)"/>
      <arg name="respawn_delay" value="$(arg respawn_delay)"/>
      <arg name="nice" value="$(arg nice)"/>
      <arg name="model" value="$(arg model)"/>
    </include>
    <group>  <!-- move_base drives through the velocity mux (control_core.launch) -->
      <remap from="cmd_vel" to="/cmd_vel_mux/navigation"/>
      <include file="$(find follower_nav)/launch/nav.launch">
        <arg name="respawn" value="$(arg respawn)"/>
        <arg name="respawn_delay" value="$(arg respawn_delay)"/>
        <arg name="nice" value="$(arg nice)"/>
        <arg name="map_file" value="$(find person_follower)/maps/$(arg map).yaml"/>
        <arg name="use_localizer" value="$(arg localizer)"/>
        <arg name="initial_pose_x" value="$(arg start_x)"/>
        <arg name="initial_pose_y" value="$(arg start_y)"/>
        <arg name="initial_pose_a" value="$(arg start_yaw)"/>
      </include>
    </group>
    <include file="$(find person_follower)/launch/control_core.launch">
      <arg name="respawn" value="$(arg respawn)"/>
      <arg name="respawn_delay" value="$(arg respawn_delay)"/>
      <arg name="nice" value="$(arg nice)"/>
      <arg name="strategy" value="$(arg strategy)"/>
    </include>
  </group>
  <group if="$(eval not arg('stack') and arg('map_server'))">
    <node pkg="follower_nav" type="map_server" name="map_server" output="screen">
      <rosparam file="$(find follower_nav)/config/map_server.yaml" command="load"/>
      <param name="map_file" value="$(find person_follower)/maps/$(arg map).yaml"/>
    </node>
  </group>

  <!-- What the stack is told about the simulated world, config/sim_world.yaml (the lockstep runner lays the
       same overlay over the same defaults), perception.launch lays over its nodes' configs (world:=) and
       under the args given. -->
  <!-- The robot profile: its keys (simulator/..., follower_controller/..., move_base/...) replace
       the nodes' defaults loaded above. -->
  <rosparam if="$(eval arg('profile') != 'default')" command="load"
            file="$(find person_follower)/config/robot_$(arg profile).yaml"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find person_follower)/rviz/follow.rviz"/>
  <include if="$(arg diagnostics)" file="$(find person_follower)/launch/diagnostics.launch">
    <arg name="simulator" value="true"/>
  </include>
</launch>
