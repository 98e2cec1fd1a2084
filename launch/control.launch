<!-- The paper's Node 2 on the robot's computer: trajectory prediction, follower_nav (map
     server, localization, move_base) and the controller. Run with vision.launch on the
     workstation; one master (on the robot).
       roslaunch person_follower control.launch robot_host:=robot.local map_file:=/path/map.yaml -->
<launch>
  <arg name="robot_host" default="localhost" doc="address of the robot's computer"/>
  <arg name="robot_user" default="" doc="ssh user on it ('' = current user)"/>
  <arg name="env_loader" default="$(find person_follower)/.ws/devel/env.sh"
       doc="script on the robot that sources its person_follower workspace"/>
  <arg name="map_file" default="$(find person_follower)/maps/lab_corridor.yaml"/>
  <!-- An arg left '' keeps the nodes' config/*.yaml value; one given replaces it. -->
  <arg name="scan_topic" default="" doc="'' = the configs', /scan"/>
  <arg name="odom_topic" default="" doc="'' = the configs', /odom"/>
  <arg name="cmd_vel_topic" default="" doc="'' = the configs', /cmd_vel"/>
  <arg name="strategy" default="" doc="'' = the config's, paper"/>
  <arg name="model" default="" doc="'' = the config's, cv_map"/>
  <arg name="initial_pose_x" default="" doc="'' = config/localizer.yaml's"/>
  <arg name="initial_pose_y" default=""/>
  <arg name="initial_pose_a" default=""/>
  <arg name="respawn" default="true" doc="restart a stack node that dies, after respawn_delay (the follower resumes by itself)"/>
  <arg name="respawn_delay" default="1.0" doc="wait this long before restarting a dead node, s"/>
  <arg name="nice" default="-5" doc="niceness of the stack's nodes, [-20, 19]: below 0 they get the cores before ordinary background work (spurious watchdog stops on a loaded machine); below 0 needs root or a limits.conf &quot;nice&quot; entry, else nice warns and they run at 0"/>
  <arg name="diagnostics" default="true" doc="run diagnostic_aggregator: /diagnostics_agg, rosrun person_follower rosdiagnostic"/>

  <machine name="robot" address="$(arg robot_host)" user="$(arg robot_user)" env-loader="$(arg env_loader)"
           default="true"/>
  <include file="$(find person_follower)/launch/prediction.launch">
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
    <arg name="nice" value="$(arg nice)"/>
    <arg name="model" value="$(arg model)"/>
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
  <include if="$(arg diagnostics)" file="$(find person_follower)/launch/diagnostics.launch">
    <arg name="simulator" value="false"/>
  </include>
</launch>
