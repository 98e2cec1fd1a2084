<!-- The trajectory predictor (Section 3.4) alone, for inclusion by follow/control/sim launch files.
     roslaunch person_follower prediction.launch model:=cv_map
     Wiring: target positions from the identifier's ~people (PersonArray in map), the latched /map;
     the controller calls /trajectory_predictor/predict and reads /trajectory_predictor/goal.
     With model:=belief the depth frames thin the belief; ~particles and ~viewpoint show it in rviz. -->
<launch>
  <arg name="model" default="cv_map" doc="cv_map (default), lr (the paper), lasso_cv, huber, vblr, constant_velocity, lr_map, map_aware or belief"/>
  <arg name="people_topic" default="/target_identifier/people" doc="PersonArray with the target flagged, in map"/>
  <arg name="map_topic" default="/map" doc="latched nav_msgs/OccupancyGrid"/>
  <arg name="depth_topic" default="/camera/depth_registered/image_raw" doc="belief model: registered depth (16UC1 mm or 32FC1 m); '' for none"/>
  <arg name="camera_info_topic" default="/camera/depth_registered/camera_info" doc="belief model: the depth image's intrinsics"/>
  <arg name="config" default="$(find person_follower)/config/trajectory_predictor.yaml" doc="parameter file"/>
  <arg name="output" default="screen" doc="node output: screen or log"/>
  <arg name="respawn" default="false" doc="restart a node that dies (follow.launch and sim.launch set true)"/>
  <arg name="respawn_delay" default="1.0" doc="wait this long before restarting a dead node, s"/>

  <node pkg="person_follower" type="trajectory_predictor" name="trajectory_predictor" output="$(arg output)"
        required="false" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <rosparam file="$(arg config)" command="load"/>
    <param name="model" value="$(arg model)"/>
    <param name="depth_topic" value="$(arg depth_topic)"/>
    <param name="camera_info_topic" value="$(arg camera_info_topic)"/>
    <remap from="~people" to="$(arg people_topic)"/>
    <remap from="/map" to="$(arg map_topic)"/>
  </node>
</launch>
