<!-- follower_nav: map server, localizer and move_base. On its own:
       roslaunch follower_nav nav.launch map_file:=/path/to/map.yaml
     or as an include (person_follower's follow.launch, sim.launch, control.launch):
       <include file="$(find follower_nav)/launch/nav.launch">
         <arg name="map_file" value="$(find person_follower)/maps/lab_corridor.yaml"/>
       </include>
     With the simulator, run it with publish_map_to_odom:=false when use_localizer is true. -->
<launch>
  <arg name="map_file" default="" doc="map_server YAML file (required with use_map_server)"/>
  <arg name="use_map_server" default="true" doc="false when another node already publishes /map"/>
  <arg name="use_localizer" default="true" doc="run the particle-filter localizer (publishes map -> odom)"/>
  <arg name="initial_pose_x" default="" doc="localizer initial x in map, m ('' = config/localizer.yaml's)"/>
  <arg name="initial_pose_y" default="" doc="localizer initial y in map, m ('' = the config's)"/>
  <arg name="initial_pose_a" default="" doc="localizer initial yaw in map, rad ('' = the config's)"/>
  <arg name="respawn" default="false" doc="restart a node that dies (follow.launch and sim.launch set true)"/>
  <arg name="respawn_delay" default="1.0" doc="wait this long before restarting a dead node, s"/>
  <arg name="nice" default="0" doc="niceness of these nodes, [-20, 19] (follow.launch and sim.launch set -5: the cores before ordinary background work)"/>

  <node if="$(arg use_map_server)" pkg="follower_nav" type="map_server" name="map_server" output="screen"
        required="$(eval not arg('respawn'))" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" launch-prefix="nice -n $(arg nice)">
    <rosparam file="$(find follower_nav)/config/map_server.yaml" command="load"/>
    <param name="map_file" value="$(arg map_file)"/>
  </node>

  <node if="$(arg use_localizer)" pkg="follower_nav" type="localizer" name="localizer" output="screen"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" launch-prefix="nice -n $(arg nice)">
    <rosparam file="$(find follower_nav)/config/localizer.yaml" command="load"/>
    <param if="$(eval arg('initial_pose_x') != '')" name="initial_pose_x" type="double" value="$(arg initial_pose_x)"/>
    <param if="$(eval arg('initial_pose_y') != '')" name="initial_pose_y" type="double" value="$(arg initial_pose_y)"/>
    <param if="$(eval arg('initial_pose_a') != '')" name="initial_pose_a" type="double" value="$(arg initial_pose_a)"/>
  </node>

  <node pkg="follower_nav" type="move_base" name="move_base" output="screen"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" launch-prefix="nice -n $(arg nice)">
    <rosparam file="$(find follower_nav)/config/move_base.yaml" command="load"/>
  </node>
</launch>
