<!-- The follower controller (Section 3.6) and the velocity mux, for inclusion by follow/control/sim
     launch files. Wiring: people from the identifier, predictions from the trajectory predictor's
     service, LPP goals to follower_nav's move_base action. With mux:=true (default) cmd_vel_mux
     alone publishes cmd_vel_topic: a safety stop (/cmd_vel_mux/stop) over teleoperation
     (/cmd_vel_mux/teleop) over the follower (/cmd_vel_mux/follower) over navigation
     (/cmd_vel_mux/navigation: remap move_base's cmd_vel there). -->
<launch>
  <!-- An arg left '' keeps config/follower_controller.yaml's (cmd_vel_mux.yaml's) value; one given replaces it. -->
  <arg name="strategy" default="" doc="paper, lop_search, predictive, map_aware, belief ('' = the config's, paper)"/>
  <arg name="people_topic" default=""/>
  <arg name="odom_topic" default=""/>
  <arg name="scan_topic" default=""/>
  <arg name="cmd_vel_topic" default="" doc="the base's command ('' = the configs', /cmd_vel)"/>
  <arg name="predict_service" default=""/>
  <arg name="predict_goal_topic" default=""/>
  <arg name="move_base_action" default=""/>
  <arg name="config" default="$(find person_follower)/config/follower_controller.yaml"/>
  <arg name="output" default="screen"/>
  <arg name="mux" default="true" doc="run cmd_vel_mux, the one publisher of cmd_vel_topic"/>
  <arg name="mux_config" default="$(find follower_nav)/config/cmd_vel_mux.yaml"/>
  <arg name="respawn" default="false" doc="restart a node that dies (follow.launch and sim.launch set true)"/>
  <arg name="respawn_delay" default="1.0" doc="wait this long before restarting a dead node, s"/>
  <arg name="nice" default="0" doc="niceness of these nodes, [-20, 19] (follow.launch and sim.launch set -5: the cores before ordinary background work)"/>

  <node if="$(arg mux)" pkg="follower_nav" type="cmd_vel_mux" name="cmd_vel_mux" output="$(arg output)"
        required="false" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" launch-prefix="nice -n $(arg nice)">
    <rosparam file="$(arg mux_config)" command="load"/>
    <param if="$(eval arg('cmd_vel_topic') != '')" name="output_topic" value="$(arg cmd_vel_topic)"/>
  </node>

  <node pkg="person_follower" type="follower_controller" name="follower_controller" output="$(arg output)"
        required="false" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" launch-prefix="nice -n $(arg nice)">
    <rosparam file="$(arg config)" command="load"/>
    <param if="$(eval arg('strategy') != '')" name="strategy" value="$(arg strategy)"/>
    <param if="$(eval arg('people_topic') != '')" name="people_topic" value="$(arg people_topic)"/>
    <param if="$(eval arg('odom_topic') != '')" name="odom_topic" value="$(arg odom_topic)"/>
    <param if="$(eval arg('scan_topic') != '')" name="scan_topic" value="$(arg scan_topic)"/>
    <!-- Wiring, not a value: with the mux the controller feeds the mux's input and watches who owns the base. -->
    <param if="$(arg mux)" name="cmd_vel_topic" value="/cmd_vel_mux/follower"/>
    <param if="$(eval not arg('mux') and arg('cmd_vel_topic') != '')" name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
    <param if="$(arg mux)" name="base_owner_topic" value="/cmd_vel_mux/active"/>
    <param if="$(eval arg('predict_service') != '')" name="predict_service" value="$(arg predict_service)"/>
    <param if="$(eval arg('predict_goal_topic') != '')" name="predict_goal_topic" value="$(arg predict_goal_topic)"/>
    <param if="$(eval arg('move_base_action') != '')" name="move_base_action" value="$(arg move_base_action)"/>
    <!-- State, not configuration: set true by the node once it has the target, kept by a respawn
         (roslaunch sets parameters at launch only), so a restarted controller searches for it. -->
    <param name="target_acquired" value="false"/>
  </node>
</launch>
