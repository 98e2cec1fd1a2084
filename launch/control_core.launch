<!-- The follower controller (Section 3.6) and the velocity mux, for inclusion by follow/control/sim
     launch files. Wiring: people from the identifier, predictions from the trajectory predictor's
     service, LPP goals to follower_nav's move_base action. With mux:=true (default) cmd_vel_mux
     alone publishes cmd_vel_topic: a safety stop (/cmd_vel_mux/stop) over teleoperation
     (/cmd_vel_mux/teleop) over the follower (/cmd_vel_mux/follower) over navigation
     (/cmd_vel_mux/navigation: remap move_base's cmd_vel there). -->
<launch>
  <arg name="strategy" default="paper"/>                           <!-- paper, lop_search, predictive, map_aware -->
  <arg name="people_topic" default="/target_identifier/people"/>
  <arg name="odom_topic" default="/odom"/>
  <arg name="scan_topic" default="/scan"/>
  <arg name="cmd_vel_topic" default="/cmd_vel"/>
  <arg name="predict_service" default="/trajectory_predictor/predict"/>
  <arg name="predict_goal_topic" default="/trajectory_predictor/goal"/>
  <arg name="move_base_action" default="move_base"/>
  <arg name="config" default="$(find person_follower)/config/follower_controller.yaml"/>
  <arg name="output" default="screen"/>
  <arg name="mux" default="true" doc="run cmd_vel_mux, the one publisher of cmd_vel_topic"/>
  <arg name="mux_config" default="$(find follower_nav)/config/cmd_vel_mux.yaml"/>
  <arg name="respawn" default="false" doc="restart a node that dies (follow.launch and sim.launch set true)"/>
  <arg name="respawn_delay" default="1.0" doc="wait this long before restarting a dead node, s"/>

  <node if="$(arg mux)" pkg="follower_nav" type="cmd_vel_mux" name="cmd_vel_mux" output="$(arg output)"
        required="false" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <rosparam file="$(arg mux_config)" command="load"/>
    <param name="output_topic" value="$(arg cmd_vel_topic)"/>
  </node>

  <node pkg="person_follower" type="follower_controller" name="follower_controller" output="$(arg output)"
        required="false" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <rosparam file="$(arg config)" command="load"/>
    <param name="strategy" value="$(arg strategy)"/>
    <param name="people_topic" value="$(arg people_topic)"/>
    <param name="odom_topic" value="$(arg odom_topic)"/>
    <param name="scan_topic" value="$(arg scan_topic)"/>
    <param name="cmd_vel_topic" value="$(eval '/cmd_vel_mux/follower' if arg('mux') else arg('cmd_vel_topic'))"/>
    <param name="base_owner_topic" value="$(eval '/cmd_vel_mux/active' if arg('mux') else '')"/>
    <param name="predict_service" value="$(arg predict_service)"/>
    <param name="predict_goal_topic" value="$(arg predict_goal_topic)"/>
    <param name="move_base_action" value="$(arg move_base_action)"/>
    <!-- State, not configuration: set true by the node once it has the target, kept by a respawn
         (roslaunch sets parameters at launch only), so a restarted controller searches for it. -->
    <param name="target_acquired" value="false"/>
  </node>
</launch>
