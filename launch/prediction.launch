<!-- The trajectory predictor (Section 3.4) alone, for inclusion by follow/control/sim launch files.
     roslaunch person_follower prediction.launch model:=cv_map
     Wiring: target positions from the identifier's ~people (PersonArray in map), the latched /map;
     the controller calls /trajectory_predictor/predict and reads /trajectory_predictor/goal.
     With model:=belief the depth frames thin the belief; ~particles and ~viewpoint show it in rviz. -->
<launch>
  <arg name="model" default="" doc="cv_map, lr (the paper), lasso_cv, huber, vblr, constant_velocity, lr_map, map_aware or belief ('' = the config's, cv_map)"/>
  <arg name="people_topic" default="/target_identifier/people" doc="PersonArray with the target flagged, in map"/>
  <arg name="map_topic" default="/map" doc="latched nav_msgs/OccupancyGrid"/>
  <arg name="depth_topic" default="" doc="belief model: registered depth, 16UC1 mm or 32FC1 m ('' = the config's)"/>
  <arg name="camera_info_topic" default="" doc="belief model: the depth image's intrinsics ('' = the config's)"/>
  <arg name="config" default="$(find person_follower)/config/trajectory_predictor.yaml" doc="parameter file"/>
  <arg name="output" default="screen" doc="node output: screen or log"/>
  <arg name="respawn" default="false" doc="restart a node that dies (follow.launch and sim.launch set true)"/>
  <arg name="respawn_delay" default="1.0" doc="wait this long before restarting a dead node, s"/>
  <arg name="nice" default="0" doc="niceness of these nodes, [-20, 19] (follow.launch and sim.launch set -5: the cores before ordinary background work)"/>

  <node pkg="person_follower" type="trajectory_predictor" name="trajectory_predictor" output="$(arg output)"
        required="false" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" launch-prefix="nice -n $(arg nice)">
    <rosparam file="$(arg config)" command="load"/>
    <param if="$(eval arg('model') != '')" name="model" value="$(arg model)"/>
    <param if="$(eval arg('depth_topic') != '')" name="depth_topic" value="$(arg depth_topic)"/>
    <param if="$(eval arg('camera_info_topic') != '')" name="camera_info_topic" value="$(arg camera_info_topic)"/>
    <remap from="~people" to="$(arg people_topic)"/>
    <remap from="/map" to="$(arg map_topic)"/>
  </node>
</launch>
