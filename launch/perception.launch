<!-- The paper's Node 1: person detection + tracking, target identification and map positions.
     roslaunch person_follower perception.launch backend:=ssd
     Include it from sim.launch / vision.launch. Each node's parameters come from its config/<node>.yaml;
     world:= lays an overlay over them (each top-level key a node's name: sim.launch passes
     config/sim_world.yaml, the simulated world, as the lockstep runner lays it); an arg left '' keeps the
     YAML's (or the overlay's) value, one given replaces it. No value is set here: the YAMLs are the one
     source (test/unit/test_launch_params.py). -->
<launch>
  <arg name="world" default="" doc="overlay YAML over the nodes' configs, keyed by node name ('' none; sim.launch: config/sim_world.yaml)"/>
  <arg name="backend" default="" doc="detector backend: ssd, caffe, hog or ground_truth ('' = the config's, ssd; the simulated world's ground_truth)"/>
  <arg name="image_topic" default="" doc="colour image ('' = the configs')"/>
  <arg name="depth_topic" default="" doc="registered depth, 32FC1 m or 16UC1 mm ('' = the config's)"/>
  <arg name="camera_info_topic" default="" doc="colour camera intrinsics ('' = the config's)"/>
  <arg name="ground_truth_topic" default="" doc="simulator boxes, backend ground_truth ('' = the config's)"/>
  <arg name="follower_state_topic" default="" doc="controller state for the gates ('' = the config's)"/>
  <arg name="map_frame" default="" doc="frame of the published positions ('' = the config's, map)"/>
  <arg name="learn_colour_at_start" default="" doc="INIT: learn the target HSV range at start ('' = the config's, false)"/>
  <arg name="init_max_distance_m" default="" doc="INIT: learn the person centred nearer than this, m ('' = the config's)"/>
  <arg name="identity_model" default="" doc="appearance or hsv ('' = the config's, appearance; hsv is the paper's)"/>
  <arg name="caffe_prototxt" default="" doc="MobileNet-SSD prototxt, backend caffe ('' = the config's)"/>
  <arg name="caffe_model" default="" doc="MobileNet-SSD caffemodel, backend caffe ('' = the config's)"/>
  <arg name="gt_miss_rate" default="" doc="ground_truth backend: probability of missing a person ('' = the config's)"/>
  <arg name="gt_jitter_px" default="" doc="ground_truth backend: box edge noise, px ('' = the config's; the simulated world's 2)"/>
  <arg name="required" default="false" doc="stop the launch when a perception node dies (not with respawn)"/>
  <arg name="respawn" default="false" doc="restart a node that dies (follow.launch and sim.launch set true)"/>
  <arg name="respawn_delay" default="1.0" doc="wait this long before restarting a dead node, s"/>
  <arg name="nice" default="0" doc="niceness of these nodes, [-20, 19] (follow.launch and sim.launch set -5: the cores before ordinary background work)"/>
  <arg name="identifier" default="true" doc="also start target_identifier (false: the detector alone, as the SSD's perception tests need)"/>

  <node pkg="person_follower" type="person_detector" name="person_detector" output="screen" required="$(arg required)"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" launch-prefix="nice -n $(arg nice)">
    <rosparam file="$(find person_follower)/config/person_detector.yaml" command="load"/>
  </node>

  <node if="$(arg identifier)" pkg="person_follower" type="target_identifier" name="target_identifier" output="screen" required="$(arg required)"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" launch-prefix="nice -n $(arg nice)">
    <rosparam file="$(find person_follower)/config/target_identifier.yaml" command="load"/>
  </node>

  <!-- The layers in order: the nodes' YAMLs (above), the world's overlay, then what the caller gave. -->
  <rosparam if="$(eval arg('world') != '')" command="load" file="$(arg world)"/>
  <param if="$(eval arg('backend') != '')" name="person_detector/backend" value="$(arg backend)"/>
  <param if="$(eval arg('image_topic') != '')" name="person_detector/image_topic" value="$(arg image_topic)"/>
  <param if="$(eval arg('ground_truth_topic') != '')" name="person_detector/ground_truth_topic" value="$(arg ground_truth_topic)"/>
  <param if="$(eval arg('caffe_prototxt') != '')" name="person_detector/caffe_prototxt" value="$(arg caffe_prototxt)"/>
  <param if="$(eval arg('caffe_model') != '')" name="person_detector/caffe_model" value="$(arg caffe_model)"/>
  <param if="$(eval arg('gt_miss_rate') != '')" name="person_detector/gt_miss_rate" type="double" value="$(arg gt_miss_rate)"/>
  <param if="$(eval arg('gt_jitter_px') != '')" name="person_detector/gt_jitter_px" type="double" value="$(arg gt_jitter_px)"/>
  <param if="$(eval arg('image_topic') != '')" name="target_identifier/image_topic" value="$(arg image_topic)"/>
  <param if="$(eval arg('depth_topic') != '')" name="target_identifier/depth_topic" value="$(arg depth_topic)"/>
  <param if="$(eval arg('camera_info_topic') != '')" name="target_identifier/camera_info_topic" value="$(arg camera_info_topic)"/>
  <param if="$(eval arg('follower_state_topic') != '')" name="target_identifier/follower_state_topic" value="$(arg follower_state_topic)"/>
  <param if="$(eval arg('map_frame') != '')" name="target_identifier/map_frame" value="$(arg map_frame)"/>
  <param if="$(eval arg('learn_colour_at_start') != '')" name="target_identifier/learn_colour_at_start" type="bool" value="$(arg learn_colour_at_start)"/>
  <param if="$(eval arg('identity_model') != '')" name="target_identifier/identity_model" value="$(arg identity_model)"/>
  <param if="$(eval arg('init_max_distance_m') != '')" name="target_identifier/init_max_distance_m" type="double"
         value="$(arg init_max_distance_m)"/>
</launch>
